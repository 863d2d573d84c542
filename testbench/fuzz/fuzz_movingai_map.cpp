// libFuzzer target: hfgrid::read_movingai_map (host/core/src/movingai_map.cpp) on arbitrary bytes.
// Expected outcomes: a Grid, or InputError (map_io.h). Checked on success: a 2-D grid within the
// default cell limit (input_limits.h) holding only Free and DirichletObstacle cells (the .map characters'
// kinds), and write_movingai_map's file of it reads back cell for cell.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_util.h"
#include "hfgrid/core/error.h"
#include "hfgrid/core/input_limits.h"
#include "hfgrid/core/map_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hfgrid;
  const std::string path = fuzz::write_input("input.map", data, size);
  Grid grid;
  try {
    grid = read_movingai_map(path);
  } catch (const InputError&) {
    return 0;
  }
  fuzz::check(grid.dims() == 2, "a .map is read as a 2-D grid");
  fuzz::check(grid.size() >= 1 && grid.size() <= default_input_limits().max_cells,
              "the grid is within the default cell limit");
  fuzz::check(static_cast<std::size_t>(grid.size()) == grid.cells().size(), "one cell kind per cell");
  for (CellKind k : grid.cells())
    fuzz::check(k == CellKind::Free || k == CellKind::DirichletObstacle, "only Free and DirichletObstacle");
  if (grid.size() > fuzz::kRoundTripMaxCells) return 0;
  const std::string again = fuzz::temp_path("roundtrip.map");
  write_movingai_map(again, grid);
  fuzz::check(read_movingai_map(again) == grid, "write_movingai_map + read_movingai_map is the identity");
  return 0;
}
