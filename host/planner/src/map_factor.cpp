#include "hfgrid/planner/map_factor.h"

#include <cmath>
#include <cstdio>

#include "hfgrid/core/error.h"
#include "hfgrid/core/stopwatch.h"

namespace hfgrid {

std::optional<MapFactor> MapFactor::make(const Grid& map, CellKind obstacle, std::string* why,
                                         double max_entries) {
  if (obstacle != CellKind::DirichletObstacle && obstacle != CellKind::NeumannObstacle)
    throw InputError("map factor: the obstacle kind must be dirichlet or neumann, got " +
                     std::string(to_string(obstacle)));
  const auto t0 = SteadyClock::now();
  auto decline = [why](std::string reason) -> std::optional<MapFactor> {
    if (why != nullptr) *why = std::move(reason);
    return std::nullopt;
  };
  Grid g = map;
  for (auto& c : g.cells())
    if (c == CellKind::Goal) c = CellKind::Free;
  g.set_obstacle_kind(obstacle);
  const LaplaceSystem sys = assemble_laplace(g);
  MapFactor out;
  out.shape_ = g.shape();
  out.stats_.unknowns = sys.unknowns();
  if (sys.unknowns() > 0) {
    // one elimination band: a fill-reducing order (CAMD with one set is AMD), simplicial so that
    // the underflow check reads every entry (smallest_offdiagonal)
    const std::vector<int> band(static_cast<std::size_t>(sys.unknowns()), 0);
    try {
      out.chol_.analyze(sys.a, band, /*simplicial=*/true);
      out.stats_.nnz_l = out.chol_.stats().nnz_l;
      if (out.stats_.nnz_l > max_entries) {
        char text[160];
        std::snprintf(text, sizeof text, "L would have %.4g entries, above the limit of %.4g",
                      out.stats_.nnz_l, max_entries);
        return decline(text);
      }
      out.chol_.factorize(sys.a);
    } catch (const Error& e) {
      return decline(std::string("the factorisation failed: ") + e.what());
    }
    out.stats_.smallest_entry = out.chol_.smallest_offdiagonal();
    if (!(out.stats_.smallest_entry >= kSmallestEntry)) {
      char text[160];
      std::snprintf(text, sizeof text,
                    "an entry of L fell to %.3g, below 2^-960: a link of the far field may have underflowed",
                    out.stats_.smallest_entry);
      return decline(text);
    }
  }
  out.position_of_cell_.assign(static_cast<std::size_t>(g.size()), -1);
  const std::span<const int> perm = out.chol_.permutation();
  for (std::size_t k = 0; k < perm.size(); ++k)
    out.position_of_cell_[static_cast<std::size_t>(sys.cell_of_unknown[static_cast<std::size_t>(perm[k])])] =
        static_cast<int>(k);
  out.stats_.seconds = seconds_since(t0);
  return out;
}

bool MapFactor::covers(Index cell) const {
  return cell >= 0 && cell < shape_.size() && position_of_cell_[static_cast<std::size_t>(cell)] >= 0;
}

WideField MapFactor::field(Index cell) const {
  if (!covers(cell))
    throw InputError("map factor: cell " + std::to_string(cell) + " is not an unknown of the factored map");
  // the column in the factor's order, in a buffer each thread keeps (a field per goal: no
  // allocation but the field's own)
  thread_local std::vector<Wide> v;
  const int pos = position_of_cell_[static_cast<std::size_t>(cell)];
  chol_.solve_unit(chol_.permutation()[static_cast<std::size_t>(pos)], v);
  const Wide vg = v[static_cast<std::size_t>(pos)];
  if (vg.is_zero() || !std::isfinite(vg.m))
    throw Error("map factor: the goal's own entry of A^{-1} is " + std::to_string(vg.m));
  // u = v / v_g: the mantissas divided, the exponents subtracted
  const double inv = 1.0 / vg.m;
  WideField f{shape_, std::vector<Wide>(static_cast<std::size_t>(shape_.size()))};
  for (Index c = 0; c < shape_.size(); ++c) {
    const int k = position_of_cell_[static_cast<std::size_t>(c)];
    if (k < 0) continue;
    const Wide& vi = v[static_cast<std::size_t>(k)];
    if (!vi.is_zero()) f.u[static_cast<std::size_t>(c)] = wide_detail::normalize(vi.m * inv, vi.e - vg.e);
  }
  f.u[static_cast<std::size_t>(cell)] = Wide{1.0, 0};
  return f;
}

}  // namespace hfgrid
