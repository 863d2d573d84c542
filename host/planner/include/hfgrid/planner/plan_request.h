// Path queries as one library call: a request value in, a result value out (the shape of OMPL's
// SimpleSetup). `hfgrid plan` and the Python module are thin layers over plan_paths().
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "hfgrid/core/input_limits.h"
#include "hfgrid/core/map_io.h"
#include "hfgrid/planner/planner.h"

namespace hfgrid {

struct PlanRequest {
  Grid grid;                  ///< the map (obstacle kinds as given; `mix` overrides them)
  std::vector<Coord> goals;   ///< at least one; goals in obstacles are dropped with a warning
  std::vector<Coord> starts;  ///< at least one; each inside the grid
  BoundaryMix mix = BoundaryMix::Dirichlet;
  double k = 0.5;          ///< eq. (9) weight, with BoundaryMix::Mixed
  std::string field_path;  ///< plan on this field file instead of computing it (Planner::load_field)
  bool validity = false;   ///< also score every reachable cell (Planner::validity)
};

struct PlanResponse {
  Planner planner;                    ///< the grid, goals and field the queries ran on
  std::vector<std::string> warnings;  ///< goals dropped
  double field_s = 0.0;               ///< field computed or read, seconds
  std::vector<PlanResult> results;    ///< one per start, in order
  std::optional<ValidityReport> validity;
  /// A reachable start whose path did not reach a goal: the computation failed (exit 1).
  bool any_failed() const;
};

/// Checks every start (axes, inside the grid) before the field, then computes (or loads) the
/// field once and plans every start on it. InputError for bad goals, starts or field files.
PlanResponse plan_paths(const PlanRequest& request);

/// Starts file: one X,Y[,Z...] per line, '#' comments and blank lines skipped; each start must
/// have `dims` coordinates. InputError naming the file and line.
std::vector<Coord> read_starts(const std::string& path, int dims,
                               const InputLimits& limits = default_input_limits());

/// The points of a 2-D path in metres (MapMetadata::cell_to_world of each point) on a metric map
/// of `height_cells` rows. `scale`: the path is on the map downscaled by this factor (coarse cell
/// c covers fine cells cF .. cF + F - 1, so its point p is the fine point (p + 1/2) F - 1/2).
/// InputError when the path is not 2-D.
std::vector<std::array<double, 2>> path_world(const Streamline& path, const MapMetadata& meta,
                                              Index height_cells, Index scale = 1);

/// The cell of a 2-D map that holds the metric point (MapMetadata::cell_at_world). InputError
/// naming `what` when the map gives no resolution and origin, or the point lies outside the map.
Coord world_point_cell(const std::array<double, 2>& point_m, const Grid& grid, const MapMetadata& meta,
                       const std::string& what);

}  // namespace hfgrid
