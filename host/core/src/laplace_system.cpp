#include "hfgrid/core/laplace_system.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <exception>
#include <limits>

#include "grid_faces.h"
#include "hfgrid/core/error.h"
#include "hfgrid/core/parallel_for.h"
#include "huge_pages.h"

namespace hfgrid {

namespace {

using u32 = std::uint32_t;

// Union-find root with path halving (Tarjan & van Leeuwen, J. ACM 31 (1984) 245).
u32 root_of(std::vector<u32>& parent, u32 k) {
  while (parent[k] != k) k = parent[k] = parent[parent[k]];
  return k;
}

}  // namespace

namespace detail {

// Without Neumann obstacles every face of a free component leads to a free cell of the same
// component, a clamped cell or the ring, so a component touches neither only if it has no such
// face at all: then it is the whole grid, every axis periodic and no cell clamped. So there every
// free cell flows or none does, and no mark is stored. Otherwise one pass over the cells in index
// order joins each free cell to its free -1 neighbours (union-find, the root the lowest cell) and
// marks the components of the cells next to a clamp or the ring.
Flow flowing_free_cells(const Grid& grid) {
  const auto& shape = grid.shape();
  const Index n = grid.size();
  const auto& kinds = grid.cells();
  Flow flow;
  if (std::find(kinds.begin(), kinds.end(), CellKind::NeumannObstacle) == kinds.end()) {
    bool bounded = std::any_of(kinds.begin(), kinds.end(), [](CellKind k) { return is_clamped(k); });
    for (int a = 0; a < shape.dims(); ++a) bounded = bounded || !shape.periodic(a);
    flow.mode = bounded ? Flow::Mode::EveryFree : Flow::Mode::None;
    return flow;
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
  flow.mode = Flow::Mode::Marked;
  flow.marks.assign(static_cast<std::size_t>(n), 0);
  for (Index c = 0; c < n; ++c)
    if (kinds[static_cast<std::size_t>(c)] == CellKind::Free)
      flow.marks[static_cast<std::size_t>(c)] = seed[root_of(parent, static_cast<u32>(c))];
  return flow;
}

LineFaces line_faces(const GridShape& shape, Index line) {
  LineFaces f;
  Index rest = line;
  for (int a = 1; a < shape.dims(); ++a) {
    const Index e = shape.extent(a);
    const Index x = rest % e;
    rest /= e;
    for (int d = -1; d <= 1; d += 2) {
      const Index nx = x + d;
      if (nx >= 0 && nx < e)
        f.step[static_cast<std::size_t>(f.steps++)] = d * shape.stride(a);
      else if (!shape.periodic(a))
        ++f.ghosts;
      else if (e > 1)
        f.step[static_cast<std::size_t>(f.steps++)] = (d > 0 ? -(e - 1) : e - 1) * shape.stride(a);
    }
  }
  return f;
}

}  // namespace detail

namespace {

using detail::Flow;
using detail::flowing_free_cells;
using detail::line_faces;
using detail::LineFaces;
using detail::with_flow;

/// Where assemble_laplace writes: the two maps, a_ii and b.
struct LineOut {
  Index* unknown_of_cell;
  Index* cell_of_unknown;
  std::uint8_t* diagonal;
  double* b;
};

/// The unknowns of one line of axis 0 (cells base .. base + e0 - 1), numbered from `m`, with their
/// stencil (detail::for_line_faces). The values of every cell go into a chunk on the stack, kept
/// (the chunk's end advanced) when the cell flows.
template <class Flows>
void assemble_line(const CellKind* kinds, Index base, Index e0, bool periodic0, bool wrap0,
                   const LineFaces& off, Index m, const LineOut& out, Flows flows) {
  constexpr Index kChunk = 256;
  std::array<Index, kChunk> chunk_cell;
  std::array<std::uint8_t, kChunk> chunk_diag, chunk_rhs;
  Index j = 0;
  auto flush = [&] {
    std::copy_n(chunk_cell.begin(), j, out.cell_of_unknown + m);
    std::copy_n(chunk_diag.begin(), j, out.diagonal + m);
    for (Index q = 0; q < j; ++q) out.b[m + q] = chunk_rhs[static_cast<std::size_t>(q)];
    m += j;
    j = 0;
  };
  detail::for_line_faces(kinds, base, e0, periodic0, wrap0, off, [&](Index x, int diag, int rhs) {
    const Index c = base + x;
    const bool f = flows(c);
    out.unknown_of_cell[c] = f ? m + j : -1;
    chunk_cell[static_cast<std::size_t>(j)] = c;
    chunk_diag[static_cast<std::size_t>(j)] = static_cast<std::uint8_t>(diag);
    chunk_rhs[static_cast<std::size_t>(j)] = static_cast<std::uint8_t>(rhs);
    j += f ? 1 : 0;
    if (j == kChunk) flush();
  });
  flush();
}

}  // namespace

// Unknowns in cell order, with their stencil: a_ii counts the faces that are not Neumann, b_i the
// goal faces (u = 1 there); the ghost ring, clamped cells and sources hold u = 0. The cells are
// taken a line of axis 0 at a time (the faces along axis 0 are the neighbouring cells of the line,
// the others a fixed step per line): one pass counts the unknowns of each line, a prefix sum
// numbers them, and a second pass writes the maps and the stencil, both over the lines in
// parallel.
LaplaceSystem assemble_laplace(const Grid& grid, LaplaceForm form) {
  const auto& shape = grid.shape();
  const Index n = grid.size();
  LaplaceSystem sys;
  sys.shape = shape;
  const Flow flow = flowing_free_cells(grid);
  const CellKind* kinds = grid.cells().data();
  const Index e0 = shape.extent(0);
  const Index lines = n / e0;
  const bool par = n >= kParallelCells;
  const int threads = max_threads();

  std::vector<Index> first(static_cast<std::size_t>(lines) + 1, 0);  // the first unknown of each line
  with_flow(flow, kinds, [&](auto flows) {
    for_range(lines, threads, par, [&](Index L) {
      Index count = 0;
      for (Index c = L * e0; c < (L + 1) * e0; ++c) count += flows(c) ? 1 : 0;
      first[static_cast<std::size_t>(L) + 1] = count;
    });
  });
  for (Index L = 0; L < lines; ++L)
    first[static_cast<std::size_t>(L) + 1] += first[static_cast<std::size_t>(L)];
  const Index unknowns = first[static_cast<std::size_t>(lines)];
  sys.floating_cells = grid.count(CellKind::Free) - unknowns;
  if (unknowns > std::numeric_limits<int>::max() / (2 * kMaxDims + 1))
    throw InputError("grid " + shape.to_string() + ": " + std::to_string(unknowns) +
                     " unknowns exceed the single-process sparse matrix limit");
  // The two maps are value-initialised by std::vector (a serial fill of 15 MB at 1024^2, the
  // first touch of their pages): each on its own thread, on huge pages.
  std::exception_ptr failed;
  auto allocate = [&](int part) {
    try {
      // each block on huge pages before its first touch (huge_pages.h)
      auto sized = [](auto& v, Index count) {
        v.reserve(static_cast<std::size_t>(count));
        detail::advise_huge_pages(v.data(), v.capacity() * sizeof(v[0]));
        v.resize(static_cast<std::size_t>(count));
      };
      if (part == 0) {
        sized(sys.unknown_of_cell, n);
      } else {
        sized(sys.cell_of_unknown, unknowns);
        sized(sys.diagonal, unknowns);
        sys.b.resize(unknowns);
        detail::advise_huge_pages(sys.b.data(), static_cast<std::size_t>(unknowns) * sizeof(double));
      }
    } catch (...) {
#pragma omp critical(hfgrid_assemble_failure)
      failed = std::current_exception();
    }
  };
  for_range(2, std::min(threads, 2), par, allocate);
  if (failed) std::rethrow_exception(failed);

  const bool wrap0 = shape.periodic(0) && e0 > 1;  // extent 1: the link to itself carries nothing
  const LineOut out{sys.unknown_of_cell.data(), sys.cell_of_unknown.data(), sys.diagonal.data(),
                    sys.b.data()};
  if (unknowns == 0)
    std::fill(sys.unknown_of_cell.begin(), sys.unknown_of_cell.end(), Index{-1});
  else
    with_flow(flow, kinds, [&](auto flows) {
      for_range(lines, threads, par, [&](Index L) {
        assemble_line(kinds, L * e0, e0, shape.periodic(0), wrap0, line_faces(shape, L),
                      first[static_cast<std::size_t>(L)], out, flows);
      });
    });
  if (form == LaplaceForm::Matrix) sys.a = stencil_matrix(sys);
  return sys;
}

// Column i (= row i) in ascending row order: the diagonal and the neighbouring unknowns, the two
// faces of an extent-2 periodic axis (the same neighbour twice) merged into -2. Two passes over
// the lines of axis 0 in parallel, as the assembly's: one counts each column's entries (a prefix
// sum makes the column starts), the other writes them straight into the compressed arrays.
SparseMatrix stencil_matrix(const LaplaceSystem& sys) {
  const GridShape& shape = sys.shape;
  const Index m = sys.unknowns();
  if (static_cast<Index>(sys.unknown_of_cell.size()) != shape.size() ||
      static_cast<Index>(sys.diagonal.size()) != m)
    throw Error("stencil_matrix: the system holds no stencil of its grid " + shape.to_string());
  if (m > std::numeric_limits<int>::max() / (2 * kMaxDims + 1))
    throw InputError("grid " + shape.to_string() + ": " + std::to_string(m) +
                     " unknowns exceed the single-process sparse matrix limit");
  SparseMatrix a(static_cast<int>(m), static_cast<int>(m));
  if (m == 0) return a;
  const Index n = shape.size();
  const Index e0 = shape.extent(0);
  const Index lines = n / e0;
  const bool wrap0 = shape.periodic(0) && e0 > 1;  // extent 1: the link to itself carries nothing
  const bool par = n >= kParallelCells;
  const int threads = max_threads();
  const Index* uoc = sys.unknown_of_cell.data();
  const std::uint8_t* diag = sys.diagonal.data();
  using Column = std::array<std::pair<int, double>, 2 * kMaxDims + 1>;
  // the column of the unknown at cell base + x of a line whose faces off it are `off`; returns
  // its entry count
  auto column = [&](Index base, Index x, const LineFaces& off, Column& col) {
    const Index c = base + x;
    int k = 0;
    col[0] = {static_cast<int>(uoc[c]), double(diag[uoc[c]])};
    ++k;
    auto add = [&](Index nb) {
      const Index j = uoc[nb];
      if (j >= 0) col[static_cast<std::size_t>(k++)] = {static_cast<int>(j), -1.0};
    };
    if (e0 > 1) {
      if (x + 1 < e0)
        add(c + 1);
      else if (wrap0)
        add(base);
      if (x > 0)
        add(c - 1);
      else if (wrap0)
        add(base + e0 - 1);
    }
    for (int q = 0; q < off.steps; ++q) add(c + off.step[static_cast<std::size_t>(q)]);
    std::sort(col.begin(), col.begin() + k, [](const auto& l, const auto& r) { return l.first < r.first; });
    int out = 0;
    for (int q = 0; q < k; ++q) {
      if (out > 0 && col[static_cast<std::size_t>(out - 1)].first == col[static_cast<std::size_t>(q)].first)
        col[static_cast<std::size_t>(out - 1)].second += col[static_cast<std::size_t>(q)].second;
      else
        col[static_cast<std::size_t>(out++)] = col[static_cast<std::size_t>(q)];
    }
    return out;
  };
  int* outer = a.outerIndexPtr();
  for_range(lines, threads, par, [&](Index L) {
    const LineFaces off = line_faces(shape, L);
    Column col;
    for (Index x = 0; x < e0; ++x) {
      const Index i = uoc[L * e0 + x];
      if (i >= 0) outer[i + 1] = column(L * e0, x, off, col);
    }
  });
  outer[0] = 0;
  for (Index i = 0; i < m; ++i) outer[i + 1] += outer[i];
  a.resizeNonZeros(outer[m]);
  int* inner = a.innerIndexPtr();
  double* values = a.valuePtr();
  detail::advise_huge_pages(inner, static_cast<std::size_t>(outer[m]) * sizeof(int));
  detail::advise_huge_pages(values, static_cast<std::size_t>(outer[m]) * sizeof(double));
  for_range(lines, threads, par, [&](Index L) {
    const LineFaces off = line_faces(shape, L);
    Column col;
    for (Index x = 0; x < e0; ++x) {
      const Index i = uoc[L * e0 + x];
      if (i < 0) continue;
      const int k = column(L * e0, x, off, col);
      for (int q = 0; q < k; ++q) {
        inner[outer[i] + q] = col[static_cast<std::size_t>(q)].first;
        values[outer[i] + q] = col[static_cast<std::size_t>(q)].second;
      }
    }
  });
  return a;
}

std::vector<double> scatter_field(const Grid& grid, const LaplaceSystem& system, const Eigen::VectorXd& u) {
  const Index n = grid.size();
  if (static_cast<Index>(system.unknown_of_cell.size()) != n || u.size() != system.unknowns())
    throw Error("scatter_field: the system or the solution does not match the grid " +
                grid.shape().to_string());
  std::vector<double> out(static_cast<std::size_t>(n));
  const CellKind* kinds = grid.cells().data();
  const Index* uoc = system.unknown_of_cell.data();
  const double* uu = u.data();
  for_blocks(n, max_threads(), n >= kParallelCells, [&](Index k0, Index k1) {
    for (Index c = k0; c < k1; ++c) {
      const Index i = uoc[c];
      out[static_cast<std::size_t>(c)] = i >= 0 ? uu[i] : (kinds[c] == CellKind::Goal ? 1.0 : 0.0);
    }
  });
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
