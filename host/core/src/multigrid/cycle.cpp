// The core multigrid's preconditioner: the cycle (smoother, fused residual and restriction,
// coarse correction, prolongation) and the K-cycle that solves the Krylov levels.
#include "hierarchy.h"

#include <algorithm>
#include <array>

namespace hfgrid::multigrid {

namespace {

/// The smoother of multigrid_parts.h on the level's stencil view.
void smooth(const Level& lv, int threads, const float* b, float* x, bool forward, bool zero_guess) {
  with_stencil(lv, [&](const auto& st) { gauss_seidel(lv, st, threads, b, x, forward, zero_guess); });
}

/// c.b = P^T (b - A x): the residual of the fine level f summed over each box, line by line (the
/// residual of a line first, so that both loops vectorise).
void residual_restrict(const Level& f, Level& c, int threads, const float* b, const float* x) {
  float* cb = c.b.data();
  with_stencil(f, [&](const auto& st) {
    for_range(c.lines, threads, f.cells >= kParallelCells, [&](Index L) {
      const Index cbase = L * c.e0;
      std::fill(cb + cbase, cb + cbase + c.e0, 0.0f);
      float* tmp = scratch<float>(f.e0);
      const Index pairs = f.e0 / 2;
      for (Index k = c.child_begin[uz(L)]; k < c.child_begin[uz(L + 1)]; ++k) {
        const Index fl = c.child_lines[uz(k)];
        const Index fbase = fl * f.e0;
        if (f.n <= 2 && f.e0 > 1) {  // the residual in one loop (multigrid_parts.h, with_axis1_lines)
          const Index e0 = f.e0;
          const float* xl = x + fbase;
          with_axis1_lines(f, fl, [&](auto p, auto m, Index pb, Index mb) {
            constexpr bool kP = decltype(p)::value, kM = decltype(m)::value;
            auto res = [&](Index i, float nb) {
              return keep(st, fbase + i, b[fbase + i] - st.diag(fbase + i) * xl[i] + nb);
            };
            tmp[0] = res(
                0, axis1_at<kP, kM, float>(st, fbase, pb, mb, x, 0) + axis0_at<float>(st, e0, fbase, xl, 0));
            for (Index i = 1; i < e0 - 1; ++i)
              tmp[i] = res(i, axis1_at<kP, kM, float>(st, fbase, pb, mb, x, i) +
                                  st.link(0, fbase + i) * xl[i + 1] + st.link(0, fbase + i - 1) * xl[i - 1]);
            tmp[e0 - 1] = res(e0 - 1, axis1_at<kP, kM, float>(st, fbase, pb, mb, x, e0 - 1) +
                                          axis0_at<float>(st, e0, fbase, xl, e0 - 1));
          });
          for (Index j = 0; j < pairs; ++j) cb[cbase + j] += tmp[2 * j] + tmp[2 * j + 1];
          if (f.e0 & 1) cb[cbase + pairs] += tmp[f.e0 - 1];
          continue;
        }
        offaxis_sum<float>(f, st, fl, x, tmp);
        add_axis0<float>(st, f.e0, fbase, x + fbase, tmp);
        for (Index i = 0; i < f.e0; ++i)
          tmp[i] = keep(st, fbase + i, b[fbase + i] - st.diag(fbase + i) * x[fbase + i] + tmp[i]);
        for (Index j = 0; j < pairs; ++j) cb[cbase + j] += tmp[2 * j] + tmp[2 * j + 1];
        if (f.e0 & 1) cb[cbase + pairs] += tmp[f.e0 - 1];
      }
    });
  });
}

}  // namespace

void Hierarchy::cycle(int l, const float* b, float* x) {
  if (l == levels() - 1) {
    coarse_.solve(b, x);
    return;
  }
  const Level& f = levels_[uz(l)];
  for (int s = 0; s < p_.pre_smooth; ++s) smooth(f, threads_, b, x, true, s == 0);
  if (p_.pre_smooth == 0) std::fill(x, x + f.cells, 0.0f);
  Level& c = levels_[uz(l + 1)];
  residual_restrict(f, c, threads_, b, x);
  if (c.krylov && l + 1 < levels() - 1)
    kcycle(l + 1);
  else
    cycle(l + 1, c.b.data(), c.x.data());
  // Inactive cells of a weighted level may pick up values here; every link and diagonal entry of
  // theirs is zero. A unit level keeps them at zero (UnitStencil).
  prolong_add(f, threads_, c.x.data(), x, f.unit ? f.on.data() : nullptr);
  for (int s = 0; s < p_.post_smooth; ++s) smooth(f, threads_, b, x, false, false);
}

// K-cycle (Notay & Vassilevski 2008, Algorithm 2.1 with two inner FCG steps): on level l, solve
// A_l x = b approximately by flexible CG preconditioned with the cycle of level l.
void Hierarchy::kcycle(int l) {
  Level& lv = levels_[uz(l)];
  const WeightStencil st = weights_of(lv);  // never the fine level
  const bool pl = par(lv);
  float* x = lv.x.data();
  float* b = lv.b.data();
  float* v = lv.v.data();
  cycle(l, b, x);  // c1
  auto s1 = sum_range<2>(lv.lines, threads_, pl, [&](Index L, double* acc) {
    acc[0] += apply_line<float>(lv, st, L, x, v);  // rho1 = c1.A c1
    const Index base = L * lv.e0;
    acc[1] += dot_line(x + base, b + base, lv.e0);  // alpha1
  });
  const double rho1 = s1[0], alpha1 = s1[1];
  if (!(rho1 > 0.0)) return;
  const auto a1 = static_cast<float>(alpha1 / rho1);
  float* rt = lv.rt.data();
  auto s2 = sum_blocks<2>(lv.cells, threads_, pl, [&](Index k0, Index k1) {
    return axpy_norms(rt + k0, b + k0, a1, v + k0, k1 - k0);  // {rt.rt, b.b}
  });
  if (s2[0] <= p_.kcycle_threshold * p_.kcycle_threshold * s2[1]) {
    for_blocks(lv.cells, threads_, pl, [&](Index k0, Index k1) { scale_line(x + k0, a1, k1 - k0); });
    return;
  }
  float* c2 = lv.c2.data();
  float* wv = lv.wv.data();
  cycle(l, rt, c2);
  auto s3 = sum_range<3>(lv.lines, threads_, pl, [&](Index L, double* acc) {
    acc[1] += apply_line<float>(lv, st, L, c2, wv);  // beta = c2.A c2
    const Index base = L * lv.e0;
    const auto sums = dot2_line(c2 + base, v + base, rt + base, lv.e0);  // gamma, alpha2
    acc[0] += sums[0];
    acc[2] += sums[1];
  });
  const double gamma = s3[0], beta = s3[1], alpha2 = s3[2];
  const double rho2 = beta - gamma * gamma / rho1;
  if (!(rho2 > 0.0)) {
    for_blocks(lv.cells, threads_, pl, [&](Index k0, Index k1) { scale_line(x + k0, a1, k1 - k0); });
    return;
  }
  const auto f1 = static_cast<float>(alpha1 / rho1 - gamma * alpha2 / (rho1 * rho2));
  const auto f2 = static_cast<float>(alpha2 / rho2);
  for_blocks(lv.cells, threads_, pl,
             [&](Index k0, Index k1) { combine_line(x + k0, f1, c2 + k0, f2, k1 - k0); });
}

}  // namespace hfgrid::multigrid
