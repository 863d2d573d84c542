// libFuzzer target: the .npy readers of host/core/src/npy.cpp on arbitrary bytes, one file read
// three ways: read_npy_header, read_npy_grid (uint8 cell-kind codes) and read_npy_field
// (float64). Expected outcomes: a value, or InputError (npy.h). Checked on success: the shape
// is the header's shape reversed (x fastest) with 1..kMaxDims axes, within the default cell
// limit, one value per cell; and write_npy_grid / write_npy_field's files read back equal (the
// field bit for bit, NaN payloads included).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "fuzz_util.h"
#include "hfgrid/core/error.h"
#include "hfgrid/core/input_limits.h"
#include "hfgrid/core/npy.h"

namespace {

/// The grid extents (x first) that an npy shape (slowest axis first) stands for.
std::vector<hfgrid::Index> reversed(std::vector<hfgrid::Index> shape) {
  std::reverse(shape.begin(), shape.end());
  return shape;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hfgrid;
  const std::string path = fuzz::write_input("input.npy", data, size);
  NpyHeader header;
  bool have_header = true;
  try {
    header = read_npy_header(path);
  } catch (const InputError&) {
    have_header = false;
  }

  std::optional<Grid> read_grid;
  try {
    read_grid = read_npy_grid(path);
  } catch (const InputError&) {
  }
  if (read_grid) {
    const Grid& grid = *read_grid;
    fuzz::check(have_header, "a file read as a grid has a valid header");
    fuzz::check(grid.dims() >= 1 && grid.dims() <= kMaxDims, "1..kMaxDims axes");
    fuzz::check(grid.size() >= 1 && grid.size() <= default_input_limits().max_cells,
                "the grid is within the default cell limit");
    fuzz::check(grid.shape().extents() == reversed(header.shape),
                "the grid's extents are the shape reversed");
    if (grid.size() <= fuzz::kRoundTripMaxCells) {
      const std::string again = fuzz::temp_path("roundtrip_grid.npy");
      write_npy_grid(again, grid);
      fuzz::check(read_npy_grid(again) == grid, "write_npy_grid + read_npy_grid is the identity");
    }
  }

  std::vector<Index> extents;
  std::optional<std::vector<double>> read_field;
  try {
    read_field = read_npy_field(path, &extents);
  } catch (const InputError&) {
  }
  if (read_field) {
    const std::vector<double>& values = *read_field;
    fuzz::check(have_header, "a file read as a field has a valid header");
    fuzz::check(!extents.empty() && static_cast<int>(extents.size()) <= kMaxDims, "1..kMaxDims axes");
    fuzz::check(extents == reversed(header.shape), "the field's extents are the shape reversed");
    Index cells = 1;
    for (Index e : extents) {
      fuzz::check(e >= 1 && e <= default_input_limits().max_cells,
                  "positive extents within the default cell limit");
      cells *= e;
      fuzz::check(cells <= default_input_limits().max_cells, "the field is within the default cell limit");
    }
    fuzz::check(values.size() == static_cast<std::size_t>(cells), "one value a cell");
    if (cells > fuzz::kRoundTripMaxCells) return 0;
    const std::string again = fuzz::temp_path("roundtrip_field.npy");
    write_npy_field(again, GridShape(extents), values);
    std::vector<Index> back_extents;
    const std::vector<double> back = read_npy_field(again, &back_extents);
    fuzz::check(back_extents == extents && back.size() == values.size() &&
                    std::memcmp(back.data(), values.data(), values.size() * sizeof(double)) == 0,
                "write_npy_field + read_npy_field is the identity, bit for bit");
  }
  return 0;
}
