// PNG input and output (libpng), and pictures of grids and potential fields.
//
// Pictures are 2-D: a 1-D grid is drawn as one row, and for 3 or more dimensions a slice is
// chosen by fixing the coordinates of axes 2, 3, ... Cell (x, y) is the block of scale x scale
// pixels whose upper-left pixel is (x scale, y scale); in continuous cell coordinates, integer
// (x, y) is the centre of cell (x, y).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "hfgrid/core/grid.h"
#include "hfgrid/core/image.h"

namespace hfgrid {

/// Reads a PNG of any colour type and bit depth. Palette images become RGB or RGBA (with a tRNS
/// chunk), grey of 1, 2 or 4 bits becomes 8-bit grey, a grey/RGB tRNS colour becomes alpha; the
/// samples are otherwise as stored (16-bit stays 16-bit, no gamma correction).
Image read_png(const std::string& path, const InputLimits& limits = default_input_limits());
/// Writes an image (1..4 channels, max_value 255 -> 8 bit, 65535 -> 16 bit) as PNG.
void write_png(const std::string& path, const Image& image);

using Rgb = std::array<std::uint8_t, 3>;

/// The colours of cell kinds in pictures.
struct CellPalette {
  Rgb free{255, 255, 255};
  Rgb dirichlet{0, 0, 0};     ///< obstacle held at 1: black
  Rgb neumann{70, 110, 190};  ///< obstacle without flux: steel blue
  Rgb goal{230, 20, 30};      ///< red
  Rgb source{255, 150, 0};    ///< orange
};

/// Which 2-D slice of the grid to draw and how large.
struct SliceOptions {
  int scale = 1;             ///< pixels per cell along each axis, 1..64
  std::vector<Index> slice;  ///< coordinates of axes 2, 3, ... (missing ones are 0)
};

/// A polyline in continuous cell coordinates (x, y), drawn over a field picture.
using Polyline = std::vector<std::array<double, 2>>;

enum class FieldScale {
  Linear,       ///< colour by the value
  LogOneMinus,  ///< colour by log10(1 - value): resolves a potential near 1 (values >= 1 clip)
  Log10,        ///< colour by log10(value), e.g. of u = 1 - phi (values <= 0 clip)
};

struct FieldPngOptions {
  SliceOptions view;
  FieldScale scale = FieldScale::Linear;
  std::optional<double> vmin, vmax;  ///< colour range (after the scale); default: the range over
                                     ///< free and goal cells with finite values
  bool mark_obstacles = true;        ///< paint obstacles, goals and sources in CellPalette colours,
                                     ///< and circle each goal (up to 256) so it shows at any scale
  CellPalette palette;
  std::vector<Polyline> paths;   ///< overlays (e.g. planned paths)
  Rgb path_colour{255, 0, 255};  ///< magenta
  int path_width_px = 0;         ///< line width in pixels; 0 picks max(1, (scale + 1) / 2)
};

/// Renders the grid: free white, Dirichlet obstacles black, Neumann obstacles blue, goals red,
/// sources orange; each goal (up to 256 in the slice) is also circled in red, radius
/// max(5, 3 scale) pixels. Returns an 8-bit RGB image.
Image render_grid(const Grid& grid, const SliceOptions& view = {}, const CellPalette& palette = {});
/// Renders a field (one value per cell of `grid`) with the viridis colour map (colormap.h).
Image render_field(const Grid& grid, std::span<const double> values, const FieldPngOptions& options = {});

void write_grid_png(const std::string& path, const Grid& grid, int scale = 1,
                    const std::vector<Index>& slice = {});
void write_field_png(const std::string& path, const Grid& grid, std::span<const double> values,
                     const FieldPngOptions& options = {});

}  // namespace hfgrid
