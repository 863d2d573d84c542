#include "hfgrid/core/laplace_system.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#include "hfgrid/core/error.h"

namespace hfgrid {

namespace {

using u32 = std::uint32_t;

// Union-find root with path halving (Tarjan & van Leeuwen, J. ACM 31 (1984) 245).
u32 root_of(std::vector<u32>& parent, u32 k) {
  while (parent[k] != k) k = parent[k] = parent[parent[k]];
  return k;
}

// Marks the free cells whose component (through non-Neumann links) touches a clamped cell or
// the ghost ring. Other free cells carry no flow (paper §3.2).
//
// Without Neumann obstacles every face of a free component leads to a free cell of the same
// component, a clamped cell or the ring, so a component touches neither only if it has no such
// face at all: then it is the whole grid, every axis periodic and no cell clamped. Otherwise one
// pass over the cells in index order joins each free cell to its free -1 neighbours (union-find,
// the root the lowest cell) and marks the components of the cells next to a clamp or the ring.
std::vector<char> flowing_free_cells(const Grid& grid) {
  const auto& shape = grid.shape();
  const Index n = grid.size();
  const auto& kinds = grid.cells();
  if (std::find(kinds.begin(), kinds.end(), CellKind::NeumannObstacle) == kinds.end()) {
    bool bounded = std::any_of(kinds.begin(), kinds.end(), [](CellKind k) { return is_clamped(k); });
    for (int a = 0; a < shape.dims(); ++a) bounded = bounded || !shape.periodic(a);
    std::vector<char> flowing(static_cast<std::size_t>(n), 0);
    if (bounded)
      for (Index c = 0; c < n; ++c)
        flowing[static_cast<std::size_t>(c)] = kinds[static_cast<std::size_t>(c)] == CellKind::Free;
    return flowing;
  }
  if (n > Index{std::numeric_limits<u32>::max()})
    throw InputError("grid " + shape.to_string() + ": too many cells for one process");
  std::vector<u32> parent(static_cast<std::size_t>(n));
  std::vector<char> seed(static_cast<std::size_t>(n), 0);
  const int dims = shape.dims();
  for (CellCursor cur(shape); cur.valid(); cur.next()) {
    const Index c = cur.cell();
    auto root = static_cast<u32>(c);
    parent[static_cast<std::size_t>(c)] = root;
    if (kinds[static_cast<std::size_t>(c)] != CellKind::Free) continue;
    bool touches = false;
    for (int a = 0; a < dims; ++a)
      for (int d = -1; d <= 1; d += 2) {
        const Index nb = cur.neighbor(a, d);
        if (nb < 0 || is_clamped(grid[nb])) {
          touches = true;
        } else if (nb < c && grid[nb] == CellKind::Free) {  // a face to an earlier free cell
          const u32 r = root_of(parent, static_cast<u32>(nb));
          if (r != root) {  // join the two trees under the lower root
            parent[std::max(r, root)] = std::min(r, root);
            root = std::min(r, root);
          }
        }
      }
    if (touches) seed[static_cast<std::size_t>(c)] = 1;
  }
  // a component flows when one of its cells touches: gather the marks on the roots, then spread
  for (Index c = 0; c < n; ++c)
    if (seed[static_cast<std::size_t>(c)]) seed[root_of(parent, static_cast<u32>(c))] = 1;
  std::vector<char> flowing(static_cast<std::size_t>(n), 0);
  for (Index c = 0; c < n; ++c)
    if (kinds[static_cast<std::size_t>(c)] == CellKind::Free)
      flowing[static_cast<std::size_t>(c)] = seed[root_of(parent, static_cast<u32>(c))];
  return flowing;
}

}  // namespace

LaplaceSystem assemble_laplace(const Grid& grid, LaplaceForm form) {
  const auto& shape = grid.shape();
  const Index n = grid.size();
  LaplaceSystem sys;
  sys.shape = shape;
  const auto flowing = flowing_free_cells(grid);
  Index unknowns = 0;
  for (Index c = 0; c < n; ++c) unknowns += flowing[static_cast<std::size_t>(c)];
  sys.floating_cells = grid.count(CellKind::Free) - unknowns;
  if (unknowns > std::numeric_limits<int>::max() / (2 * kMaxDims + 1))
    throw InputError("grid " + shape.to_string() + ": " + std::to_string(unknowns) +
                     " unknowns exceed the single-process sparse matrix limit");
  sys.unknown_of_cell.resize(static_cast<std::size_t>(n));
  sys.cell_of_unknown.resize(static_cast<std::size_t>(unknowns));
  sys.diagonal.resize(static_cast<std::size_t>(unknowns));
  sys.b.resize(unknowns);

  // Unknowns in cell order, with their stencil: a_ii counts the faces that are not Neumann, b_i
  // the goal faces (u = 1 there); the ghost ring, clamped cells and sources hold u = 0.
  const int dims = shape.dims();
  Index m = 0;
  for (CellCursor cur(shape); cur.valid(); cur.next()) {
    const Index c = cur.cell();
    if (!flowing[static_cast<std::size_t>(c)]) {
      sys.unknown_of_cell[static_cast<std::size_t>(c)] = -1;
      continue;
    }
    const Index i = m++;
    sys.unknown_of_cell[static_cast<std::size_t>(c)] = i;
    sys.cell_of_unknown[static_cast<std::size_t>(i)] = c;
    int diag = 0, rhs = 0;
    for (int a = 0; a < dims; ++a)
      for (int d = -1; d <= 1; d += 2) {
        const Index nb = cur.neighbor(a, d);
        if (nb == c) continue;  // a periodic axis of extent 1: a link to itself carries nothing
        if (nb < 0) {
          ++diag;
          continue;
        }
        const CellKind k = grid[nb];
        if (k == CellKind::NeumannObstacle) continue;  // no flux across this face
        ++diag;
        if (k == CellKind::Goal) ++rhs;
      }
    sys.diagonal[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(diag);
    sys.b[i] = rhs;
  }
  if (form == LaplaceForm::Matrix) sys.a = stencil_matrix(sys);
  return sys;
}

SparseMatrix stencil_matrix(const LaplaceSystem& sys) {
  const GridShape& shape = sys.shape;
  const Index m = sys.unknowns();
  const int dims = shape.dims();
  if (static_cast<Index>(sys.unknown_of_cell.size()) != shape.size() ||
      static_cast<Index>(sys.diagonal.size()) != m)
    throw Error("stencil_matrix: the system holds no stencil of its grid " + shape.to_string());
  SparseMatrix a(static_cast<int>(m), static_cast<int>(m));
  if (m == 0) return a;
  // Column i (= row i) in ascending row order: the neighbouring unknowns and the diagonal, with
  // the two faces of an extent-2 periodic axis (the same neighbour twice) merged into -2.
  std::vector<int> outer(static_cast<std::size_t>(m) + 1, 0);
  std::vector<int> rows;
  std::vector<double> vals;
  rows.reserve(static_cast<std::size_t>(m) * (2 * static_cast<std::size_t>(dims) + 1));
  vals.reserve(rows.capacity());
  std::array<std::pair<int, double>, 2 * kMaxDims + 1> col{};
  for (CellCursor cur(shape); cur.valid(); cur.next()) {
    const Index c = cur.cell();
    const Index i = sys.unknown_of_cell[static_cast<std::size_t>(c)];
    if (i < 0) continue;
    int k = 0;
    col[static_cast<std::size_t>(k++)] = {static_cast<int>(i),
                                          double(sys.diagonal[static_cast<std::size_t>(i)])};
    for (int ax = 0; ax < dims; ++ax)
      for (int d = -1; d <= 1; d += 2) {
        const Index nb = cur.neighbor(ax, d);
        if (nb < 0 || nb == c) continue;
        const Index j = sys.unknown_of_cell[static_cast<std::size_t>(nb)];
        if (j >= 0) col[static_cast<std::size_t>(k++)] = {static_cast<int>(j), -1.0};
      }
    std::sort(col.begin(), col.begin() + k);
    for (int q = 0; q < k; ++q) {
      if (!rows.empty() && static_cast<Index>(rows.size()) > outer[static_cast<std::size_t>(i)] &&
          rows.back() == col[static_cast<std::size_t>(q)].first) {
        vals.back() += col[static_cast<std::size_t>(q)].second;
        continue;
      }
      rows.push_back(col[static_cast<std::size_t>(q)].first);
      vals.push_back(col[static_cast<std::size_t>(q)].second);
    }
    outer[static_cast<std::size_t>(i) + 1] = static_cast<int>(rows.size());
  }
  a.resizeNonZeros(static_cast<Index>(rows.size()));
  std::copy(outer.begin(), outer.end(), a.outerIndexPtr());
  std::copy(rows.begin(), rows.end(), a.innerIndexPtr());
  std::copy(vals.begin(), vals.end(), a.valuePtr());
  return a;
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

namespace {

// ||b - A u||_2 with A given by the stencil (a system without a matrix).
double stencil_residual_norm(const LaplaceSystem& sys, const Eigen::VectorXd& u) {
  const int dims = sys.shape.dims();
  double rr = 0.0;
  for (CellCursor cur(sys.shape); cur.valid(); cur.next()) {
    const Index c = cur.cell();
    const Index i = sys.unknown_of_cell[static_cast<std::size_t>(c)];
    if (i < 0) continue;
    double au = double(sys.diagonal[static_cast<std::size_t>(i)]) * u[i];
    for (int a = 0; a < dims; ++a)
      for (int d = -1; d <= 1; d += 2) {
        const Index nb = cur.neighbor(a, d);
        if (nb < 0 || nb == c) continue;
        const Index j = sys.unknown_of_cell[static_cast<std::size_t>(nb)];
        if (j >= 0) au -= u[j];
      }
    const double r = sys.b[i] - au;
    rr += r * r;
  }
  return std::sqrt(rr);
}

}  // namespace

double relative_residual(const LaplaceSystem& system, const Eigen::VectorXd& u) {
  const double bnorm = system.b.norm();
  const double rnorm =
      system.has_matrix() ? (system.b - system.a * u).norm() : stencil_residual_norm(system, u);
  if (bnorm == 0.0) return rnorm;
  return rnorm / bnorm;
}

}  // namespace hfgrid
