// The fine level of the core's multigrid: the stencil read off the assembled matrix (single
// precision, and double where single precision would round it), the clamp term, and the unit form
// of a grid Laplacian (UnitStencil, level.h), made from a system's stencil or a grid's cells.
#include "hierarchy.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "hfgrid/core/error.h"

namespace hfgrid::multigrid {

// The fine level's lines. Axes of extent 1 carry no links (their ring is in the clamp term);
// dropping them keeps the linear cell index and gives long lines along axis 0.
void Hierarchy::init_fine(const GridShape& shape) {
  noflux_ = false;  // set by fine_unit or make_unit for a unit level
  int n = 0;
  std::array<Index, kMaxDims> e{};
  std::array<bool, kMaxDims> per{};
  for (int a = 0; a < shape.dims(); ++a)
    if (shape.extent(a) > 1) {
      e[uz(n)] = shape.extent(a);
      per[uz(n)] = shape.periodic(a);
      ++n;
    }
  if (n == 0) {
    n = 1;
    e[0] = 1;
  }
  levels_.reserve(kMaxLevels);  // references to levels stay valid while levels are added
  if (levels_.empty()) levels_.emplace_back();
  nlevels_ = 1;
  Level& lv0 = levels_[0];
  lv0.unit = false;
  lv0.krylov = false;
  lv0.init(n, e, per, SeamOrder::SeamLines);
}

void Hierarchy::build_fine(const LaplaceSystem& sys) {
  init_fine(sys.shape);
  Level& lv0 = levels_[0];
  const Index cells = sys.shape.size();
  const int n = lv0.n;
  if (!sys.has_matrix()) {
    if (static_cast<Index>(sys.diagonal.size()) != sys.unknowns())
      throw InputError("multigrid: the Laplace system has neither a matrix nor a stencil");
    const Index* uoc = sys.unknown_of_cell.data();
    const std::uint8_t* diag = sys.diagonal.data();
    fine_unit([uoc](Index c) { return uoc[c] >= 0; }, [uoc, diag](Index c) { return int(diag[uoc[c]]); },
              2 * sys.shape.dims());
    finish_level(lv0);
    return;
  }
  lv0.d.resize(uz(cells));
  lv0.w.resize(uz(n));
  std::array<float*, kMaxDims> wf{};
  for (int a = 0; a < n; ++a) {
    lv0.w[uz(a)].resize(uz(cells));
    wf[uz(a)] = lv0.w[uz(a)].data();
  }
  const unsigned bad = fill_fine<float>(sys, lv0, lv0.d.data(), wf);
  if (bad & 1) throw InputError("multigrid: the system matrix links cells that are not grid neighbours");
  if (bad & 2) throw InputError("multigrid: the system matrix has a positive off-diagonal entry");
  fine_exact_ = (bad & 4) == 0;
  fine_double_ = {};
  if (!fine_exact_) {  // the outer CG needs the exact operator
    fine_double_.d.resize(uz(cells));
    fine_double_.w.assign(uz(n), std::vector<double>(uz(cells)));
    std::array<double*, kMaxDims> wd{};
    for (int a = 0; a < n; ++a) wd[uz(a)] = fine_double_.w[uz(a)].data();
    fill_fine<double>(sys, lv0, fine_double_.d.data(), wd);
  }
  fine_clamp(sys);
  make_unit(lv0, 2 * sys.shape.dims());
  finish_level(lv0);
}

// The fine level in the unit form straight from a stencil: active(c) is true on the unknowns,
// degree(c) their a_cc (the faces that are not Neumann), `faces` the grid's 2n. Bit a of mask[c]
// is set when c and its +1 neighbour along level axis a (the wrap on a periodic axis) are both
// unknowns, deg[c] = a_cc, and the clamp term is a_cc minus the links of c.
template <class Active, class Degree>
void Hierarchy::fine_unit(Active active, Degree degree, int faces) {
  Level& lv = levels_[0];
  const Index cells = lv.cells;
  // The level's cell index is the grid's (extent-1 axes are dropped), so the neighbours are those
  // of the level's lines: i +- 1 along axis 0 (the wrap on a periodic axis), line_plus and
  // line_minus along the others (the wrap included, kNone across a face).
  lv.mask.resize(uz(cells));
  lv.deg.resize(uz(cells));
  lv.d.resize(uz(cells));
  clamp_.resize(uz(cells));
  const Index e0 = lv.e0;
  const int n = lv.n;
  const bool per0 = lv.per[0];
  constexpr unsigned kBad = 1, kNoflux = 2;
  const unsigned flags = or_range(lv.lines, threads_, par(lv), [&](Index L) {
    const Index base = L * e0;
    std::array<Index, kMaxDims> pb{}, mb{};
    for (int a = 1; a < n; ++a) {
      pb[uz(a)] = lv.line_plus[uz(L * (n - 1) + a - 1)];
      mb[uz(a)] = lv.line_minus[uz(L * (n - 1) + a - 1)];
    }
    bool line_bad = false, line_noflux = false;
    for (Index i = 0; i < e0; ++i) {
      const Index c = base + i;
      if (!active(c)) {
        lv.mask[uz(c)] = 0;
        lv.deg[uz(c)] = 0;
        lv.d[uz(c)] = 0.0f;
        clamp_[uz(c)] = 0.0;
        continue;
      }
      unsigned m = 0;
      int links = 0;
      if (e0 > 1) {
        const Index plus = i + 1 < e0 ? c + 1 : (per0 ? base : kNone);
        const Index minus = i > 0 ? c - 1 : (per0 ? base + e0 - 1 : kNone);
        if (plus != kNone && active(plus)) {
          ++links;
          m |= 1u;
        }
        if (minus != kNone && active(minus)) ++links;
      }
      for (int a = 1; a < n; ++a) {
        if (pb[uz(a)] != kNone && active(pb[uz(a)] + i)) {
          ++links;
          m |= 1u << a;
        }
        if (mb[uz(a)] != kNone && active(mb[uz(a)] + i)) ++links;
      }
      const int deg = degree(c);
      line_bad = line_bad || deg < links || deg == 0;
      line_noflux = line_noflux || deg < faces;
      lv.mask[uz(c)] = static_cast<std::uint8_t>(m);
      lv.deg[uz(c)] = static_cast<std::uint8_t>(deg);
      lv.d[uz(c)] = static_cast<float>(deg);
      clamp_[uz(c)] = double(deg - links);
    }
    return (line_bad ? kBad : 0u) | (line_noflux ? kNoflux : 0u);
  });
  if (flags & kBad) throw InputError("multigrid: the Laplace stencil is not diagonally dominant");
  noflux_ = (flags & kNoflux) != 0;
  lv.unit = true;
  fine_exact_ = true;
  fine_double_ = {};
}

// The fine level off a grid's cells in two passes: along the grid's lines of axis 0 each cell's
// faces (detail::for_line_faces, as assemble_laplace counts them) give deg = a_cc of a flowing
// free cell (0 elsewhere) and b; then fine_unit reads the links off the flow. The grid's lines
// are not the level's where axis 0 has extent 1 (the level drops it), hence two passes.
Hierarchy::GridRhs Hierarchy::build_fine(const Grid& grid, const detail::Flow& flow, double* b) {
  const GridShape& shape = grid.shape();
  init_fine(shape);
  Level& lv = levels_[0];
  lv.deg.resize(uz(lv.cells));
  const CellKind* kinds = grid.cells().data();
  const Index ge0 = shape.extent(0);
  const bool periodic0 = shape.periodic(0), wrap0 = periodic0 && ge0 > 1;
  std::uint8_t* deg = lv.deg.data();
  GridRhs rhs;
  detail::with_flow(flow, kinds, [&](auto flows) {
    const auto sums = sum_range<2>(shape.size() / ge0, threads_, par(lv), [&](Index L, double* acc) {
      const Index base = L * ge0;
      double bb = 0.0, count = 0.0;
      detail::for_line_faces(kinds, base, ge0, periodic0, wrap0, detail::line_faces(shape, L),
                             [&](Index x, int diag, int goals) {
                               const Index c = base + x;
                               const bool f = flows(c);
                               deg[c] = static_cast<std::uint8_t>(f ? diag : 0);
                               const double bc = f ? double(goals) : 0.0;
                               b[c] = bc;
                               bb += bc * bc;
                               count += f ? 1.0 : 0.0;
                             });
      acc[0] += bb;
      acc[1] += count;
    });
    rhs.bb = sums[0];
    rhs.unknowns = static_cast<Index>(sums[1]);
    fine_unit(
        flows, [deg](Index c) { return int(deg[c]); }, 2 * shape.dims());
  });
  finish_level(lv);
  return rhs;
}

// Reads the stencil of the fine level off the matrix: column j of the symmetric matrix is row j,
// its off-diagonals are the links of unknown j. Returns 0, or 1 for a link to a non-neighbour,
// 2 for a positive off-diagonal, 4 when T = float rounds a value.
template <class T>
unsigned Hierarchy::fill_fine(const LaplaceSystem& sys, Level& lv, T* d, const std::array<T*, kMaxDims>& w) {
  const int n = lv.n;
  const int* outer = sys.a.outerIndexPtr();
  const int* inner = sys.a.innerIndexPtr();
  const double* val = sys.a.valuePtr();
  const bool compressed = sys.a.isCompressed();
  const int* nnz = sys.a.innerNonZeroPtr();
  return or_range(lv.lines, threads_, par(lv), [&](Index L) {
    const Index base = L * lv.e0;
    std::array<Index, kMaxDims> xc{};
    for (int a = 1; a < n; ++a) xc[uz(a)] = lv.line_coord(L, a);
    unsigned line_bad = 0;
    for (Index i = 0; i < lv.e0; ++i) {
      const Index c = base + i;
      d[c] = T(0);
      for (int a = 0; a < n; ++a) w[uz(a)][c] = T(0);
      const Index j = sys.unknown_of_cell[uz(c)];
      if (j < 0) continue;
      xc[0] = i;
      double diag = 0.0;
      const int pend = compressed ? outer[j + 1] : outer[j] + nnz[j];
      for (int q = outer[j]; q < pend; ++q) {
        const Index r = inner[q];
        const double v = val[q];
        if (r == j) {
          diag += v;
          continue;
        }
        if (v == 0.0) continue;
        const LinkOf link = link_of(lv, xc, sys.cell_of_unknown[uz(r)] - c);
        if (link.axis < 0) {
          line_bad |= 1;
        } else if (link.plus) {  // a -1 link is stored at the neighbour, as its +1 link
          if (v > 0.0) line_bad |= 2;
          const double wv = -v / (link.twice ? 2.0 : 1.0);  // extent-2 periodic: two links
          T& wc = w[uz(link.axis)][c];
          wc = static_cast<T>(wv);
          if (static_cast<double>(wc) != wv) line_bad |= 4;
        }
      }
      d[c] = static_cast<T>(diag);
      if (static_cast<double>(d[c]) != diag) line_bad |= 4;
    }
    return line_bad;
  });
}

// Clamp term: the diagonal minus the incident links (ring, clamped and goal neighbours).
void Hierarchy::fine_clamp(const LaplaceSystem& sys) {
  const Level& lv0 = levels_[0];
  std::vector<double>& clamp = clamp_;
  clamp.assign(uz(lv0.cells), 0.0);
  const unsigned bad = or_range(lv0.lines, threads_, par(lv0), [&](Index L) {
    const Index base = L * lv0.e0;
    auto wt = [&](int a, Index c) {
      return fine_exact_ ? double(lv0.w[uz(a)][uz(c)]) : fine_double_.w[uz(a)][uz(c)];
    };
    unsigned line_bad = 0;
    for (Index i = 0; i < lv0.e0; ++i) {
      const Index c = base + i;
      if (sys.unknown_of_cell[uz(c)] < 0) continue;
      const double dc = fine_exact_ ? double(lv0.d[uz(c)]) : fine_double_.d[uz(c)];
      const double cl = dc - incident_links(lv0, L, i, wt);
      if (!(cl >= -1e-12 * dc) || !(dc > 0.0)) line_bad = 1;
      clamp[uz(c)] = std::max(cl, 0.0);
    }
    return line_bad;
  });
  if (bad) throw InputError("multigrid: the system matrix is not a diagonally dominant grid Laplacian");
}

// Switches the level to the unit form when every link weight is 0 or 1, every diagonal an integer
// below 256, and the links are exactly the pairs of neighbouring active cells (always so for
// assemble_laplace: a link is one face between two unknowns, a diagonal a count of faces).
void Hierarchy::make_unit(Level& lv, int faces) {
  const Index cells = lv.cells;
  const unsigned not_unit = or_range(lv.lines, threads_, par(lv), [&](Index L) {
    const Index base = L * lv.e0;
    bool line_ok = true;
    for (Index i = 0; i < lv.e0; ++i) {
      const Index c = base + i;
      const float dc = lv.d[uz(c)];
      line_ok = line_ok && dc >= 0.0f && dc < 256.0f && dc == std::floor(dc);
      for (int a = 0; a < lv.n; ++a) {
        const float wc = lv.w[uz(a)][uz(c)];
        Index nb = kNone;  // the +1 neighbour along a
        if (a == 0) {
          if (lv.e0 > 1) nb = i + 1 < lv.e0 ? c + 1 : (lv.per[0] ? base : kNone);
        } else {
          const Index pl = lv.line_plus[uz(L * (lv.n - 1) + a - 1)];
          nb = pl == kNone ? kNone : pl + i;
        }
        const bool linked = nb != kNone && dc > 0.0f && lv.d[uz(nb)] > 0.0f;
        line_ok = line_ok && wc == (linked ? 1.0f : 0.0f);
      }
    }
    return line_ok ? 0u : 1u;
  });
  if (not_unit) return;
  lv.mask.resize(uz(cells));
  lv.deg.resize(uz(cells));
  const unsigned noflux = or_range(lv.lines, threads_, par(lv), [&](Index L) {
    const Index base = L * lv.e0;
    bool line_noflux = false;
    for (Index c = base; c < base + lv.e0; ++c) {
      unsigned m = 0;
      for (int a = 0; a < lv.n; ++a) m |= (lv.w[uz(a)][uz(c)] == 1.0f ? 1u : 0u) << a;
      lv.mask[uz(c)] = static_cast<std::uint8_t>(m);
      const auto deg = static_cast<std::uint8_t>(lv.d[uz(c)]);
      lv.deg[uz(c)] = deg;
      line_noflux = line_noflux || (deg != 0 && deg < faces);
    }
    return line_noflux ? 1u : 0u;
  });
  noflux_ = noflux != 0;
  lv.unit = true;  // w keeps its storage for the next solve
}

}  // namespace hfgrid::multigrid
