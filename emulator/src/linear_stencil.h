// The linear model's nodal equations as a structured grid stencil, for the Krylov path:
// C dv/dt = I(v) = i_s - G v, where G is the nodal conductance matrix (channels, clamp switches,
// ring channels: a weighted 2n-point stencil plus a diagonal) and i_s the current the supplies
// drive into each node at v = 0. Both come from the network itself (G = -dI/dv, i_s = I(0);
// exact for the linear model, whose currents are affine in v), so this is the same system as
// Network::currents, only evaluated cell by cell in gather form (no scatter over channels), in
// double precision, with OpenMP over grid lines.
#pragma once

#include <array>
#include <vector>

#include "hfgrid/core/grid.h"
#include "hfgrid/emulator/network.h"

namespace hfgrid::emulator::detail {

class LinearStencil {
 public:
  /// Reads G and i_s off a linear-model network. Throws Error for a MOSFET network or a G that
  /// is not a grid stencil.
  void build(const Network& net, int threads);
  /// out = (i_s - G v) / C (volts per second): the right-hand side of CVODE's ODE.
  void rhs(const double* v_volt, double* out) const { apply(v_volt, out, true); }
  /// out = J v = -G v / C: the Jacobian-vector product.
  void jv(const double* v, double* out) const { apply(v, out, false); }
  /// The conductances G on the network's CSC pattern (siemens), as read by build().
  const std::vector<double>& g_values() const { return g_csc_; }

 private:
  void apply(const double* v, double* out, bool with_source) const;

  int n_ = 1;
  std::array<Index, kMaxDims> e_{}, s_{};
  Index cells_ = 0, e0_ = 1, lines_ = 0;
  std::vector<Index> lp_, lm_;          // [L * (n-1) + a-1]: +/- neighbour line, or -1
  std::vector<std::vector<double>> w_;  // w_[a][c]: +1 link along a, siemens / farad
  std::vector<double> zeros_;           // e0 zeros
  std::vector<double> gdiag_, source_;  // G_cc / C (1/s) and i_s / C (V/s), per cell
  std::vector<Index> cell_of_state_;
  bool identity_map_ = true;
  mutable std::vector<double> v_cells_, out_cells_;  // scratch when states are not cells
  std::vector<double> g_csc_;
  int threads_ = 1;
};

}  // namespace hfgrid::emulator::detail
