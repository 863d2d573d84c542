#include "hfgrid/planner/planning_field.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <future>
#include <optional>
#include <string>

#include "hfgrid/core/error.h"
#include "hfgrid/core/parallel_for.h"
#include "hfgrid/core/spread_async.h"
#include "hfgrid/core/stopwatch.h"
#include "hfgrid/planner/wide_multigrid.h"

namespace hfgrid {

namespace {

constexpr int kMaxCorners = 1 << kMaxDims;

// The 2^n cell centres around a point and the point's position between them.
struct Stencil {
  int dims = 0;
  int corners = 0;
  std::array<Index, kMaxCorners> cell{};  // -1: outside a non-periodic axis (the ghost ring)
  std::array<double, kMaxDims> t{};       // fractional position along each axis, in [0, 1)
};

void make_stencil(const GridShape& shape, std::span<const double> p, Stencil& st) {
  st.dims = shape.dims();
  st.corners = 1 << st.dims;
  std::array<Index, kMaxDims> base{};
  for (int a = 0; a < st.dims; ++a) {
    const double fl = std::floor(p[static_cast<std::size_t>(a)]);
    base[static_cast<std::size_t>(a)] = static_cast<Index>(fl);
    st.t[static_cast<std::size_t>(a)] = p[static_cast<std::size_t>(a)] - fl;
  }
  for (int j = 0; j < st.corners; ++j) {
    Index idx = 0;
    bool inside = true;
    for (int a = 0; a < st.dims; ++a) {
      Index c = base[static_cast<std::size_t>(a)] + ((j >> a) & 1);
      const Index e = shape.extent(a);
      if (shape.periodic(a)) {
        c %= e;
        if (c < 0) c += e;
      } else if (c < 0 || c >= e) {
        inside = false;
        break;
      }
      idx += c * shape.stride(a);
    }
    st.cell[static_cast<std::size_t>(j)] = inside ? idx : -1;
  }
}

// Corner values of one component, scaled by 2^-shift (shift = the largest exponent among them).
struct CornerValues {
  std::array<double, kMaxCorners> v{};
  std::int64_t shift = 0;
  bool all_zero = true;
};

void corner_values(const Grid& grid, const WideField& f, const Stencil& st, CornerValues& out) {
  std::int64_t shift = std::numeric_limits<std::int64_t>::min();
  for (int j = 0; j < st.corners; ++j) {
    const Index c = st.cell[static_cast<std::size_t>(j)];
    if (c < 0) continue;
    const Wide& w = f.u[static_cast<std::size_t>(c)];
    if (!w.is_zero()) shift = std::max(shift, w.e);
  }
  (void)grid;
  out.all_zero = shift == std::numeric_limits<std::int64_t>::min();
  out.shift = out.all_zero ? 0 : shift;
  for (int j = 0; j < st.corners; ++j) {
    const Index c = st.cell[static_cast<std::size_t>(j)];
    out.v[static_cast<std::size_t>(j)] = c >= 0 ? f.u[static_cast<std::size_t>(c)].scaled(out.shift) : 0.0;
  }
}

// The values the interpolation uses at obstacle cells of a component with no-flux walls: the
// mean of the cell's open face neighbours (the ghost-value form of du/dn = 0), or of its open
// cells in the 3^n block when no face neighbour is open. One value per cell, so the
// interpolant stays continuous. Sources and the ghost ring stay at u = 0 (held at phi = 1).
std::shared_ptr<const WideField> with_neumann_ghosts(const Grid& grid, const WideField& f) {
  auto out = std::make_shared<WideField>(f);
  const auto& shape = grid.shape();
  const int n = shape.dims();
  int blocks = 1;
  for (int a = 0; a < n; ++a) blocks *= 3;
  // a cell's coordinates and neighbours from the cursor (no division, no allocation per cell)
  for (CellCursor cur(shape); cur.valid(); cur.next()) {
    const Index c = cur.cell();
    if (!is_blocked(grid[c]) || grid[c] == CellKind::Source) continue;
    Wide sum;
    int cnt = 0;
    for (int a = 0; a < n; ++a)
      for (int d = -1; d <= 1; d += 2) {
        const Index nb = cur.neighbor(a, d);
        if (nb >= 0 && !is_blocked(grid[nb])) {
          sum = sum + f.u[static_cast<std::size_t>(nb)];
          ++cnt;
        }
      }
    if (cnt == 0) {
      for (int j = 0; j < blocks; ++j) {
        Index nb = 0;
        bool inside = true;
        for (int a = 0, r = j; a < n && inside; ++a, r /= 3) {
          Index x = cur.coord(a) + r % 3 - 1;
          const Index e = shape.extent(a);
          if (shape.periodic(a))
            x = (x % e + e) % e;
          else if (x < 0 || x >= e)
            inside = false;
          nb += x * shape.stride(a);
        }
        if (!inside) continue;
        if (!is_blocked(grid[nb])) {
          sum = sum + f.u[static_cast<std::size_t>(nb)];
          ++cnt;
        }
      }
    }
    out->u[static_cast<std::size_t>(c)] = cnt > 0 ? sum * (1.0 / cnt) : Wide{};
  }
  return out;
}

// The multilinear interpolant's value and gradient from corner values (paper §3.1).
void interpolate_corners(const Stencil& st, const CornerValues& cv, double& value, std::span<double> grad) {
  value = 0.0;
  for (int a = 0; a < st.dims; ++a) grad[static_cast<std::size_t>(a)] = 0.0;
  for (int j = 0; j < st.corners; ++j) {
    const double vj = cv.v[static_cast<std::size_t>(j)];
    if (vj == 0.0) continue;
    double w = 1.0;
    std::array<double, kMaxDims> wa{};
    for (int a = 0; a < st.dims; ++a) {
      wa[static_cast<std::size_t>(a)] =
          ((j >> a) & 1) ? st.t[static_cast<std::size_t>(a)] : 1.0 - st.t[static_cast<std::size_t>(a)];
      w *= wa[static_cast<std::size_t>(a)];
    }
    value += w * vj;
    for (int a = 0; a < st.dims; ++a) {
      double others = 1.0;
      for (int b = 0; b < st.dims; ++b)
        if (b != a) others *= wa[static_cast<std::size_t>(b)];
      grad[static_cast<std::size_t>(a)] += (((j >> a) & 1) ? 1.0 : -1.0) * others * vj;
    }
  }
}

bool is_flat(const Stencil& st, const CornerValues& cv, double tol) {
  if (cv.all_zero) return true;
  double lo = cv.v[0], hi = cv.v[0];
  for (int j = 1; j < st.corners; ++j) {
    lo = std::min(lo, cv.v[static_cast<std::size_t>(j)]);
    hi = std::max(hi, cv.v[static_cast<std::size_t>(j)]);
  }
  return hi - lo <= tol * hi;
}

Wide from_scaled(double v, std::int64_t shift) {
  Wide w = Wide::from_double(v);
  if (!w.is_zero()) w.e += shift;
  return w;
}

}  // namespace

namespace {
/// Layered multigrid work (bounding-box cells solved per unknown) beyond which a 2-D component
/// is solved by the wide Cholesky factorisation instead: the four street maps need 2-4, a
/// serpentine maze of 4-cell corridors over 100 (docs/planner.md).
constexpr double kMaxLayeredWork2D = 8.0;
/// 2-D grids with fewer cells are factored. Over 40 scenario goals of each of the four 256^2
/// street maps the layers take 27-59 ms for one component and 58-82 ms for a mixed pair, the
/// banded Cholesky 82-97 ms for one component (`hfgrid plan --scen ... --sample 40`, one thread
/// per component); on a 128^2 part of one map 22 ms against 31 ms (docs/performance.md, "Speed").
constexpr Index kLayeredMinCells2D = Index{128} * 128;

PlanningFieldStats factor_stats(const WideFactorStats& fs) {
  PlanningFieldStats st;
  st.solver = WideSolver::Cholesky;
  st.unknowns = fs.unknowns;
  st.nnz_l = fs.nnz_l;
  st.bands = fs.bands;
  return st;
}
}  // namespace

WideField PlanningField::compute_component(const Grid& grid, CellKind obstacle, int threads,
                                           PlanningFieldStats* stats, WideSolver solver) {
  if (obstacle != CellKind::DirichletObstacle && obstacle != CellKind::NeumannObstacle)
    throw InputError("field component: the obstacle kind must be dirichlet or neumann, got " +
                     std::string(to_string(obstacle)));
  if (threads < 0) throw InputError("field component: threads must be >= 0, got " + std::to_string(threads));
  // The assembly's and the solver's teams both `threads` wide (a component solved beside
  // others on one core each starts no team of its own).
  std::optional<ThreadLimit> team;
  if (threads > 0) team.emplace(threads);
  PlanningFieldStats out;
  out.solver = solver;
  const auto t0 = SteadyClock::now();
  Grid g = grid;
  g.set_obstacle_kind(obstacle);
  WideField f;
  bool done = false;
  // 2-D grids below kLayeredMinCells2D: the factorisation is as fast (docs/planner.md)
  if (solver == WideSolver::Multigrid && !(g.dims() == 2 && g.size() < kLayeredMinCells2D)) {
    WideMultigridStats ms;
    WideMultigridParams params;
    params.threads = threads;
    // In 2-D the wide Cholesky factor stays small (fill n log n): where a field needs many
    // layers (a maze's corridors) the factorisation is the faster of the two.
    params.max_work = g.dims() == 2 ? kMaxLayeredWork2D : 0.0;
    f = solve_wide_multigrid(g, &ms, params);
    if (!ms.abandoned) {
      out.unknowns = ms.unknowns;
      out.layers = ms.layers;
      out.solves = ms.solves;
      out.iterations = ms.iterations;
      done = true;
    }
  }
  if (!done) {
    WideFactorStats fs;
    f = solve_wide(g, &fs);
    out = factor_stats(fs);
  }
  out.seconds = seconds_since(t0);
  if (stats != nullptr) *stats = out;
  return f;
}

PlanningField PlanningField::compute(const Grid& grid, BoundaryMix mix, double k, PlanningFieldStats* stats,
                                     WideSolver solver) {
  if (!(k >= 0.0 && k <= 1.0)) throw InputError("--k: must lie in [0, 1], got " + std::to_string(k));
  const auto t0 = SteadyClock::now();
  PlanningField pf;
  pf.grid_ = std::make_shared<const Grid>(grid);
  pf.mix_ = mix;
  pf.k_ = mix == BoundaryMix::Mixed ? k : (mix == BoundaryMix::Dirichlet ? 1.0 : 0.0);
  PlanningFieldStats st;
  st.solver = solver;
  auto solve = [&grid, solver](CellKind obstacle, int threads, PlanningFieldStats& out) {
    return std::make_shared<const WideField>(compute_component(grid, obstacle, threads, &out, solver));
  };
  auto merge = [&st](const PlanningFieldStats& c) {
    if (c.solver == WideSolver::Cholesky) st.solver = WideSolver::Cholesky;
    st.unknowns = std::max(st.unknowns, c.unknowns);
    st.nnz_l += c.nnz_l;
    st.bands = std::max(st.bands, c.bands);
    st.layers = std::max(st.layers, c.layers);
    st.solves += c.solves;
    st.iterations += c.iterations;
  };
  if (mix == BoundaryMix::Mixed) {
    std::shared_ptr<const WideField> fd, fn;
    if (solver == WideSolver::Cholesky) {
      // one ordering and symbolic analysis for both components, numeric work on two threads
      WideFieldPair pair = solve_wide_pair(grid);
      fd = std::make_shared<const WideField>(std::move(pair.dirichlet));
      fn = std::make_shared<const WideField>(std::move(pair.neumann));
      merge(factor_stats(pair.dirichlet_stats));
      merge(factor_stats(pair.neumann_stats));
    } else {
      // the two components on two threads (on two CPUs from the start), each solving on one
      PlanningFieldStats sd, sn;
      auto neumann = spread_async([&] { return solve(CellKind::NeumannObstacle, 1, sn); });
      std::exception_ptr failure;
      try {
        fd = solve(CellKind::DirichletObstacle, 1, sd);
      } catch (...) {
        failure = std::current_exception();
      }
      fn = neumann.get();  // rethrows the Neumann solve's failure
      if (failure) std::rethrow_exception(failure);
      merge(sd);
      merge(sn);
    }
    pf.add_component(std::move(fd), false, pf.k_);
    pf.add_component(std::move(fn), true, 1.0 - pf.k_);
  } else {
    PlanningFieldStats one;
    const bool dirichlet = mix == BoundaryMix::Dirichlet;
    pf.add_component(solve(dirichlet ? CellKind::DirichletObstacle : CellKind::NeumannObstacle, 0, one),
                     !dirichlet, dirichlet ? pf.k_ : 1.0 - pf.k_);
    merge(one);
  }
  if (mix == BoundaryMix::Mixed) pf.tie_comp_ = 0;
  st.seconds = seconds_since(t0);
  if (stats != nullptr) *stats = st;
  return pf;
}

PlanningField PlanningField::from_values(const Grid& grid, std::vector<Wide> u, bool neumann_walls) {
  if (static_cast<Index>(u.size()) != grid.size())
    throw InputError("field: has " + std::to_string(u.size()) + " values, the grid has " +
                     std::to_string(grid.size()) + " cells");
  PlanningField pf;
  pf.grid_ = std::make_shared<const Grid>(grid);
  pf.mix_ = neumann_walls ? BoundaryMix::Neumann : BoundaryMix::Dirichlet;
  pf.k_ = neumann_walls ? 0.0 : 1.0;
  pf.add_component(std::make_shared<const WideField>(WideField{grid.shape(), std::move(u)}), neumann_walls,
                   1.0);
  return pf;
}

PlanningField PlanningField::from_components(const Grid& grid, std::vector<Wide> u_dirichlet,
                                             std::vector<Wide> u_neumann, double k) {
  if (!(k >= 0.0 && k <= 1.0)) throw InputError("--k: must lie in [0, 1], got " + std::to_string(k));
  if (static_cast<Index>(u_dirichlet.size()) != grid.size() ||
      static_cast<Index>(u_neumann.size()) != grid.size())
    throw InputError("field: the components have " + std::to_string(u_dirichlet.size()) + " and " +
                     std::to_string(u_neumann.size()) + " values, the grid has " +
                     std::to_string(grid.size()) + " cells");
  PlanningField pf;
  pf.grid_ = std::make_shared<const Grid>(grid);
  pf.mix_ = BoundaryMix::Mixed;
  pf.k_ = k;
  pf.add_component(std::make_shared<const WideField>(WideField{grid.shape(), std::move(u_dirichlet)}), false,
                   k);
  pf.add_component(std::make_shared<const WideField>(WideField{grid.shape(), std::move(u_neumann)}), true,
                   1.0 - k);
  pf.tie_comp_ = 0;
  return pf;
}

void PlanningField::add_component(std::shared_ptr<const WideField> f, bool neumann_walls, double weight) {
  Component c;
  c.interp = neumann_walls ? with_neumann_ghosts(*grid_, *f) : f;
  c.field = std::move(f);
  c.neumann_walls = neumann_walls;
  c.weight = weight;
  comps_.push_back(std::move(c));
}

bool PlanningField::step_ok(const PotentialKey& from, const PotentialKey& to) const {
  if (tie_comp_ < 0) return !(to.u < from.u);
  if (from.u.is_zero()) return true;
  const double r = ratio(to.u, from.u);
  if (r > 1.0 + flat_tol) return true;
  if (r < 1.0 - flat_tol) return false;
  return !(to.tie < from.tie);
}

PlanningField PlanningField::with_k(double k) const {
  if (!(k >= 0.0 && k <= 1.0)) throw InputError("--k: must lie in [0, 1], got " + std::to_string(k));
  PlanningField pf = *this;
  if (mix_ == BoundaryMix::Mixed && comps_.size() == 2) {
    pf.k_ = k;
    pf.comps_[0].weight = k;
    pf.comps_[1].weight = 1.0 - k;
  }
  return pf;
}

Wide PlanningField::value(Index cell) const {
  Wide v;
  for (const auto& c : comps_) add_scaled(v, c.weight, c.field->u[static_cast<std::size_t>(cell)]);
  return v;
}

PotentialKey PlanningField::key(Index cell) const {
  const Wide v = value(cell);
  return {v, tie_comp_ >= 0
                 ? comps_[static_cast<std::size_t>(tie_comp_)].field->u[static_cast<std::size_t>(cell)]
                 : v};
}

PotentialKey PlanningField::interpolate(std::span<const double> p) const {
  Stencil st;
  make_stencil(grid_->shape(), p, st);
  PotentialKey key;
  std::array<double, kMaxDims> g{};
  for (std::size_t ci = 0; ci < comps_.size(); ++ci) {
    CornerValues cv;
    corner_values(*grid_, *comps_[ci].interp, st, cv);
    double v = 0.0;
    interpolate_corners(st, cv, v, std::span<double>(g.data(), static_cast<std::size_t>(st.dims)));
    const Wide w = from_scaled(std::max(v, 0.0), cv.shift);
    add_scaled(key.u, comps_[ci].weight, w);
    if (static_cast<int>(ci) == tie_comp_) key.tie = w;
  }
  if (tie_comp_ < 0) key.tie = key.u;
  return key;
}

DirectionStatus PlanningField::direction(std::span<const double> p, std::span<double> dir) const {
  Stencil st;
  make_stencil(grid_->shape(), p, st);
  const int n = st.dims;
  struct Part {
    std::array<double, kMaxDims> g{};
    double scale = 0.0;  // the largest corner value, same scaling as g
    std::int64_t shift = 0;
    double weight = 0.0;
  };
  std::array<Part, 2> parts{};
  int used = 0;
  for (const auto& comp : comps_) {
    if (comp.weight <= 0.0) continue;
    CornerValues cv;
    corner_values(*grid_, *comp.interp, st, cv);
    if (is_flat(st, cv, flat_tol)) continue;  // its gradient is rounding noise: leave it out
    Part& part = parts[static_cast<std::size_t>(used++)];
    double v = 0.0;
    interpolate_corners(st, cv, v, std::span<double>(part.g.data(), static_cast<std::size_t>(n)));
    part.scale = *std::max_element(cv.v.begin(), cv.v.begin() + st.corners);
    part.shift = cv.shift;
    part.weight = comp.weight;
  }
  if (used == 0) return DirectionStatus::Flat;
  std::int64_t top = parts[0].shift;
  for (int i = 1; i < used; ++i) top = std::max(top, parts[static_cast<std::size_t>(i)].shift);
  std::array<double, kMaxDims> g{};
  double scale = 0.0;
  for (int i = 0; i < used; ++i) {
    const Part& part = parts[static_cast<std::size_t>(i)];
    const std::int64_t d = part.shift - top;
    if (d < -1000) continue;
    const double f = part.weight * std::ldexp(1.0, static_cast<int>(d));
    for (int a = 0; a < n; ++a) g[static_cast<std::size_t>(a)] += f * part.g[static_cast<std::size_t>(a)];
    scale += f * part.scale;
  }
  double norm = 0.0;
  for (int a = 0; a < n; ++a) norm += g[static_cast<std::size_t>(a)] * g[static_cast<std::size_t>(a)];
  norm = std::sqrt(norm);
  if (!(norm > critical_tol * scale) || !std::isfinite(norm)) return DirectionStatus::Critical;
  for (int a = 0; a < n; ++a) dir[static_cast<std::size_t>(a)] = g[static_cast<std::size_t>(a)] / norm;
  return DirectionStatus::Ok;
}

bool PlanningField::above(const PotentialKey& a, const PotentialKey& b) const {
  if (b.u.is_zero()) return !a.u.is_zero();
  const double r = ratio(a.u, b.u);
  if (r > 1.0 + flat_tol) return true;
  if (r < 1.0 - flat_tol || tie_comp_ < 0) return false;
  // inside the flat band of the combination: the Dirichlet component decides
  return ratio(a.tie, b.tie) > 1.0 + 1e-9;
}

std::vector<double> PlanningField::log_values() const {
  std::vector<double> out(static_cast<std::size_t>(grid_->size()));
  for (Index c = 0; c < grid_->size(); ++c) out[static_cast<std::size_t>(c)] = value(c).log();
  return out;
}

}  // namespace hfgrid
