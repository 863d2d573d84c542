#include "grid_preconditioner.h"

#include <algorithm>
#include <array>

#include "hfgrid/core/error.h"
#include "parallel.h"

namespace hfgrid::emulator::detail {

namespace {
std::size_t uz(Index i) { return static_cast<std::size_t>(i); }
/// Coarsening stops at this many cells (dense Cholesky; the W-cycle visits it 2^(levels-1) times).
constexpr Index kCoarsestCells = 64;
/// Iterations of the next level's cycle per coarse solve: 2 is the W-cycle.
constexpr int kCoarseIterations = 2;
/// A component of the fine link graph is supplied when one of its clamp terms exceeds this
/// fraction of the largest conductance: ring channels and switches are of the order of a
/// channel, the MOSFET model's junction leakage GMIN (1e-12 S) is 1e-8 of one.
constexpr double kSupplyRelative = 1e-6;

/// The stencil of P = m I + alpha G in the convention of multigrid_parts.h: the links of G scaled
/// by alpha where they are read (one hierarchy of G serves every alpha), the diagonal of P.
struct NewtonStencil {
  const float* d;
  const float* dinv;
  std::array<const float*, kMaxDims> w;
  float alpha;
  float link(int a, Index i) const { return alpha * w[uz(a)][i]; }
  float diag(Index i) const { return d[i]; }
  float inv(Index i) const { return dinv[i]; }
};
}  // namespace

bool GridPreconditioner::parallel(const Level& l) const { return threads_ > 1 && l.cells >= kParallelCells; }

void GridPreconditioner::clear_stencil(Level& l) {
  l.w.assign(uz(l.n), std::vector<float>(uz(l.cells), 0.0f));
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
  f.init(n, e, per, multigrid::SeamOrder::WholeLevel);
  clear_stencil(f);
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
    std::array<Index, kMaxDims> xc{};
    for (int a = 0; a < n; ++a) xc[uz(a)] = (c / f.s[uz(a)]) % e[uz(a)];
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
      const multigrid::LinkOf link = multigrid::link_of(f, xc, net.cell_of_state(r) - c);
      if (link.axis < 0) throw Error("multigrid preconditioner: the conductance matrix links non-neighbours");
      if (link.plus) f.w[uz(link.axis)][uz(c)] = static_cast<float>(wv / (link.twice ? 2.0 : 1.0));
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
  for (Index L = 0; L < l.lines; ++L)
    for (Index i = 0; i < l.e0; ++i) {
      const Index c = L * l.e0 + i;
      const double links =
          multigrid::incident_links(l, L, i, [&](int a, Index k) { return double(l.w[uz(a)][uz(k)]); });
      l.gdiag[uz(c)] = static_cast<float>(l.clamp[uz(c)] + links);
    }
  for (auto* v : {&l.d, &l.dinv, &l.x, &l.b, &l.r, &l.xs, &l.bs}) v->assign(uz(l.cells), 0.0f);
}

void GridPreconditioner::coarsen(Level& f, Level& c) {
  multigrid::coarsen_lines(f, c, multigrid::SeamOrder::WholeLevel);
  clear_stencil(c);
  std::array<float*, kMaxDims> cw{};
  for (int a = 0; a < c.n; ++a) cw[uz(a)] = c.w[uz(a)].data();
  multigrid::aggregate_links(
      f, c, threads_, [&](Index fc) { return f.keep.empty() || f.keep[uz(fc)] != 0.0f; },  // unsupplied: off
      [&](int a, Index fc) { return f.w[uz(a)][uz(fc)]; },
      [&](Index fc, Index cc) {
        c.clamp[uz(cc)] += f.clamp[uz(fc)];
        c.mass[uz(cc)] += f.mass[uz(fc)];
      },
      cw);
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
  // The coarsest level's matrix, assembled from its stencil (every cell: d > 0).
  const Level& c = lv_.back();
  const bool ok = coarsest_.factor(
      c, [&](Index i) { return double(c.d[uz(i)]); },
      [&](int a, Index i) { return alpha * c.w[uz(a)][uz(i)]; });
  if (!ok) throw Error("multigrid preconditioner: coarsest level is not positive definite");
}

void GridPreconditioner::smooth(Level& l, bool forward) {
  NewtonStencil st{l.d.data(), l.dinv.data(), {}, static_cast<float>(alpha_)};
  for (int a = 0; a < l.n; ++a) st.w[uz(a)] = l.w[uz(a)].data();
  multigrid::gauss_seidel(l, st, threads_, l.b.data(), l.x.data(), forward, forward);
}

void GridPreconditioner::residual(Level& l, int colour) {
  NewtonStencil st{l.d.data(), l.dinv.data(), {}, static_cast<float>(alpha_)};
  for (int a = 0; a < l.n; ++a) st.w[uz(a)] = l.w[uz(a)].data();
  const float* x = l.x.data();
  const float* b = l.b.data();
  float* r = l.r.data();
  const Index e0 = l.e0;
  for_range(l.lines, threads_, parallel(l), [&](Index L) {
    const Index base = L * e0;
    float* tmp = multigrid::scratch<float>(e0);
    multigrid::offaxis_sum<float>(l, st, L, x, tmp);
    multigrid::add_axis0<float>(st, e0, base, x + base, tmp);
    Index start = 0, step = 1;
    if (colour >= 0) {
      // Only cells of `colour`: the other colour was relaxed last, its residual is 0.
      start = (colour + l.line_colour[uz(L)]) & 1;
      step = 2;
      for (Index i = 1 - start; i < e0; i += 2) r[base + i] = 0.0f;
    }
    for (Index i = start; i < e0; i += step)
      r[base + i] = b[base + i] - (st.diag(base + i) * x[base + i] - tmp[i]);
  });
}

void GridPreconditioner::cycle(std::size_t k) {
  Level& l = lv_[k];
  if (k + 1 == lv_.size()) {
    coarsest_.solve(l.b.data(), l.x.data());
    return;
  }
  // Pre-smoothing from x = 0 (red, whose neighbours are all black, still 0: x = b / d; then
  // black), and the residual: after a red-black sweep only on red, black was relaxed last.
  smooth(l, true);
  residual(l, l.seq_lines.empty() ? 0 : -1);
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
  // prolongation: x += P x_c (unsupplied cells: 0)
  multigrid::prolong_add(l, threads_, c.x.data(), l.x.data(), l.keep.empty() ? nullptr : l.keep.data());
  smooth(l, false);  // black, then red: the reverse order of the pre-smoothing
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
