#include "grid_preconditioner.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "hfgrid/core/error.h"
#include "hfgrid/core/grid_lines.h"
#include "parallel.h"

namespace hfgrid::emulator::detail {

namespace {
std::size_t uz(Index i) { return static_cast<std::size_t>(i); }
/// Coarsening stops at this many cells (dense Cholesky; the W-cycle visits it 2^(levels-1) times).
constexpr Index kCoarsestCells = 64;
/// Levels with fewer cells run on one thread (a parallel region would cost more than it saves).
constexpr Index kParallelLevelCells = 65536;
/// Iterations of the next level's cycle per coarse solve: 2 is the W-cycle.
constexpr int kCoarseIterations = 2;
/// A component of the fine link graph is supplied when one of its clamp terms exceeds this
/// fraction of the largest conductance: ring channels and switches are of the order of a
/// channel, the MOSFET model's junction leakage GMIN (1e-12 S) is 1e-8 of one.
constexpr double kSupplyRelative = 1e-6;
constexpr Index kNone = -1;
}  // namespace

bool GridPreconditioner::parallel(const Level& l) const {
  return threads_ > 1 && l.cells >= kParallelLevelCells;
}

void GridPreconditioner::init_geometry(Level& l, int n, const std::array<Index, kMaxDims>& e,
                                       const std::array<bool, kMaxDims>& per) {
  GridLines g = GridLines::make(n, e, per);
  l.n = n;
  l.e = e;
  l.per = per;
  l.s = g.s;
  l.cells = g.cells;
  l.e0 = g.e0;
  l.lines = g.lines;
  // the wrap of an odd periodic axis (x included) joins one colour
  l.red_black = !g.any_odd_seam && !(per[0] && e[0] > 2 && e[0] % 2 == 1);
  l.lp = std::move(g.plus);
  l.lm = std::move(g.minus);
  l.lpar = std::move(g.parity);
  l.w.assign(uz(n), std::vector<float>(uz(l.cells), 0.0f));
  l.clamp.assign(uz(l.cells), 0.0f);
  l.mass.assign(uz(l.cells), 0.0f);
}

void GridPreconditioner::build(const Network& net, const std::vector<double>& g, int threads) {
  lv_.clear();
  threads_ = std::max(threads, 1);
  const GridShape& shape = net.shape();
  const int n = shape.dims();
  std::array<Index, kMaxDims> e{};
  std::array<bool, kMaxDims> per{};
  for (int a = 0; a < n; ++a) e[uz(a)] = shape.extent(a), per[uz(a)] = shape.periodic(a);
  Level f;
  init_geometry(f, n, e, per);
  const auto& cp = net.col_ptr();
  const auto& ri = net.row_idx();
  const Index ns = net.states();
  cell_of_state_.resize(uz(ns));
  identity_map_ = ns == f.cells;
  for (Index s = 0; s < ns; ++s) {
    const Index c = net.cell_of_state(s);
    cell_of_state_[uz(s)] = c;
    identity_map_ = identity_map_ && c == s;
    f.mass[uz(c)] = 1.0f;
    double diag = 0.0, off = 0.0;
    for (std::int64_t k = cp[uz(s)]; k < cp[uz(s) + 1]; ++k) {
      const Index r = ri[uz(k)];
      if (r == s) {
        diag = g[uz(k)];
        continue;
      }
      const double wv = std::max(0.0, -g[uz(k)]);
      off += wv;
      // Column s of the symmetric G is row s: the entry is the link to cell_of_state(r), stored at
      // the lower end as its +1 link (both halves at each end for a periodic axis of extent 2).
      const Index delta = net.cell_of_state(r) - c;
      bool matched = false;
      for (int a = 0; a < n && !matched; ++a) {
        const Index ea = e[uz(a)], sa = f.s[uz(a)], xa = (c / sa) % ea;
        const Index none = shape.size();  // equals no cell difference
        const Index plus = xa + 1 < ea ? sa : (per[uz(a)] && ea > 1 ? -(ea - 1) * sa : none);
        const Index minus = xa >= 1 ? -sa : (per[uz(a)] && ea > 1 ? (ea - 1) * sa : none);
        if (delta == plus) {
          f.w[uz(a)][uz(c)] = static_cast<float>(wv / (plus == minus ? 2.0 : 1.0));
          matched = true;
        } else if (delta == minus) {
          matched = true;
        }
      }
      if (!matched) throw Error("multigrid preconditioner: the conductance matrix links non-neighbours");
    }
    f.clamp[uz(c)] = static_cast<float>(std::max(0.0, diag - off));
  }
  mark_unsupplied(f);
  finish_level(f);
  lv_.push_back(std::move(f));
  while (lv_.back().cells > kCoarsestCells) {
    Level c;
    coarsen(lv_.back(), c);
    if (c.cells == lv_.back().cells) break;
    finish_level(c);
    lv_.push_back(std::move(c));
  }
}

void GridPreconditioner::mark_unsupplied(Level& f) {
  // Components of the link graph (union-find; links are stored at their lower end as +1 links).
  std::vector<Index> parent(uz(f.cells));
  for (Index c = 0; c < f.cells; ++c) parent[uz(c)] = c;
  auto root = [&](Index x) {
    while (parent[uz(x)] != x) x = parent[uz(x)] = parent[uz(parent[uz(x)])];
    return x;
  };
  double scale = 0.0;
  for (Index c = 0; c < f.cells; ++c) {
    scale = std::max(scale, static_cast<double>(f.clamp[uz(c)]));
    for (int a = 0; a < f.n; ++a) {
      const float wv = f.w[uz(a)][uz(c)];
      if (wv == 0.0f) continue;
      scale = std::max(scale, static_cast<double>(wv));
      const Index ea = f.e[uz(a)], sa = f.s[uz(a)], xa = (c / sa) % ea;
      const Index nb = c + ((xa + 1) % ea - xa) * sa;
      const Index ra = root(c), rb = root(nb);
      if (ra != rb) parent[uz(std::max(ra, rb))] = std::min(ra, rb);
    }
  }
  std::vector<char> supplied(uz(f.cells), 0);
  const double threshold = kSupplyRelative * scale;
  for (Index c = 0; c < f.cells; ++c)
    if (f.clamp[uz(c)] > threshold) supplied[uz(root(c))] = 1;
  f.keep.clear();
  bool any = false;
  for (Index c = 0; c < f.cells && !any; ++c) any = f.mass[uz(c)] > 0.0f && !supplied[uz(root(c))];
  if (!any) return;
  f.keep.assign(uz(f.cells), 1.0f);
  for (Index c = 0; c < f.cells; ++c)
    if (!supplied[uz(root(c))]) f.keep[uz(c)] = 0.0f;
}

void GridPreconditioner::finish_level(Level& l) {
  l.gdiag.assign(uz(l.cells), 0.0f);
  const std::size_t na = uz(std::max(l.n - 1, 0));
  for (Index L = 0; L < l.lines; ++L) {
    const Index base = L * l.e0;
    for (Index i = 0; i < l.e0; ++i) {
      const Index c = base + i;
      double s = l.clamp[uz(c)];
      s += l.w[0][uz(c)] + l.w[0][uz(i > 0 ? c - 1 : base + l.e0 - 1)];  // non-periodic ends carry 0
      for (int a = 1; a < l.n; ++a) {
        const Index mb = l.lm[uz(L) * na + uz(a - 1)];
        s += l.w[uz(a)][uz(c)] + (mb == kNone ? 0.0f : l.w[uz(a)][uz(mb + i)]);
      }
      l.gdiag[uz(c)] = static_cast<float>(s);
    }
  }
  l.zeros.assign(uz(l.e0), 0.0f);
  for (auto* v : {&l.d, &l.dinv, &l.x, &l.b, &l.r, &l.xs, &l.bs}) v->assign(uz(l.cells), 0.0f);
}

void GridPreconditioner::coarsen(Level& f, Level& c) {
  std::array<Index, kMaxDims> e{};
  for (int a = 0; a < f.n; ++a) e[uz(a)] = (f.e[uz(a)] + 1) / 2;
  init_geometry(c, f.n, e, f.per);
  f.parent_base.assign(uz(f.lines), 0);
  std::vector<Index> count(uz(c.lines) + 1, 0);
  for (Index L = 0; L < f.lines; ++L) {
    const Index base = L * f.e0;
    Index pb = 0;
    for (int a = 1; a < f.n; ++a) pb += ((base / f.s[uz(a)]) % f.e[uz(a)]) / 2 * c.s[uz(a)];
    f.parent_base[uz(L)] = pb;
    count[uz(pb / c.e0) + 1] += 1;
  }
  c.child_begin.assign(uz(c.lines) + 1, 0);
  for (Index L = 0; L < c.lines; ++L) c.child_begin[uz(L) + 1] = c.child_begin[uz(L)] + count[uz(L) + 1];
  c.child_lines.assign(uz(f.lines), 0);
  std::vector<Index> fill(c.child_begin.begin(), c.child_begin.end() - 1);
  for (Index L = 0; L < f.lines; ++L) c.child_lines[uz(fill[uz(f.parent_base[uz(L)] / c.e0)]++)] = L;
  for (Index L = 0; L < f.lines; ++L) {
    const Index base = L * f.e0;
    for (Index i = 0; i < f.e0; ++i) {
      const Index fc = base + i, pc = f.parent_base[uz(L)] + i / 2;
      if (!f.keep.empty() && f.keep[uz(fc)] == 0.0f) continue;  // unsupplied: not on the coarse levels
      c.clamp[uz(pc)] += f.clamp[uz(fc)];
      c.mass[uz(pc)] += f.mass[uz(fc)];
      for (int a = 0; a < f.n; ++a) {
        const float wv = f.w[uz(a)][uz(fc)];
        if (wv == 0.0f) continue;
        // The +1 neighbour along a (wrapping: wv > 0 means it exists); inside the box when both
        // coordinates halve to the same coarse coordinate.
        const Index ea = f.e[uz(a)], xa = (fc / f.s[uz(a)]) % ea, xn = (xa + 1) % ea;
        if (xa / 2 == xn / 2) continue;
        c.w[uz(a)][uz(pc)] += wv;  // the coarse +1 link of the parent (or its wrap)
      }
    }
  }
}

void GridPreconditioner::setup(double alpha, double mass_scale) {
  alpha_ = alpha;
  for (auto& l : lv_) {
    const bool par = parallel(l);
    for_range(l.cells, threads_, par, [&](Index i) {
      const double dg = mass_scale * l.mass[uz(i)] + alpha * l.gdiag[uz(i)];
      l.d[uz(i)] = static_cast<float>(dg > 0.0 ? dg : 1.0);  // a cell that is not a state node
      l.dinv[uz(i)] = 1.0f / l.d[uz(i)];
    });
  }
  // The coarsest level's matrix, assembled from its stencil.
  Level& c = lv_.back();
  const Index n = c.cells;
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(n, n);
  for (Index i = 0; i < n; ++i) {
    m(i, i) += c.d[uz(i)];
    for (int a = 0; a < c.n; ++a) {
      const double wv = c.w[uz(a)][uz(i)];
      if (wv == 0.0) continue;
      const Index ea = c.e[uz(a)], sa = c.s[uz(a)], xa = (i / sa) % ea;
      const Index j = i + ((xa + 1) % ea - xa) * sa;
      m(i, j) -= alpha * wv;
      m(j, i) -= alpha * wv;
    }
  }
  coarsest_.compute(m);
  if (coarsest_.info() != Eigen::Success)
    throw Error("multigrid preconditioner: coarsest level is not positive definite");
  coarsest_rhs_.resize(n);
}

void GridPreconditioner::relax(Level& l, int colour) {
  const std::size_t na = uz(std::max(l.n - 1, 0));
  const float a = static_cast<float>(alpha_);
  float* x = l.x.data();
  const float* b = l.b.data();
  const float* dinv = l.dinv.data();
  const float* w0 = l.w[0].data();
  const Index e0 = l.e0;
  auto line = [&](Index L, Index start, Index step, bool reverse) {
    const Index base = L * e0;
    std::array<const float*, kMaxDims> xp{}, xm{}, wp{}, wm{};
    for (int ax = 1; ax < l.n; ++ax) {
      const Index pb = l.lp[uz(L) * na + uz(ax - 1)], mb = l.lm[uz(L) * na + uz(ax - 1)];
      xp[uz(ax)] = x + (pb == kNone ? base : pb);  // a missing + neighbour has weight 0
      wp[uz(ax)] = l.w[uz(ax)].data() + base;
      xm[uz(ax)] = x + (mb == kNone ? base : mb);
      wm[uz(ax)] = mb == kNone ? l.zeros.data() : l.w[uz(ax)].data() + mb;
    }
    auto update = [&](Index i) {
      const Index c = base + i;
      const Index right = i + 1 < e0 ? c + 1 : base, left = i > 0 ? c - 1 : base + e0 - 1;
      float t = w0[c] * x[right] + w0[left] * x[left];  // non-periodic ends carry weight 0
      for (int ax = 1; ax < l.n; ++ax) t += wp[uz(ax)][i] * xp[uz(ax)][i] + wm[uz(ax)][i] * xm[uz(ax)][i];
      x[c] = (b[c] + a * t) * dinv[c];
    };
    if (reverse)
      for (Index i = e0 - 1 - start; i >= 0; i -= step) update(i);
    else
      for (Index i = start; i < e0; i += step) update(i);
  };
  if (colour >= 0) {
    const bool par = parallel(l);
    for_range(l.lines, threads_, par, [&](Index L) { line(L, (colour ^ l.lpar[uz(L)]) & 1, 2, false); });
  } else if (colour == -1) {
    for (Index L = 0; L < l.lines; ++L) line(L, 0, 1, false);
  } else {
    for (Index L = l.lines - 1; L >= 0; --L) line(L, 0, 1, true);
  }
}

void GridPreconditioner::residual(Level& l, int colour) {
  const std::size_t na = uz(std::max(l.n - 1, 0));
  const float a = static_cast<float>(alpha_);
  const float* x = l.x.data();
  const float* b = l.b.data();
  const float* d = l.d.data();
  const float* w0 = l.w[0].data();
  float* r = l.r.data();
  const Index e0 = l.e0;
  const bool par = parallel(l);
  for_range(l.lines, threads_, par, [&](Index L) {
    const Index base = L * e0;
    std::array<const float*, kMaxDims> xp{}, xm{}, wp{}, wm{};
    for (int ax = 1; ax < l.n; ++ax) {
      const Index pb = l.lp[uz(L) * na + uz(ax - 1)], mb = l.lm[uz(L) * na + uz(ax - 1)];
      xp[uz(ax)] = x + (pb == kNone ? base : pb);
      wp[uz(ax)] = l.w[uz(ax)].data() + base;
      xm[uz(ax)] = x + (mb == kNone ? base : mb);
      wm[uz(ax)] = mb == kNone ? l.zeros.data() : l.w[uz(ax)].data() + mb;
    }
    Index start = 0, step = 1;
    if (colour >= 0) {
      // Only cells of `colour`: the other colour was relaxed last, its residual is 0.
      start = (colour ^ l.lpar[uz(L)]) & 1;
      step = 2;
      for (Index i = 1 - start; i < e0; i += 2) r[base + i] = 0.0f;
    }
    for (Index i = start; i < e0; i += step) {
      const Index c = base + i;
      const Index right = i + 1 < e0 ? c + 1 : base, left = i > 0 ? c - 1 : base + e0 - 1;
      float t = w0[c] * x[right] + w0[left] * x[left];
      for (int ax = 1; ax < l.n; ++ax) t += wp[uz(ax)][i] * xp[uz(ax)][i] + wm[uz(ax)][i] * xm[uz(ax)][i];
      r[c] = b[c] - (d[c] * x[c] - a * t);
    }
  });
}

void GridPreconditioner::cycle(std::size_t k) {
  Level& l = lv_[k];
  if (k + 1 == lv_.size()) {
    for (Index i = 0; i < l.cells; ++i) coarsest_rhs_[i] = l.b[uz(i)];
    const Eigen::VectorXd x = coarsest_.solve(coarsest_rhs_);
    for (Index i = 0; i < l.cells; ++i) l.x[uz(i)] = static_cast<float>(x[i]);
    return;
  }
  const bool par = parallel(l);
  // Pre-smoothing from x = 0: red (whose neighbours are all black, still 0: x = b / d) then black.
  if (l.red_black) {
    const float* b = l.b.data();
    const float* dinv = l.dinv.data();
    float* x = l.x.data();
    const Index e0 = l.e0;
    for_range(l.lines, threads_, par, [&](Index L) {
      const Index base = L * e0;
      for (Index i = l.lpar[uz(L)] & 1; i < e0; i += 2) x[base + i] = b[base + i] * dinv[base + i];
    });
    relax(l, 1);
    residual(l, 0);  // black was relaxed last: its residual is 0
  } else {
    std::fill(l.x.begin(), l.x.end(), 0.0f);
    relax(l, -1);
    residual(l, -1);
  }
  Level& c = lv_[k + 1];
  {  // restriction: the sum of the fine residuals over each box
    const bool cpar = parallel(c);
    const Index fe0 = l.e0, ce0 = c.e0;
    for_range(c.lines, threads_, cpar, [&](Index L) {
      float* cb = c.b.data() + L * ce0;
      std::fill(cb, cb + ce0, 0.0f);
      for (Index q = c.child_begin[uz(L)]; q < c.child_begin[uz(L) + 1]; ++q) {
        const Index off = c.child_lines[uz(q)] * fe0;
        const float* fr = l.r.data() + off;
        if (l.keep.empty()) {
          for (Index i = 0; i < fe0; ++i) cb[i / 2] += fr[i];
        } else {
          const float* kp = l.keep.data() + off;
          for (Index i = 0; i < fe0; ++i) cb[i / 2] += kp[i] * fr[i];
        }
      }
    });
  }
  cycle(k + 1);
  const bool exact = k + 2 == lv_.size();  // the next level is the dense solve
  for (int it = 1; it < kCoarseIterations && !exact; ++it) {
    // x_c += B_c (b_c - A_c x_c): one more iteration of the coarse cycle.
    c.xs = c.x;
    c.bs = c.b;
    residual(c, -1);
    std::swap(c.b, c.r);
    cycle(k + 1);
    const bool cpar = parallel(c);
    for_range(c.cells, threads_, cpar, [&](Index i) { c.x[uz(i)] += c.xs[uz(i)]; });
    std::swap(c.b, c.bs);
  }
  {  // prolongation: x += P x_c
    const Index e0 = l.e0;
    for_range(l.lines, threads_, par, [&](Index L) {
      const float* cx = c.x.data() + l.parent_base[uz(L)];
      float* x = l.x.data() + L * e0;
      if (l.keep.empty()) {
        for (Index i = 0; i < e0; ++i) x[i] += cx[i / 2];
      } else {
        const float* kp = l.keep.data() + L * e0;
        for (Index i = 0; i < e0; ++i) x[i] += kp[i] * cx[i / 2];
      }
    });
  }
  if (l.red_black) {
    relax(l, 1);  // black, then red: the reverse order of the pre-smoothing
    relax(l, 0);
  } else {
    relax(l, -2);
  }
}

void GridPreconditioner::apply(const double* r, double* z) {
  Level& f = lv_.front();
  const Index ns = static_cast<Index>(cell_of_state_.size());
  const bool par = parallel(f);
  if (identity_map_) {
    for_range(ns, threads_, par, [&](Index s) { f.b[uz(s)] = static_cast<float>(r[s]); });
  } else {
    std::fill(f.b.begin(), f.b.end(), 0.0f);
    for (Index s = 0; s < ns; ++s) f.b[uz(cell_of_state_[uz(s)])] = static_cast<float>(r[s]);
  }
  cycle(0);
  for_range(ns, threads_, par, [&](Index s) { z[s] = f.x[uz(cell_of_state_[uz(s)])]; });
}

}  // namespace hfgrid::emulator::detail
