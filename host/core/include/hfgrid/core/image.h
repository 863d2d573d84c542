// Raster images as read from PGM and PNG files: the samples exactly as stored (no gamma or
// colour management), top row first.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "hfgrid/core/grid.h"
#include "hfgrid/core/input_limits.h"

namespace hfgrid {

/// An image of 1 (grey), 2 (grey + alpha), 3 (RGB) or 4 (RGBA) channels of 8 or 16 bits.
/// Palette images are expanded to RGB(A) and low-bit grey to 8 bits when read.
struct Image {
  Index width = 0, height = 0;
  int channels = 1;
  int max_value = 255;                 ///< the maximum sample value: 255, 65535, or a PGM's maxval
  std::vector<std::uint16_t> samples;  ///< row-major, y = 0 is the top row, channels interleaved

  bool has_alpha() const { return channels == 2 || channels == 4; }
  int colour_channels() const { return has_alpha() ? channels - 1 : channels; }
  std::uint16_t sample(Index x, Index y, int c) const {
    return samples[static_cast<std::size_t>((y * width + x) * channels + c)];
  }
  /// The mean of the colour channels over max_value, in [0, 1] (0 black, 1 white); with
  /// `with_alpha` the alpha channel is averaged in too (ROS map_server, trinary mode).
  double shade(Index x, Index y, bool with_alpha = false) const;
};

/// Reads a binary (P5) or plain (P2) PGM file, maxval 1..65535 (netpbm's pgm(5)).
Image read_pgm(const std::string& path, const InputLimits& limits = default_input_limits());
/// Writes a grey image as binary PGM (P5), 8 or 16 bit by max_value.
void write_pgm(const std::string& path, const Image& image);
/// Reads .pgm or .png by extension (case-insensitive).
Image read_image(const std::string& path, const InputLimits& limits = default_input_limits());
/// The grey levels shade(x, y) of every pixel, row-major, top row first.
std::vector<double> grey_values(const Image& image);

}  // namespace hfgrid
