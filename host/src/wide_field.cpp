#include "hfgrid/host/wide_field.h"

#include <chrono>
#include <cmath>
#include <deque>
#include <limits>

#include "hfgrid/core/laplace_system.h"

namespace hfgrid {

std::vector<double> WideField::log_values() const {
  std::vector<double> out(u.size());
  for (std::size_t i = 0; i < u.size(); ++i) out[i] = u[i].log();
  return out;
}

std::vector<double> WideField::phi_values() const {
  std::vector<double> out(u.size());
  for (std::size_t i = 0; i < u.size(); ++i) out[i] = 1.0 - u[i].to_double();
  return out;
}

std::vector<Index> goal_distance(const Grid& grid) {
  const auto& shape = grid.shape();
  std::vector<Index> dist(static_cast<std::size_t>(grid.size()), -1);
  std::vector<Index> queue;
  queue.reserve(static_cast<std::size_t>(grid.size()));
  for (Index c = 0; c < grid.size(); ++c)
    if (grid[c] == CellKind::Goal) {
      dist[static_cast<std::size_t>(c)] = 0;
      queue.push_back(c);
    }
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const Index c = queue[head];
    for (int a = 0; a < shape.dims(); ++a)
      for (int d = -1; d <= 1; d += 2) {
        const Index nb = shape.neighbor(c, a, d);
        if (nb < 0 || is_blocked(grid[nb]) || dist[static_cast<std::size_t>(nb)] >= 0) continue;
        dist[static_cast<std::size_t>(nb)] = dist[static_cast<std::size_t>(c)] + 1;
        queue.push_back(nb);
      }
  }
  return dist;
}

Index elimination_band_cells(int dims) {
  return static_cast<Index>(std::floor(600.0 / std::log(2.0 * dims)));
}

WideField solve_wide(const Grid& grid, WideFactorStats* stats, Index band_cells) {
  if (band_cells <= 0) band_cells = elimination_band_cells(grid.dims());
  const LaplaceSystem sys = assemble_laplace(grid);
  const std::vector<Index> dist = goal_distance(grid);
  std::vector<int> band(static_cast<std::size_t>(sys.unknowns()), 0);
  for (Index i = 0; i < sys.unknowns(); ++i) {
    const Index d = dist[static_cast<std::size_t>(sys.cell_of_unknown[static_cast<std::size_t>(i)])];
    band[static_cast<std::size_t>(i)] =
        d < 0 ? 0 : static_cast<int>(d / band_cells);  // no goal: u = 0, any band
  }
  WideCholesky chol;
  chol.factor(sys.a, band);
  const std::vector<Wide> x = chol.solve(sys.b);
  WideField f{grid.shape(), std::vector<Wide>(static_cast<std::size_t>(grid.size()))};
  for (Index c = 0; c < grid.size(); ++c) {
    if (grid[c] == CellKind::Goal) f.u[static_cast<std::size_t>(c)] = Wide{1.0, 0};
    const Index i = sys.unknown_of_cell[static_cast<std::size_t>(c)];
    if (i >= 0) f.u[static_cast<std::size_t>(c)] = x[static_cast<std::size_t>(i)];
  }
  if (stats != nullptr) *stats = chol.stats();
  return f;
}

}  // namespace hfgrid
