// libFuzzer target: hfgrid::read_ros_map (host/core/src/ros_map.cpp), a ROS map_server YAML and
// its image. The input is split at the first kSeparator: the bytes before it are map.yaml, the
// bytes after it the image, written as both map.pgm and map.png beside it, so that a YAML naming
// either (`image: map.pgm`) resolves; without a separator there is no image file. Expected
// outcomes: a Grid, or InputError (map_io.h). Checked on success: a 2-D grid within the default
// cell limit of Free and DirichletObstacle cells only (everything map_server would not write as free
// becomes an obstacle), metadata of a metric "ros" map whose unknown cells are obstacles, and
// write_ros_map's YAML + PGM of the grid reads back cell for cell.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "fuzz_util.h"
#include "hfgrid/core/error.h"
#include "hfgrid/core/input_limits.h"
#include "hfgrid/core/map_io.h"

namespace {
/// Between the YAML and the image (also in the target's dictionary, ros_map.dict).
constexpr std::string_view kSeparator = "\n#--image--\n";
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hfgrid;
  namespace fuzz = hfgrid::fuzz;
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const std::size_t cut = input.find(kSeparator);
  const std::string yaml = fuzz::write_input("map.yaml", input.substr(0, cut));
  if (cut == std::string_view::npos) {
    fuzz::remove_input("map.pgm");
    fuzz::remove_input("map.png");
  } else {
    const std::string_view image = input.substr(cut + kSeparator.size());
    fuzz::write_input("map.pgm", image);
    fuzz::write_input("map.png", image);
  }
  Grid grid;
  MapMetadata meta;
  try {
    grid = read_ros_map(yaml, &meta);
  } catch (const InputError&) {
    return 0;
  }
  fuzz::check(grid.dims() == 2, "a ROS map is a 2-D grid");
  fuzz::check(grid.size() >= 1 && grid.size() <= default_input_limits().max_cells,
              "the grid is within the default cell limit");
  for (CellKind k : grid.cells())
    fuzz::check(k == CellKind::Free || k == CellKind::DirichletObstacle, "only Free and DirichletObstacle");
  fuzz::check(meta.path == yaml && meta.format == "ros" && meta.metric, "the metadata of a ROS map");
  fuzz::check(meta.unknown_cells >= 0 && meta.unknown_cells <= grid.count(CellKind::DirichletObstacle),
              "unknown cells are counted among the obstacles");
  if (grid.size() > fuzz::kRoundTripMaxCells) return 0;
  const std::string again = fuzz::temp_path("roundtrip.yaml");
  write_ros_map(again, grid);
  fuzz::check(read_ros_map(again) == grid, "write_ros_map + read_ros_map is the identity on the cells");
  return 0;
}
