#include "hfgrid/core/laplace_system.h"

#include <cmath>
#include <limits>

#include "hfgrid/core/error.h"
#include "hfgrid/core/grid_algorithms.h"

namespace hfgrid {

namespace {

// Marks the free cells whose component (through non-Neumann links) touches a clamped cell or
// the ghost ring. Other free cells carry no flow (paper §3.2).
std::vector<char> flowing_free_cells(const Grid& grid) {
  const auto& shape = grid.shape();
  auto is_free = [&grid](Index c) { return grid[c] == CellKind::Free; };
  std::vector<Index> seeds;
  for (Index c = 0; c < grid.size(); ++c) {
    if (!is_free(c)) continue;
    bool seed = false;
    for (int a = 0; a < shape.dims() && !seed; ++a)
      for (int d = -1; d <= 1 && !seed; d += 2) {
        const Index nb = shape.neighbor(c, a, d);
        seed = nb < 0 || is_clamped(grid[nb]);
      }
    if (seed) seeds.push_back(c);
  }
  return reachable_from(shape, seeds, is_free);
}

}  // namespace

LaplaceSystem assemble_laplace(const Grid& grid) {
  const auto& shape = grid.shape();
  const Index n = grid.size();
  LaplaceSystem sys;
  sys.shape = shape;
  const auto flowing = flowing_free_cells(grid);
  sys.unknown_of_cell.assign(static_cast<std::size_t>(n), -1);
  for (Index c = 0; c < n; ++c) {
    if (grid[c] != CellKind::Free) continue;
    if (!flowing[static_cast<std::size_t>(c)]) {
      ++sys.floating_cells;
      continue;
    }
    sys.unknown_of_cell[static_cast<std::size_t>(c)] = static_cast<Index>(sys.cell_of_unknown.size());
    sys.cell_of_unknown.push_back(c);
  }
  const Index m = sys.unknowns();
  if (m > std::numeric_limits<int>::max() / (2 * kMaxDims + 1))
    throw InputError("grid " + shape.to_string() + ": " + std::to_string(m) +
                     " unknowns exceed the single-process sparse matrix limit");

  // Column-major with both triangles: column i holds the entries of row i (A is symmetric).
  const int dims = shape.dims();
  sys.a.resize(static_cast<int>(m), static_cast<int>(m));
  sys.b = Eigen::VectorXd::Zero(m);
  if (m == 0) return sys;  // every free cell floats or none exists (Eigen's reserve needs a column)
  sys.a.reserve(Eigen::VectorXi::Constant(static_cast<int>(m), 2 * dims + 1));
  for (Index i = 0; i < m; ++i) {
    const Index c = sys.cell_of_unknown[static_cast<std::size_t>(i)];
    double diag = 0.0;
    double rhs = 0.0;
    for (int a = 0; a < dims; ++a)
      for (int d = -1; d <= 1; d += 2) {
        const Index nb = shape.neighbor(c, a, d);
        if (nb == c) continue;  // a periodic axis of extent 1: a link to itself carries nothing
        if (nb < 0) {           // the ghost ring, held at phi = 1 (u = 0)
          diag += 1.0;
          continue;
        }
        switch (grid[nb]) {
          case CellKind::NeumannObstacle: break;  // no flux across this face
          case CellKind::Free:
            diag += 1.0;
            sys.a.coeffRef(static_cast<int>(sys.unknown_of_cell[static_cast<std::size_t>(nb)]),
                           static_cast<int>(i)) -= 1.0;
            break;
          case CellKind::Goal:  // u = 1 at a goal
            diag += 1.0;
            rhs += 1.0;
            break;
          case CellKind::DirichletObstacle:
          case CellKind::Source: diag += 1.0; break;  // u = 0
        }
      }
    sys.a.coeffRef(static_cast<int>(i), static_cast<int>(i)) += diag;
    sys.b[i] = rhs;
  }
  sys.a.makeCompressed();
  return sys;
}

std::vector<double> scatter_field(const Grid& grid, const LaplaceSystem& system, const Eigen::VectorXd& u) {
  std::vector<double> out(static_cast<std::size_t>(grid.size()), 0.0);
  for (Index c = 0; c < grid.size(); ++c) {
    if (grid[c] == CellKind::Goal) out[static_cast<std::size_t>(c)] = 1.0;
    const Index i = system.unknown_of_cell[static_cast<std::size_t>(c)];
    if (i >= 0) out[static_cast<std::size_t>(c)] = u[i];
  }
  return out;
}

double relative_residual(const LaplaceSystem& system, const Eigen::VectorXd& u) {
  const double bnorm = system.b.norm();
  const double rnorm = (system.b - system.a * u).norm();
  if (bnorm == 0.0) return rnorm;
  return rnorm / bnorm;
}

}  // namespace hfgrid
