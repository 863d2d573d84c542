#include "hfgrid/planner/wide_cholesky.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "hfgrid/core/error.h"
#include "hfgrid/core/stopwatch.h"
#include "hfgrid/core/suitesparse_library.h"

namespace hfgrid {

namespace {

/// Flops per entry of L above which CHOLMOD factors supernodally (see analyze()).
constexpr double kSupernodalSwitch = 400.0;

}  // namespace

// CHOLMOD's workspace and the factor (int interface), quiet (Session). CHOLMOD is loaded at the
// first factorisation (hfgrid/core/suitesparse_library.h).
struct WideCholesky::Impl : suitesparse::Session<int> {};

WideCholesky::WideCholesky() : impl_(std::make_unique<Impl>()) {}
WideCholesky::~WideCholesky() = default;
WideCholesky::WideCholesky(WideCholesky&&) noexcept = default;
WideCholesky& WideCholesky::operator=(WideCholesky&&) noexcept = default;

void WideCholesky::factor(const SparseMatrix& a, std::span<const int> band) {
  analyze(a, band);
  factorize(a);
}

void WideCholesky::analyze(const SparseMatrix& a_in, std::span<const int> band, bool simplicial) {
  const int n = static_cast<int>(a_in.rows());
  if (a_in.cols() != n || static_cast<int>(band.size()) != n)
    throw Error("WideCholesky::analyze: matrix and band sizes disagree");
  stats_ = {};
  stats_.unknowns = n;
  impl_->release_factor();
  if (n == 0) return;
  SparseMatrix a = a_in;
  a.makeCompressed();

  // Constrained minimum-degree ordering: set 0 (the farthest band) first.
  auto t0 = SteadyClock::now();
  const int max_band = *std::max_element(band.begin(), band.end());
  std::vector<int> cmember(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i)
    cmember[static_cast<std::size_t>(i)] = max_band - band[static_cast<std::size_t>(i)];
  stats_.bands = max_band + 1;
  std::vector<int> perm(static_cast<std::size_t>(n));
  double control[CAMD_CONTROL];
  double info[CAMD_INFO];
  impl_->lib.camd_defaults(control);
  const int st = impl_->lib.camd_order(n, a.outerIndexPtr(), a.innerIndexPtr(), perm.data(), control, info,
                                       cmember.data());
  if (st != CAMD_OK && st != CAMD_OK_BUT_JUMBLED)
    throw Error("camd_order failed with status " + std::to_string(st));
  stats_.order_s = seconds_since(t0);

  t0 = SteadyClock::now();
  cholmod_sparse view = suitesparse::symmetric_view(a);
  cholmod_common& c = impl_->common;
  c.nmethods = 1;
  c.method[0].ordering = CHOLMOD_GIVEN;
  c.postorder = 1;  // an etree postorder yields the same factor entries (same elimination DAG)
  // CHOLMOD chooses between the simplicial and the supernodal factorisation by flops per entry
  // of L. Measured here on 2-D maps, the simplicial one is 5-8x faster up to about 60 flops per
  // entry (a 256^2 street map has 45, where CHOLMOD's default switch of 40 picks supernodal),
  // and still as fast at 141 (Milan_2_256 scaled to 1024^2: 2.4 s simplicial, 2.3-3.2 s
  // supernodal), where the supernodal code's per-supernode OpenMP regions (libgomp futex calls,
  // 30-50% system time) make two factorisations on two threads cost twice the CPU time of
  // the simplicial ones; 3-D C-spaces (thousands of flops per entry) stay supernodal.
  // Both are left in LL^T form and walked by solve().
  c.supernodal = simplicial ? CHOLMOD_SIMPLICIAL : CHOLMOD_AUTO;
  c.supernodal_switch = kSupernodalSwitch;
  c.final_ll = 1;
  c.final_super = 1;
  impl_->factor = impl_->lib.analyze_p(&view, perm.data(), nullptr, 0, &c);
  if (impl_->factor == nullptr || c.status < CHOLMOD_OK)
    throw Error("cholmod_analyze_p failed (status " + std::to_string(c.status) + ")");
  stats_.nnz_l = c.lnz;
  stats_.flops = c.fl;
  stats_.supernodal = impl_->factor->is_super != 0;
  stats_.analyze_s = seconds_since(t0);
}

void WideCholesky::factorize(const SparseMatrix& a_in) {
  if (stats_.unknowns == 0) return;
  if (impl_->factor == nullptr || a_in.rows() != stats_.unknowns || a_in.cols() != stats_.unknowns)
    throw Error("WideCholesky::factorize: no analysis of a matrix of this size");
  const auto t0 = SteadyClock::now();
  SparseMatrix a = a_in;
  a.makeCompressed();
  cholmod_sparse view = suitesparse::symmetric_view(a);
  cholmod_common& c = impl_->common;
  impl_->lib.factorize(&view, impl_->factor, &c);
  if (c.status != CHOLMOD_OK || impl_->factor->minor < impl_->factor->n)
    throw Error("cholmod_factorize failed: the Laplace matrix is not positive definite (status " +
                std::to_string(c.status) + ")");
  if (!impl_->factor->is_ll) throw Error("CHOLMOD returned an LDL^T factor; LL^T expected");
  stats_.factor_s = seconds_since(t0);
}

WideCholesky WideCholesky::copy_symbolic() const {
  WideCholesky out;
  out.stats_ = stats_;
  out.stats_.factor_s = out.stats_.solve_s = 0.0;
  if (impl_->factor == nullptr) return out;
  if (impl_->factor->xtype != CHOLMOD_PATTERN)
    throw Error("WideCholesky::copy_symbolic: the factor is already numeric");
  // copy the settings analyze() chose, so factorize() behaves the same in the copy
  out.impl_->common.nmethods = impl_->common.nmethods;
  out.impl_->common.method[0].ordering = impl_->common.method[0].ordering;
  out.impl_->common.postorder = impl_->common.postorder;
  out.impl_->common.supernodal = impl_->common.supernodal;
  out.impl_->common.supernodal_switch = impl_->common.supernodal_switch;
  out.impl_->common.final_ll = impl_->common.final_ll;
  out.impl_->common.final_super = impl_->common.final_super;
  out.impl_->factor = impl_->lib.copy_factor(impl_->factor, &out.impl_->common);
  if (out.impl_->factor == nullptr) throw Error("cholmod_copy_factor failed (out of memory?)");
  return out;
}

namespace {

/// The two substitutions L y = x, L^T u = y in place on x (the permuted numbering of the factor
/// f, LL^T form). Every term added is nonnegative for b >= 0 (wide_cholesky.h); columns whose y
/// is zero are skipped, so a unit right-hand side costs its elimination-tree path forwards.
void substitute(const cholmod_factor* f, std::vector<Wide>& x) {
  const double* lx = static_cast<const double*>(f->x);
  if (f->is_super) {
    const int* super = static_cast<const int*>(f->super);
    const int* pi = static_cast<const int*>(f->pi);
    const int* px = static_cast<const int*>(f->px);
    const int* rows = static_cast<const int*>(f->s);
    const auto nsuper = static_cast<int>(f->nsuper);
    // Forward substitution L y = P b, supernode by supernode (column-oriented):
    // y_j /= l_jj, then y_r += |l_rj| y_j for the rows r below j (all terms >= 0).
    for (int s = 0; s < nsuper; ++s) {
      const int k1 = super[s], nscol = super[s + 1] - k1;
      const int psi = pi[s], nsrow = pi[s + 1] - psi;
      const double* block = lx + px[s];  // nsrow x nscol, column-major
      for (int jj = 0; jj < nscol; ++jj) {
        const double* col = block + static_cast<std::ptrdiff_t>(jj) * nsrow;
        Wide& yj = x[static_cast<std::size_t>(k1 + jj)];
        if (yj.is_zero()) continue;
        yj = yj * (1.0 / col[jj]);
        for (int ii = jj + 1; ii < nsrow; ++ii)
          add_scaled(x[static_cast<std::size_t>(rows[psi + ii])], -col[ii], yj);
      }
    }
    // Back substitution L^T u = y (a dot product down each column of L).
    for (int s = nsuper - 1; s >= 0; --s) {
      const int k1 = super[s], nscol = super[s + 1] - k1;
      const int psi = pi[s], nsrow = pi[s + 1] - psi;
      const double* block = lx + px[s];
      for (int jj = nscol - 1; jj >= 0; --jj) {
        const double* col = block + static_cast<std::ptrdiff_t>(jj) * nsrow;
        Wide acc = x[static_cast<std::size_t>(k1 + jj)];
        for (int ii = jj + 1; ii < nsrow; ++ii)
          add_scaled(acc, -col[ii], x[static_cast<std::size_t>(rows[psi + ii])]);
        x[static_cast<std::size_t>(k1 + jj)] = acc * (1.0 / col[jj]);
      }
    }
    return;
  }
  // Simplicial LL^T: column j holds p[j] .. p[j] + nz[j] - 1, its diagonal first.
  const auto n = static_cast<Index>(f->n);
  const int* cp = static_cast<const int*>(f->p);
  const int* ci = static_cast<const int*>(f->i);
  const int* cnz = static_cast<const int*>(f->nz);
  for (Index j = 0; j < n; ++j) {
    const int p0 = cp[j], p1 = cp[j] + cnz[j];
    Wide& yj = x[static_cast<std::size_t>(j)];
    if (yj.is_zero()) continue;
    yj = yj * (1.0 / lx[p0]);
    for (int k = p0 + 1; k < p1; ++k) add_scaled(x[static_cast<std::size_t>(ci[k])], -lx[k], yj);
  }
  // Back substitution u_j = (y_j + sum_k |l_kj| u_k) / l_jj, summed in double at a reference
  // exponent R: each term m_k 2^(e_k - R) is scaled exactly by a power of two built from its bits,
  // so the sum rounds as add_scaled's would, without a renormalisation per term. R is the
  // exponent of the column's first row below the diagonal (its parent in the elimination tree),
  // so the largest term is at least 2^0 of 2^R; should it exceed 2^960 of it (a double could
  // overflow), or the parent be zero, the column is summed again at its largest exponent. A term
  // below 2^-1022 of the largest is dropped, as add_scaled drops it.
  constexpr std::int64_t kNone = std::numeric_limits<std::int64_t>::min();
  constexpr std::int64_t kMaxShift = 960;
  for (Index j = n - 1; j >= 0; --j) {
    const int p0 = cp[j], p1 = cp[j] + cnz[j];
    const Wide xj = x[static_cast<std::size_t>(j)];
    // the column's sum at exponent ref, and the largest shift of a nonzero term above ref
    // (pow2 of -1023, the clamp's floor, is 0: such a term is dropped)
    auto sum_at = [&](std::int64_t ref, std::int64_t& dmax) {
      auto term = [&](const Wide& w, double c) {
        const std::int64_t d = w.e - ref;
        dmax = std::max(dmax, w.m > 0.0 ? d : std::int64_t{0});
        return c * w.m * wide_detail::pow2(std::clamp<std::int64_t>(d, -1023, 1023));
      };
      double sum = term(xj, 1.0);
      for (int k = p0 + 1; k < p1; ++k) sum += term(x[static_cast<std::size_t>(ci[k])], -lx[k]);
      return sum;
    };
    std::int64_t ref = kNone, dmax = 0;
    double sum = 0.0;
    if (p1 > p0 + 1 && x[static_cast<std::size_t>(ci[p0 + 1])].m > 0.0) {
      ref = x[static_cast<std::size_t>(ci[p0 + 1])].e;
      sum = sum_at(ref, dmax);
    }
    if (ref == kNone || dmax > kMaxShift) {  // again at the column's largest exponent
      ref = kNone;
      if (xj.m > 0.0) ref = xj.e;
      for (int k = p0 + 1; k < p1; ++k) {
        const Wide& w = x[static_cast<std::size_t>(ci[k])];
        if (w.m > 0.0) ref = std::max(ref, w.e);
      }
      if (ref == kNone) continue;  // u_j = 0
      sum = sum_at(ref, dmax);
    }
    x[static_cast<std::size_t>(j)] = wide_detail::normalize(sum * (1.0 / lx[p0]), ref);
  }
}

}  // namespace

std::vector<Wide> WideCholesky::solve(const Eigen::VectorXd& b) {
  const auto t0 = SteadyClock::now();
  const Index n = stats_.unknowns;
  if (b.size() != n) throw Error("WideCholesky::solve: right-hand side of the wrong size");
  std::vector<Wide> out(static_cast<std::size_t>(n));
  if (n == 0) return out;
  const cholmod_factor* f = impl_->factor;
  const int* perm = static_cast<const int*>(f->Perm);
  // L is the factor of P A P^T: work in the permuted numbering, x[k] = (P b)_k.
  std::vector<Wide> x(static_cast<std::size_t>(n));
  for (Index k = 0; k < n; ++k) x[static_cast<std::size_t>(k)] = Wide::from_double(b[perm[k]]);
  substitute(f, x);
  for (Index k = 0; k < n; ++k) out[static_cast<std::size_t>(perm[k])] = x[static_cast<std::size_t>(k)];
  stats_.solve_s = seconds_since(t0);
  return out;
}

void WideCholesky::solve_unit(Index i, std::vector<Wide>& x) const {
  const Index n = stats_.unknowns;
  if (i < 0 || i >= n)
    throw Error("WideCholesky::solve_unit: unknown " + std::to_string(i) + " out of range");
  const cholmod_factor* f = impl_->factor;
  if (f == nullptr || f->xtype == CHOLMOD_PATTERN) throw Error("WideCholesky::solve_unit: no numeric factor");
  const int* perm = static_cast<const int*>(f->Perm);
  x.assign(static_cast<std::size_t>(n), Wide{});
  for (Index k = 0; k < n; ++k)
    if (perm[k] == i) x[static_cast<std::size_t>(k)] = Wide{1.0, 0};
  substitute(f, x);
}

std::span<const int> WideCholesky::permutation() const {
  const cholmod_factor* f = impl_->factor;
  if (f == nullptr || stats_.unknowns == 0) return {};
  return {static_cast<const int*>(f->Perm), static_cast<std::size_t>(stats_.unknowns)};
}

double WideCholesky::smallest_offdiagonal() const {
  const cholmod_factor* f = impl_->factor;
  if (f == nullptr || f->xtype == CHOLMOD_PATTERN || stats_.unknowns == 0)
    return std::numeric_limits<double>::infinity();
  const double* lx = static_cast<const double*>(f->x);
  double smallest = std::numeric_limits<double>::infinity();
  // a supernodal factor stores explicit zeros in its relaxed supernodes: no test of underflow
  if (f->is_super) throw Error("WideCholesky::smallest_offdiagonal: needs a simplicial factor");
  const int* cp = static_cast<const int*>(f->p);
  const int* cnz = static_cast<const int*>(f->nz);
  for (std::size_t j = 0; j < f->n; ++j)
    for (int k = cp[j] + 1; k < cp[j] + cnz[j]; ++k) smallest = std::min(smallest, std::abs(lx[k]));
  return smallest;
}

}  // namespace hfgrid
