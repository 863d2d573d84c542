// plan_paths and the starts file (plan_request.h).
#include "hfgrid/planner/plan_request.h"

#include <sstream>

#include "hfgrid/core/error.h"

namespace hfgrid {

bool PlanResponse::any_failed() const {
  for (const auto& r : results)
    if (r.reachable && !r.reached) return true;
  return false;
}

PlanResponse plan_paths(const PlanRequest& req) {
  PlanResponse out;
  Planner& pl = out.planner;
  pl.set_grid(req.grid);
  out.warnings = pl.set_goals(req.goals);
  pl.set_boundary(req.mix, req.k);
  // check every start before the (possibly long) field computation
  for (const auto& s : req.starts) {
    if (static_cast<int>(s.size()) != pl.grid().dims())
      throw InputError("--start " + format_coord(s) + ": has " + std::to_string(s.size()) +
                       " coordinates, the grid has " + std::to_string(pl.grid().dims()) + " axes");
    if (!pl.grid().shape().contains(s))
      throw InputError("--start " + format_coord(s) + ": outside the grid " + pl.grid().shape().to_string());
  }
  if (!req.field_path.empty()) {
    pl.load_field(req.field_path);
    out.field_s = pl.field_stats().seconds;
  } else {
    out.field_s = pl.compute_field().seconds;
  }
  for (const auto& s : req.starts) out.results.push_back(pl.plan(s));
  if (req.validity) out.validity = pl.validity();
  return out;
}

std::vector<Coord> read_starts(const std::string& path, int dims, const InputLimits& limits) {
  std::istringstream in(read_input_file(path, limits.max_text_bytes));
  std::vector<Coord> out;
  std::string line;
  long no = 0;
  while (std::getline(in, line)) {
    ++no;
    const auto b = line.find_first_not_of(" \t\r");
    if (b == std::string::npos || line[b] == '#') continue;
    const auto e = line.find_last_not_of(" \t\r");
    const std::string text = line.substr(b, e - b + 1);
    Coord c;
    try {
      c = parse_coord(text, "start");
    } catch (const InputError& err) {
      throw InputError(where(path, no, err.what()));
    }
    if (static_cast<int>(c.size()) != dims)
      throw InputError(where(path, no,
                             "start " + text + " has " + std::to_string(c.size()) +
                                 " coordinates, the map has " + std::to_string(dims) + " axes"));
    out.push_back(std::move(c));
  }
  if (out.empty()) throw InputError(where(path, 0, "no start in the file"));
  return out;
}

std::vector<std::array<double, 2>> path_world(const Streamline& path, const MapMetadata& meta,
                                              Index height_cells, Index scale) {
  if (path.size() > 0 && path.dims != 2)
    throw InputError("metric path: the map is " + std::to_string(path.dims) + "-D; metres apply to 2-D maps");
  std::vector<std::array<double, 2>> out;
  out.reserve(static_cast<std::size_t>(path.size()));
  for (Index i = 0; i < path.size(); ++i) {
    const auto p = path.point(i);
    const double f = static_cast<double>(scale);
    out.push_back(meta.cell_to_world((p[0] + 0.5) * f - 0.5, (p[1] + 0.5) * f - 0.5, height_cells));
  }
  return out;
}

Coord world_point_cell(const std::array<double, 2>& point_m, const Grid& grid, const MapMetadata& meta,
                       const std::string& what) {
  const std::string at = what + " " + std::to_string(point_m[0]) + "," + std::to_string(point_m[1]);
  if (grid.dims() != 2)
    throw InputError(at + ": metres apply to 2-D maps, this one is " + std::to_string(grid.dims()) + "-D");
  if (!meta.metric)
    throw InputError(at +
                     ": the map gives no resolution and origin (a ROS YAML does; else give --resolution and "
                     "--origin)");
  const Index w = grid.shape().extent(0), h = grid.shape().extent(1);
  const auto c = meta.cell_at_world(point_m[0], point_m[1], w, h);
  if (!c) {
    const auto lo = meta.cell_to_world(-0.5, static_cast<double>(h) - 0.5, h);
    const auto hi = meta.cell_to_world(static_cast<double>(w) - 0.5, -0.5, h);
    throw InputError(at + ": outside the map (" + std::to_string(w) + " x " + std::to_string(h) +
                     " cells of " + std::to_string(meta.resolution_m) + " m, corners " +
                     std::to_string(lo[0]) + "," + std::to_string(lo[1]) + " and " + std::to_string(hi[0]) +
                     "," + std::to_string(hi[1]) + ")");
  }
  return *c;
}

}  // namespace hfgrid
