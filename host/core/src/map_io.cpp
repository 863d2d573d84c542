// load_map(): dispatch on the extension; plain images as maps; save_map(); the ROS metric frame.
#include "hfgrid/core/map_io.h"

#include <cmath>

#include "hfgrid/core/error.h"
#include "hfgrid/core/image.h"
#include "hfgrid/core/npy.h"
#include "hfgrid/core/png_image.h"
#include "io_util.h"

namespace hfgrid {

std::array<double, 2> MapMetadata::cell_to_world(double x, double y, Index height_cells) const {
  // Offset of the point from the lower-left corner of the map, in the map's own axes (metres).
  const double lx = (x + 0.5) * resolution_m;
  const double ly = (static_cast<double>(height_cells) - y - 0.5) * resolution_m;
  const double c = std::cos(origin[2]), s = std::sin(origin[2]);
  return {origin[0] + c * lx - s * ly, origin[1] + s * lx + c * ly};
}

std::array<double, 2> MapMetadata::world_to_cell(double x_m, double y_m, Index height_cells) const {
  const double dx = x_m - origin[0], dy = y_m - origin[1];
  const double c = std::cos(origin[2]), s = std::sin(origin[2]);
  const double lx = c * dx + s * dy, ly = -s * dx + c * dy;
  return {lx / resolution_m - 0.5, static_cast<double>(height_cells) - 0.5 - ly / resolution_m};
}

std::optional<Coord> MapMetadata::cell_at_world(double x_m, double y_m, Index width_cells,
                                                Index height_cells) const {
  const double dx = x_m - origin[0], dy = y_m - origin[1];
  const double c = std::cos(origin[2]), s = std::sin(origin[2]);
  // map-frame column and OccupancyGrid row (row 0 at the bottom), as map_server's worldToMap
  const double mx = std::floor((c * dx + s * dy) / resolution_m);
  const double my = std::floor((-s * dx + c * dy) / resolution_m);
  if (!(mx >= 0 && my >= 0 && mx < static_cast<double>(width_cells) &&
        my < static_cast<double>(height_cells)))
    return std::nullopt;
  return Coord{static_cast<Index>(mx), height_cells - 1 - static_cast<Index>(my)};
}

void apply_periodic(Grid& grid, const std::vector<int>& axes, const std::string& path) {
  for (int axis : axes) {
    if (axis < 0 || axis >= grid.dims())
      throw InputError(where(path, 0,
                             "periodic axis " + std::to_string(axis) + " out of range for a " +
                                 std::to_string(grid.dims()) + "-D grid"));
    grid.shape().set_periodic(axis, true);
  }
}

Grid load_image_map(const std::string& path, bool invert, double threshold, const InputLimits& limits) {
  if (!(threshold >= 0 && threshold <= 1))
    throw InputError(where(path, 0, "threshold " + std::to_string(threshold) + " is outside [0, 1]"));
  const Image img = read_image(path, limits);
  Grid grid(GridShape({img.width, img.height}));
  for (Index y = 0; y < img.height; ++y)
    for (Index x = 0; x < img.width; ++x) {
      const double shade = img.shade(x, y);
      const double v = invert ? 1.0 - shade : shade;
      grid[x + img.width * y] = v < threshold ? CellKind::DirichletObstacle : CellKind::Free;
    }
  return grid;
}

Grid load_map(const std::string& path, const MapLoadOptions& opts, MapMetadata* meta) {
  const std::string ext = io::lower_extension(path);
  MapMetadata m;
  m.path = path;
  Grid grid;
  if (ext == ".map") {
    grid = read_movingai_map(path, opts.limits);
    m.format = "movingai";
  } else if (ext == ".yaml" || ext == ".yml") {
    grid = read_ros_map(path, &m, opts.limits);
  } else if (ext == ".pgm" || ext == ".png") {
    grid = load_image_map(path, opts.invert, opts.threshold, opts.limits);
    m.format = ext.substr(1);
  } else if (ext == ".npy") {
    grid = read_npy_grid(path, {}, opts.limits);
    m.format = "npy";
  } else {
    throw InputError(where(path, 0,
                           "unknown map format " +
                               (ext.empty() ? std::string("(no extension)") : io::quote(ext)) +
                               " (expected .map, .yaml, .yml, .pgm, .png or .npy)"));
  }
  apply_periodic(grid, opts.periodic, path);
  if (meta) *meta = m;
  return grid;
}

namespace {

Image binary_image(const std::string& path, const Grid& grid) {
  return io::two_level_image(path, grid, 255, "an image map");
}

}  // namespace

void save_map(const std::string& path, const Grid& grid) {
  const std::string ext = io::lower_extension(path);
  if (ext == ".npy") {
    write_npy_grid(path, grid);
  } else if (ext == ".map") {
    write_movingai_map(path, grid);
  } else if (ext == ".pgm") {
    write_pgm(path, binary_image(path, grid));
  } else if (ext == ".png") {
    write_png(path, binary_image(path, grid));
  } else if (ext == ".yaml" || ext == ".yml") {
    write_ros_map(path, grid);
  } else {
    throw InputError(where(path, 0,
                           "unknown map format " +
                               (ext.empty() ? std::string("(no extension)") : io::quote(ext)) +
                               " (expected .npy, .map, .pgm, .png, .yaml or .yml)"));
  }
}

}  // namespace hfgrid
