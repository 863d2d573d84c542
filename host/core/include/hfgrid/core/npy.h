// The NumPy `.npy` format, versions 1.0, 2.0 and 3.0 (numpy.lib.format, NEP 1): n-D grids of
// uint8 cell-kind codes (cell_kind.h) and float64 fields.
//
// Axis order: hfgrid's axis 0 (x) varies fastest, and arrays are in C order, so the npy shape
// is the grid's extents reversed: a 2-D grid W x H is an array of shape (H, W) indexed [y][x],
// a 3-D one (Z, Y, X). Periodicity is not stored; loaders take it as an argument.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "hfgrid/core/grid.h"
#include "hfgrid/core/input_limits.h"

namespace hfgrid {

/// The parsed header of a `.npy` file.
struct NpyHeader {
  int major = 1, minor = 0;  ///< format version
  std::string descr;         ///< dtype, e.g. "|u1", "<f8"
  bool fortran_order = false;
  std::vector<Index> shape;     ///< npy order: slowest axis first
  std::size_t data_offset = 0;  ///< bytes before the data
};

/// Reads and checks the header of a `.npy` file (magic, version, dict, padding).
NpyHeader read_npy_header(const std::string& path, const InputLimits& limits = default_input_limits());

/// Reads a grid of uint8 cell-kind codes of any dimension 1..kMaxDims. The dtype must be uint8,
/// C order; an invalid code is an error naming its flat index and coordinate.
Grid read_npy_grid(const std::string& path, const std::vector<int>& periodic = {},
                   const InputLimits& limits = default_input_limits());

/// Reads a float64 array (little- or big-endian, C order) and its shape as grid extents (x first).
std::vector<double> read_npy_field(const std::string& path, std::vector<Index>* extents = nullptr,
                                   const InputLimits& limits = default_input_limits());

/// Writes the grid's cell-kind codes as uint8 (format 1.0, shape = extents reversed).
void write_npy_grid(const std::string& path, const Grid& grid);

/// Writes one float64 per cell of `shape` (format 1.0, little-endian, shape = extents reversed).
void write_npy_field(const std::string& path, const GridShape& shape, std::span<const double> values);

}  // namespace hfgrid
