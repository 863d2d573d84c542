#include "linear_stencil.h"

#include <algorithm>

#include "hfgrid/core/error.h"
#include "parallel.h"

namespace hfgrid::emulator::detail {

namespace {
std::size_t uz(Index i) { return static_cast<std::size_t>(i); }
constexpr Index kNone = -1;
}  // namespace

void LinearStencil::build(const Network& net, int threads) {
  if (net.params().model != ChannelModel::Linear)
    throw Error("linear stencil: the network's channel model is not linear");
  threads_ = std::max(threads, 1);
  const GridShape& shape = net.shape();
  n_ = shape.dims();
  Index size = 1;
  for (int a = 0; a < n_; ++a) {
    e_[uz(a)] = shape.extent(a);
    s_[uz(a)] = size;
    size *= e_[uz(a)];
  }
  cells_ = size;
  e0_ = e_[0];
  lines_ = cells_ / e0_;
  const std::size_t na = uz(std::max(n_ - 1, 0));
  lp_.assign(uz(lines_) * na, kNone);
  lm_.assign(uz(lines_) * na, kNone);
  for (Index L = 0; L < lines_; ++L) {
    const Index base = L * e0_;
    for (int a = 1; a < n_; ++a) {
      const Index ea = e_[uz(a)], sa = s_[uz(a)], xa = (base / sa) % ea;
      if (ea < 2) continue;
      const bool per = shape.periodic(a);
      lp_[uz(L) * na + uz(a - 1)] = xa + 1 < ea ? base + sa : (per ? base - (ea - 1) * sa : kNone);
      lm_[uz(L) * na + uz(a - 1)] = xa >= 1 ? base - sa : (per ? base + (ea - 1) * sa : kNone);
    }
  }
  const Index ns = net.states();
  const double inv_c = 1.0 / net.c_node_farad();
  // G = -dI/dv (constant for the linear model) and i_s = I(0).
  std::vector<double> zero(uz(ns), 0.0), jac(uz(net.nnz())), i0(uz(ns));
  net.jacobian(zero.data(), jac.data());
  net.currents(zero.data(), i0.data());
  g_csc_.resize(jac.size());
  for (std::size_t k = 0; k < jac.size(); ++k) g_csc_[k] = -jac[k];

  w_.assign(uz(n_), std::vector<double>(uz(cells_), 0.0));
  gdiag_.assign(uz(cells_), 0.0);
  source_.assign(uz(cells_), 0.0);
  zeros_.assign(uz(e0_), 0.0);
  cell_of_state_.resize(uz(ns));
  identity_map_ = ns == cells_;
  const auto& cp = net.col_ptr();
  const auto& ri = net.row_idx();
  for (Index s = 0; s < ns; ++s) {
    const Index c = net.cell_of_state(s);
    cell_of_state_[uz(s)] = c;
    identity_map_ = identity_map_ && c == s;
    source_[uz(c)] = i0[uz(s)] * inv_c;
    for (std::int64_t k = cp[uz(s)]; k < cp[uz(s) + 1]; ++k) {
      const Index r = ri[uz(k)];
      const double g = g_csc_[uz(k)] * inv_c;
      if (r == s) {
        gdiag_[uz(c)] = g;
        continue;
      }
      // Column s of the symmetric G is row s: store the link at its lower end as a +1 link (half
      // at each end when a periodic axis of extent 2 joins the two cells twice).
      const Index delta = net.cell_of_state(r) - c;
      bool matched = false;
      for (int a = 0; a < n_ && !matched; ++a) {
        const Index ea = e_[uz(a)], sa = s_[uz(a)], xa = (c / sa) % ea;
        const bool per = shape.periodic(a) && ea > 1;
        const Index plus = xa + 1 < ea ? sa : (per ? -(ea - 1) * sa : cells_);
        const Index minus = xa >= 1 ? -sa : (per ? (ea - 1) * sa : cells_);
        if (delta == plus) {
          w_[uz(a)][uz(c)] = -g / (plus == minus ? 2.0 : 1.0);
          matched = true;
        } else if (delta == minus) {
          matched = true;
        }
      }
      if (!matched) throw Error("linear stencil: the conductance matrix links cells that are not neighbours");
    }
  }
  if (!identity_map_) {
    v_cells_.assign(uz(cells_), 0.0);  // cells that are not state nodes stay at 0 (no links)
    out_cells_.assign(uz(cells_), 0.0);
  }
}

void LinearStencil::apply(const double* v_in, double* out_in, bool with_source) const {
  const double* v = v_in;
  double* out = out_in;
  const Index ns = static_cast<Index>(cell_of_state_.size());
  if (!identity_map_) {
    for (Index s = 0; s < ns; ++s) v_cells_[uz(cell_of_state_[uz(s)])] = v_in[s];
    v = v_cells_.data();
    out = out_cells_.data();
  }
  const std::size_t na = uz(std::max(n_ - 1, 0));
  const double* w0 = w_[0].data();
  const double src = with_source ? 1.0 : 0.0;
  const Index e0 = e0_;
  for_range(lines_, threads_, threads_ > 1, [&](Index L) {
    const Index base = L * e0;
    std::array<const double*, kMaxDims> vp{}, vm{}, wp{}, wm{};
    for (int a = 1; a < n_; ++a) {
      const Index pb = lp_[uz(L) * na + uz(a - 1)], mb = lm_[uz(L) * na + uz(a - 1)];
      vp[uz(a)] = v + (pb == kNone ? base : pb);  // a missing + neighbour has weight 0
      wp[uz(a)] = w_[uz(a)].data() + base;
      vm[uz(a)] = v + (mb == kNone ? base : mb);
      wm[uz(a)] = mb == kNone ? zeros_.data() : w_[uz(a)].data() + mb;
    }
    for (Index i = 0; i < e0; ++i) {
      const Index c = base + i;
      const Index right = i + 1 < e0 ? c + 1 : base, left = i > 0 ? c - 1 : base + e0 - 1;
      double t = w0[c] * v[right] + w0[left] * v[left];  // non-periodic ends carry weight 0
      for (int a = 1; a < n_; ++a) t += wp[uz(a)][i] * vp[uz(a)][i] + wm[uz(a)][i] * vm[uz(a)][i];
      // eq.: C dv/dt = i_s - G v, with G v = G_cc v_c - sum of links w v_neighbour
      out[c] = src * source_[uz(c)] - (gdiag_[uz(c)] * v[c] - t);
    }
  });
  if (!identity_map_)
    for (Index s = 0; s < ns; ++s) out_in[s] = out_cells_[uz(cell_of_state_[uz(s)])];
}

}  // namespace hfgrid::emulator::detail
