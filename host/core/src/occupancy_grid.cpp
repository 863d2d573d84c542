#include "hfgrid/core/occupancy_grid.h"

#include <string>

#include "hfgrid/core/error.h"

namespace hfgrid {

Grid grid_from_occupancy(std::span<const std::int8_t> data, Index width, Index height,
                         const OccupancyOptions& options, const InputLimits& limits) {
  const std::string what = "OccupancyGrid";
  if (width <= 0 || height <= 0)
    throw InputError(what + ": width and height must be positive, got " + std::to_string(width) + " x " +
                     std::to_string(height));
  // sizes before anything is allocated (the product cannot overflow: both are below the limit)
  if (width > limits.max_cells || height > limits.max_cells || width > limits.max_cells / height)
    throw InputError(what + ": " + std::to_string(width) + " x " + std::to_string(height) +
                     " cells is over the limit of " + std::to_string(limits.max_cells) + " (--max-cells)");
  if (static_cast<Index>(data.size()) != width * height)
    throw InputError(what + ": " + std::to_string(data.size()) + " values for " + std::to_string(width) +
                     " x " + std::to_string(height) + " cells");
  if (!(options.free_thresh >= 0.0 && options.free_thresh <= options.occupied_thresh &&
        options.occupied_thresh < 1.0))
    throw InputError(what + ": thresholds must satisfy 0 <= free_thresh <= occupied_thresh < 1");
  Grid grid(GridShape({width, height}));
  for (Index my = 0; my < height; ++my)
    for (Index x = 0; x < width; ++x) {
      const Index i = x + width * my;
      const int v = data[static_cast<std::size_t>(i)];
      if (v < -1 || v > 100)
        throw InputError(what + ": value " + std::to_string(v) + " at index " + std::to_string(i) +
                         " is outside -1..100");
      // map_server's trinary rule on p = v / 100; -1 is unknown
      const double p = static_cast<double>(v) / 100.0;
      bool free = options.unknown_free;
      if (v >= 0 && p > options.occupied_thresh) free = false;
      if (v >= 0 && p < options.free_thresh) free = true;
      // OccupancyGrid row my (0 at the bottom) is grid row height - 1 - my
      grid[x + width * (height - 1 - my)] = free ? CellKind::Free : CellKind::DirichletObstacle;
    }
  return grid;
}

std::vector<std::int8_t> occupancy_from_grid(const Grid& grid) {
  if (grid.dims() != 2)
    throw InputError("OccupancyGrid: holds a 2-D grid, this one is " + std::to_string(grid.dims()) + "-D");
  const Index w = grid.shape().extent(0), h = grid.shape().extent(1);
  std::vector<std::int8_t> data(static_cast<std::size_t>(w * h));
  for (Index y = 0; y < h; ++y)
    for (Index x = 0; x < w; ++x)
      data[static_cast<std::size_t>(x + w * (h - 1 - y))] = is_blocked(grid[x + w * y]) ? 100 : 0;
  return data;
}

}  // namespace hfgrid
