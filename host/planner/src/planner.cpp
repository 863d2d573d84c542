#include "hfgrid/planner/planner.h"

#include <cmath>

#include "hfgrid/core/error.h"
#include "hfgrid/core/npy.h"
#include "hfgrid/core/stopwatch.h"

namespace hfgrid {

void Planner::set_grid(Grid grid) {
  base_ = std::move(grid);
  grid_ = base_;
  field_ = {};
  components_ = free_components(grid_);
  mark_goal_components();
}

std::vector<std::string> Planner::set_goals(const std::vector<Coord>& goals) {
  if (base_.size() == 0) throw Error("Planner::set_goals: set the grid first");
  Grid g = base_;
  for (auto& c : g.cells())
    if (c == CellKind::Goal) c = CellKind::Free;
  std::vector<std::string> warnings;
  place_goals(g, goals, warnings);
  grid_ = std::move(g);
  field_ = {};
  // Goals replace free cells only (place_goals drops those in obstacles), and goal and free cells
  // are both passable, so the free components are those labelled in set_grid.
  mark_goal_components();
  return warnings;
}

void Planner::set_boundary(BoundaryMix mix, double k) {
  if (!(k >= 0.0 && k <= 1.0)) throw InputError("--k: must lie in [0, 1], got " + std::to_string(k));
  params_.mix = mix;
  params_.k = k;
  field_ = {};
}

const PlanningFieldStats& Planner::compute_field() {
  if (grid_.count(CellKind::Goal) == 0) throw InputError("planner: no goal is set");
  field_ = PlanningField::compute(grid_, params_.mix, params_.k, &stats_);
  return stats_;
}

void Planner::set_field(PlanningField field) {
  if (field.empty() || field.grid().shape() != grid_.shape())
    throw Error("Planner::set_field: the field belongs to another grid");
  field_ = std::move(field);
}

void Planner::load_field(const std::string& path, FieldFileForm form) {
  const auto t0 = SteadyClock::now();
  std::vector<Index> extents;
  std::vector<double> v = read_npy_field(path, &extents);
  if (extents != grid_.shape().extents()) {
    GridShape probe;
    std::string ext;
    for (std::size_t i = 0; i < extents.size(); ++i) ext += (i ? "," : "") + std::to_string(extents[i]);
    throw InputError(
        where(path, 0, "field of extents " + ext + " does not match the map " + grid_.shape().to_string()));
  }
  if (form == FieldFileForm::Auto) {
    form = FieldFileForm::Phi;
    for (double x : v)
      if (x < 0.0) {
        form = FieldFileForm::Log;
        break;
      }
  }
  std::vector<Wide> u(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    const double x = v[i];
    auto bad = [&](const std::string& what) {
      return InputError(where(path, 0,
                              "value " + std::to_string(x) + " at cell " +
                                  format_coord(grid_.shape().coord(static_cast<Index>(i))) + " " + what));
    };
    if (form == FieldFileForm::Phi) {
      if (!(x >= -1e-12 && x <= 1.0 + 1e-12)) throw bad("is not a potential phi in [0, 1]");
      u[i] = Wide::from_double(std::clamp(1.0 - x, 0.0, 1.0));
    } else {
      if (std::isnan(x) || x > 1e-12) throw bad("is not a log(1 - phi) value (<= 0 or -inf)");
      u[i] = Wide::from_log(std::min(x, 0.0));
    }
    // the cells the grid fixes: goals at phi = 0, blocked cells at phi = 1
    const CellKind kind = grid_[static_cast<Index>(i)];
    if (kind == CellKind::Goal) u[i] = Wide{1.0, 0};
    if (is_blocked(kind)) u[i] = Wide{};
  }
  field_ = PlanningField::from_values(grid_, std::move(u), params_.mix == BoundaryMix::Neumann);
  stats_ = {};
  stats_.seconds = seconds_since(t0);
}

void Planner::mark_goal_components() {
  component_goal_.assign(static_cast<std::size_t>(components_.count()), 0);
  for (Index c = 0; c < grid_.size(); ++c)
    if (grid_[c] == CellKind::Goal) component_goal_[static_cast<std::size_t>(components_.of(c))] = 1;
}

bool Planner::reachable(Index cell) const {
  const Index id = components_.of(cell);
  return id >= 0 && component_goal_[static_cast<std::size_t>(id)] != 0;
}

PlanResult Planner::plan(const Coord& start) const {
  const auto t0 = SteadyClock::now();
  if (static_cast<int>(start.size()) != grid_.dims())
    throw InputError("--start " + format_coord(start) + ": has " + std::to_string(start.size()) +
                     " coordinates, the grid has " + std::to_string(grid_.dims()) + " axes");
  if (!grid_.shape().contains(start))
    throw InputError("--start " + format_coord(start) + ": outside the grid " + grid_.shape().to_string());
  const Index cell = grid_.shape().index(start);
  if (is_blocked(grid_[cell]))
    throw InputError("--start " + format_coord(start) + ": lies in a " + std::string(to_string(grid_[cell])) +
                     " cell");
  PlanResult r;
  r.path.dims = grid_.dims();
  for (Index x : start) r.path.points.push_back(static_cast<double>(x));
  const Index id = components_.of(cell);
  r.reachable = component_goal_[static_cast<std::size_t>(id)] != 0;
  if (!r.reachable) {
    r.reason = "no path: the start's free region (" +
               std::to_string(components_.size[static_cast<std::size_t>(id)]) + " cells) holds no goal";
  } else if (grid_[cell] == CellKind::Goal) {
    r.reached = true;
    r.reason = "the start is a goal";
  } else {
    if (field_.empty()) throw Error("Planner::plan: no field (call compute_field or load_field first)");
    StreamlineTracer tracer(field_, params_.streamline);
    r.path = tracer.trace(r.path.points);
    r.reached = r.path.reached;
    r.reason = r.path.reason;
    r.escapes = r.path.escapes;
  }
  r.query_s = seconds_since(t0);
  return r;
}

ValidityReport Planner::validity(bool memoised) const {
  const auto t0 = SteadyClock::now();
  if (field_.empty()) throw Error("Planner::validity: no field");
  const auto& shape = grid_.shape();
  const int n = shape.dims();
  ValidityReport rep;
  rep.memoised = memoised;
  // memo bins: r^n per cell, r = 4 up to 3-D (64 bins in a uint64 mask)
  const int r = n <= 3 ? 4 : (n <= 6 ? 2 : 1);
  std::vector<std::uint64_t> good(memoised ? static_cast<std::size_t>(grid_.size()) : 0, 0);
  auto bin_of = [&](std::span<const double> p, Index& cell) {
    Index idx = 0;
    int bit = 0, mul = 1;
    for (int a = 0; a < n; ++a) {
      const double x = p[static_cast<std::size_t>(a)];
      Index c = static_cast<Index>(std::floor(x + 0.5));
      const double frac = x - static_cast<double>(c) + 0.5;
      const int b = std::clamp(static_cast<int>(frac * r), 0, r - 1);
      const Index e = shape.extent(a);
      if (shape.periodic(a)) c = ((c % e) + e) % e;
      if (c < 0 || c >= e) return -1;
      idx += c * shape.stride(a);
      bit += b * mul;
      mul *= r;
    }
    cell = idx;
    return bit;
  };
  auto stop = [&](std::span<const double> p) {
    Index c = 0;
    const int bit = bin_of(p, c);
    return bit >= 0 && ((good[static_cast<std::size_t>(c)] >> bit) & 1) != 0;
  };
  StreamlineTracer tracer(field_, params_.streamline);
  std::vector<double> start(static_cast<std::size_t>(n)), q(static_cast<std::size_t>(n)),
      d(static_cast<std::size_t>(n));
  for (Index cell = 0; cell < grid_.size(); ++cell) {
    if (grid_[cell] != CellKind::Free || !reachable(cell)) continue;
    ++rep.reachable_cells;
    const Coord cc = shape.coord(cell);
    for (int a = 0; a < n; ++a)
      start[static_cast<std::size_t>(a)] = static_cast<double>(cc[static_cast<std::size_t>(a)]);
    const Streamline s = memoised ? tracer.trace(start, stop) : tracer.trace(start);
    if (!s.reached) {
      rep.failed_cells.push_back(cell);
      continue;
    }
    ++rep.reached_cells;
    if (s.escapes > 0) ++rep.cells_with_escapes;
    if (!memoised) continue;
    // mark the bins along the path (sampled at half the bin size)
    for (Index i = 0; i < s.size(); ++i) {
      const auto p0 = s.point(i);
      Index c = 0;
      int bit = bin_of(p0, c);
      if (bit >= 0) good[static_cast<std::size_t>(c)] |= std::uint64_t{1} << bit;
      if (i + 1 == s.size()) break;
      wrapped_delta(shape, p0, s.point(i + 1), d);
      double len = 0.0;
      for (double x : d) len += x * x;
      len = std::sqrt(len);
      const int samples = static_cast<int>(std::ceil(len * 2.0 * r));
      for (int k = 1; k < samples; ++k) {
        const double t = static_cast<double>(k) / samples;
        for (int a = 0; a < n; ++a)
          q[static_cast<std::size_t>(a)] =
              p0[static_cast<std::size_t>(a)] + t * d[static_cast<std::size_t>(a)];
        bit = bin_of(q, c);
        if (bit >= 0) good[static_cast<std::size_t>(c)] |= std::uint64_t{1} << bit;
      }
    }
  }
  rep.percent = rep.reachable_cells > 0 ? 100.0 * static_cast<double>(rep.reached_cells) /
                                              static_cast<double>(rep.reachable_cells)
                                        : 100.0;
  rep.seconds = seconds_since(t0);
  return rep;
}

}  // namespace hfgrid
