// ROS nav_msgs/OccupancyGrid cells to and from hfgrid grids. An OccupancyGrid holds one int8 per
// cell, row-major, row 0 at the bottom of the map (the cell at its origin, REP 103), -1 for
// unknown and 0..100 for the occupancy probability in percent. An hfgrid grid's row 0 is the top
// row (MapMetadata::cell_to_world), so rows are flipped both ways. The resolution and origin of
// the message's MapMetaData go into MapMetadata unchanged. docs/maps.md, "ROS OccupancyGrid".
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "hfgrid/core/grid.h"
#include "hfgrid/core/input_limits.h"

namespace hfgrid {

/// How OccupancyGrid values become cells: map_server's trinary rule on p = value / 100
/// (map_server's image loader: occupied when p > occupied_thresh, free when p < free_thresh,
/// unknown in between) and a choice for the unknown cells.
struct OccupancyOptions {
  double occupied_thresh = 0.65;  ///< map_server's default
  double free_thresh = 0.196;     ///< map_server's default
  /// Unknown cells (-1, or between the thresholds) are free (true) or obstacles (false, the
  /// default: a planner must not route through space nobody has seen).
  bool unknown_free = false;
};

/// The grid of an OccupancyGrid's `data` (`width` x `height` cells): Free and DirichletObstacle
/// cells. InputError when the sizes are not positive, do not match data.size(), exceed `limits`,
/// a value lies outside -1..100 (naming its index), or the thresholds are not
/// 0 <= free_thresh <= occupied_thresh < 1.
Grid grid_from_occupancy(std::span<const std::int8_t> data, Index width, Index height,
                         const OccupancyOptions& options = {},
                         const InputLimits& limits = default_input_limits());

/// The OccupancyGrid data of a 2-D grid: 100 for obstacle cells (Dirichlet or Neumann), 0 for the
/// others (free, goal, source), row 0 at the bottom. InputError for a grid that is not 2-D.
std::vector<std::int8_t> occupancy_from_grid(const Grid& grid);

}  // namespace hfgrid
