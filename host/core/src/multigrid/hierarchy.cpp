// The core multigrid's hierarchy: coarsening by 2^n boxes with Galerkin stencils
// (multigrid_parts.h, aggregate_links), the split-box test that stops it, and the coarsest
// level's Cholesky factorisation.
#include "hierarchy.h"

#include <algorithm>
#include <array>

#include "hfgrid/core/error.h"

namespace hfgrid::multigrid {

void Hierarchy::build(const LaplaceSystem& sys) {
  build_fine(sys);
  build_coarse();
}

void Hierarchy::build_coarse() {
  // Coarsen by 2^n boxes until the dense coarsest solve is cheap.
  const int n = levels_[0].n;
  double ratio = 1.0;
  // The clamp terms of a level and the next, in two buffers used in turn: clamp_ always takes the
  // fine level's, so its capacity serves the next solve of the same size without an allocation.
  std::vector<double>* fclamp = &clamp_;
  std::vector<double>* cclamp = &cclamp_;
  while (levels_[nlevels_ - 1].active > p_.coarsest_cells && nlevels_ < kMaxLevels) {
    Level& f = levels_[nlevels_ - 1];
    bool shrinks = false;
    for (int a = 0; a < n; ++a) shrinks = shrinks || f.e[uz(a)] > 1;
    if (!shrinks) break;
    // Boxes whose cells are not connected inside the box (corridors on both sides of a maze wall)
    // make a poor piecewise-constant coarse space: where they are common, the coarsening stops
    // and this level is solved directly. Across a no-flux wall the cells of such a box are not
    // coupled at all, not even through the clamp a Dirichlet wall gives both, and a few per cent
    // of them already slow the cycle (a 256^2 street map with Neumann walls: 6.6 % split boxes
    // on its third level, about 40 iterations to 1e-13 against 20 when the coarsening stops there);
    // on a level small enough for its sparse Cholesky to cost little the stricter bound applies.
    const double split = split_box_fraction(f);
    if (split > p_.max_split_boxes) break;
    if (noflux_ && f.active <= p_.noflux_direct_cells && split > p_.max_split_boxes_noflux) break;
    if (levels_.size() == nlevels_) levels_.emplace_back();
    Level& c = levels_[nlevels_];
    c.krylov = false;
    coarsen(f, *fclamp, c, *cclamp);
    ratio *= static_cast<double>(f.cells) / static_cast<double>(c.cells);
    // K-cycle where the accumulated coarsening ratio reaches 4, so the cost stays O(N) (Notay &
    // Vassilevski 2008, §4): every level in 2-D and 3-D, every other level in 1-D.
    if (ratio >= 3.9) {
      c.krylov = true;
      ratio = 1.0;
    }
    finish_level(c);
    std::swap(fclamp, cclamp);
    ++nlevels_;
  }
  build_coarsest(levels_[nlevels_ - 1]);
}

void Hierarchy::coarsen(Level& f, const std::vector<double>& fclamp, Level& c, std::vector<double>& cclamp) {
  const int n = f.n;
  coarsen_lines(f, c, SeamOrder::SeamLines);
  cclamp.assign(uz(c.cells), 0.0);
  c.d.assign(uz(c.cells), 0.0f);
  c.w.resize(uz(n));
  for (auto& w : c.w) w.assign(uz(c.cells), 0.0f);
  std::vector<std::uint8_t>& act = act_;
  act.assign(uz(c.cells), 0);
  // Galerkin P^T A P with piecewise-constant P on the active cells; their clamp terms add up.
  std::array<float*, kMaxDims> cw{};
  for (int a = 0; a < n; ++a) cw[uz(a)] = c.w[uz(a)].data();
  aggregate_links(
      f, c, threads_, [&](Index fc) { return f.diag_at(fc) > 0.0f; },
      [&](int a, Index fc) { return f.link_at(a, fc); },
      [&](Index fc, Index cc) {
        act[uz(cc)] = 1;
        cclamp[uz(cc)] += fclamp[uz(fc)];
      },
      cw);
  for_range(c.lines, threads_, par(c), [&](Index L) {
    const Index base = L * c.e0;
    for (Index i = 0; i < c.e0; ++i) {
      const Index cc = base + i;
      if (!act[uz(cc)]) continue;
      const double links = incident_links(c, L, i, [&](int a, Index k) { return double(c.w[uz(a)][uz(k)]); });
      c.d[uz(cc)] = static_cast<float>(cclamp[uz(cc)] + links);
    }
  });
}

void Hierarchy::finish_level(Level& lv) {
  const Index cells = lv.cells;
  lv.dinv.resize(uz(cells));
  if (lv.unit) lv.on.resize(uz(cells));
  const auto active = sum_blocks<1>(cells, threads_, par(lv), [&](Index k0, Index k1) {
    double count = 0.0;
    for (Index c = k0; c < k1; ++c) {
      const float dc = lv.diag_at(c);
      lv.dinv[uz(c)] = dc > 0.0f ? static_cast<float>(1.0 / double(dc)) : 0.0f;
      if (lv.unit) lv.on[uz(c)] = dc > 0.0f ? 1.0f : 0.0f;
      count += dc > 0.0f ? 1.0 : 0.0;
    }
    return std::array<double, 1>{count};
  });
  lv.active = static_cast<Index>(active[0]);
  lv.x.resize(uz(cells));
  lv.b.resize(uz(cells));
  if (lv.krylov) {
    lv.v.resize(uz(cells));
    lv.rt.resize(uz(cells));
    lv.c2.resize(uz(cells));
    lv.wv.resize(uz(cells));
  }
}

double Hierarchy::split_box_fraction(const Level& f) const {
  const int n = f.n;
  if (n == 2 && f.unit) {
    // A unit level links exactly its neighbouring active cells, so a box of 2 x 2 cells (or
    // fewer, at an odd edge) is split only when its active cells are one diagonal pair.
    const Index e0 = f.e0, e1 = f.e[1];
    const float* d = f.d.data();
    const auto counts = sum_range<2>((e1 + 1) / 2, threads_, par(f), [&](Index by, double* acc) {
      const Index r0 = 2 * by * e0, r1 = 2 * by + 1 < e1 ? r0 + e0 : kNone;
      double boxes = 0.0, split = 0.0;
      for (Index i = 0; i < e0; i += 2) {
        const bool a = d[r0 + i] > 0.0f, b = i + 1 < e0 && d[r0 + i + 1] > 0.0f;
        const bool c = r1 != kNone && d[r1 + i] > 0.0f;
        const bool e = r1 != kNone && i + 1 < e0 && d[r1 + i + 1] > 0.0f;
        boxes += (a || b || c || e) ? 1.0 : 0.0;
        split += ((a && e && !b && !c) || (b && c && !a && !e)) ? 1.0 : 0.0;
      }
      acc[0] += boxes;
      acc[1] += split;
    });
    return counts[0] > 0.0 ? counts[1] / counts[0] : 0.0;
  }
  std::array<Index, kMaxDims> ce{};
  Index clines = 1;
  for (int a = 0; a < n; ++a) {
    ce[uz(a)] = (f.e[uz(a)] + 1) / 2;
    if (a > 0) clines *= ce[uz(a)];
  }
  const int combos = 1 << (n - 1), nodes = 1 << n;
  const auto counts = sum_range<2>(clines, threads_, par(f), [&](Index L, double* acc) {
    std::array<Index, 128> fl{};  // fine line of each combination of the axes >= 1, or kNone
    Index rem = L;
    std::array<Index, kMaxDims> cx{};
    for (int a = 1; a < n; ++a) {
      cx[uz(a)] = rem % ce[uz(a)];
      rem /= ce[uz(a)];
    }
    for (int combo = 0; combo < combos; ++combo) {
      Index line = 0;
      for (int a = 1; a < n && line != kNone; ++a) {
        const Index xa = 2 * cx[uz(a)] + ((combo >> (a - 1)) & 1);
        line = xa < f.e[uz(a)] ? line + xa * (f.s[uz(a)] / f.e0) : kNone;
      }
      fl[uz(combo)] = line;
    }
    double boxes = 0.0, split = 0.0;
    std::array<int, 256> parent{};
    std::array<Index, 256> cell{};
    auto root = [&](int k) {
      while (parent[uz(k)] != k) k = parent[uz(k)] = parent[uz(parent[uz(k)])];
      return k;
    };
    for (Index bx = 0; bx < ce[0]; ++bx) {
      int active = 0;
      for (int k = 0; k < nodes; ++k) {
        const Index x0 = 2 * bx + (k & 1), line = fl[uz(k >> 1)];
        cell[uz(k)] =
            (line != kNone && x0 < f.e0 && f.diag_at(line * f.e0 + x0) > 0.0f) ? line * f.e0 + x0 : kNone;
        parent[uz(k)] = k;
        if (cell[uz(k)] != kNone) ++active;
      }
      if (active == 0) continue;
      boxes += 1.0;
      for (int k = 0; k < nodes; ++k) {
        if (cell[uz(k)] == kNone) continue;
        for (int a = 0; a < n; ++a) {
          const int bit = 1 << a, k2 = k | bit;
          if ((k & bit) || cell[uz(k2)] == kNone) continue;
          const bool wrap2 = f.per[uz(a)] && f.e[uz(a)] == 2;  // the wrap link joins the same pair
          if (f.link_at(a, cell[uz(k)]) > 0.0f || (wrap2 && f.link_at(a, cell[uz(k2)]) > 0.0f))
            parent[uz(root(k))] = root(k2);
        }
      }
      int roots = 0;
      for (int k = 0; k < nodes; ++k)
        if (cell[uz(k)] != kNone && root(k) == k) ++roots;
      if (roots > 1) split += 1.0;
    }
    acc[0] += boxes;
    acc[1] += split;
  });
  return counts[0] > 0.0 ? counts[1] / counts[0] : 0.0;
}

void Hierarchy::build_coarsest(const Level& lv) {
  const bool ok = coarse_.factor(
      lv, [&](Index c) { return double(lv.diag_at(c)); },
      [&](int a, Index c) { return double(lv.link_at(a, c)); });
  if (!ok)
    throw InputError(
        "multigrid: the coarsest Galerkin matrix is not positive definite (the system is singular)");
}

}  // namespace hfgrid::multigrid
