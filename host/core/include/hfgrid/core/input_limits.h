// The sizes every reader of hfgrid accepts, checked before any allocation that depends on the
// input (docs/maps.md, "Bad input and limits"). A file is read only when it is a regular file
// (a symbolic link is followed to one; a directory, device, FIFO or socket is refused) no larger
// than its format's byte limit; a header-declared size (a map's width and height, an image's
// IHDR, a .npy shape) is checked against `max_cells` before the raster is allocated.
#pragma once

#include <cstdint>
#include <string>

#include "hfgrid/core/grid.h"

namespace hfgrid {

struct InputLimits {
  /// The default cell limit: 2^28 cells (a 16384 x 16384 map, 256 MiB of cell kinds, about 4 GiB
  /// for the solver's system). `--max-cells` raises it on the command line.
  static constexpr Index kDefaultMaxCells = Index{1} << 28;
  /// The default byte limit of text files that hold no raster: sweep configs, .scen files, ROS
  /// YAML, JSON, start lists and sweep CSVs (256 MiB).
  static constexpr std::uint64_t kDefaultMaxTextBytes = std::uint64_t{1} << 28;

  Index max_cells = kDefaultMaxCells;                   ///< cells of a grid, image or field read
  std::uint64_t max_text_bytes = kDefaultMaxTextBytes;  ///< bytes of a file without a raster

  /// The byte limit of a file that holds a raster (.map, .pgm, .png, .npy): 8 bytes a cell (the
  /// widest sample any of them stores: a float64 field, 16-bit RGBA) plus 1 MiB of header.
  std::uint64_t max_raster_file_bytes() const;
};

/// The limits readers use when none are passed: InputLimits{} unless set_default_input_limits
/// changed them (the CLI does so once, from --max-cells, before any thread starts).
const InputLimits& default_input_limits();
/// Replaces the process-wide default; InputError for a max_cells outside
/// [1, GridShape::kMaxCells] or a max_text_bytes of 0. Not thread-safe: call before reading.
void set_default_input_limits(const InputLimits& limits);

/// The whole of the file at `path`, read only when it is a regular file (a link is followed; a
/// directory, device, FIFO or socket is refused without reading) of at most `max_bytes` bytes
/// (checked before anything is allocated). InputError naming the file otherwise, or when it
/// cannot be opened or read.
std::string read_input_file(const std::string& path, std::uint64_t max_bytes);
/// The same for a file the caller holds open at `fd` (a locked CSV it appends to): the whole
/// file from offset 0, without moving the descriptor's position or closing it.
std::string read_input_fd(int fd, const std::string& path, std::uint64_t max_bytes);

/// InputError "FILE:LINE: W x H x ... = N cells is more than the limit of M cells (raise it with
/// --max-cells)" when the product of `extents` exceeds limits.max_cells; the product is formed
/// without overflow. Non-positive extents are the caller's to refuse first.
void check_cell_limit(const std::string& path, long line, const std::vector<Index>& extents,
                      const InputLimits& limits);

}  // namespace hfgrid
