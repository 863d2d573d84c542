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

}  // namespace hfgrid
