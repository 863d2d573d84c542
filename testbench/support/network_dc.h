// The exact DC point of the emulator's network, by CHOLMOD on its own nodal equations (switch
// resistances, mismatch and leakage included): the reference of the emulator's unit tests and of
// the co-simulation scoreboard (docs/analog-model.md, "Clamp topology"; docs/cosim.md).
#pragma once

#include <Eigen/CholmodSupport>
#include <vector>

#include "hfgrid/core/error.h"
#include "hfgrid/core/grid.h"
#include "hfgrid/core/laplace_system.h"
#include "hfgrid/emulator/emulator.h"

namespace hfgrid::test {

inline std::size_t dc_uz(Index i) { return static_cast<std::size_t>(i); }

/// The DC point of the linear network by CHOLMOD on G v = i_s (Network::jacobian / currents at
/// 0 V), over the nodes that G joins to a supply (a breadth-first search from the nodes whose
/// row of G has a positive sum: ring channels and switches); the other nodes (Neumann obstacles,
/// enclosed free regions) keep their charge, 0 V from a start at 0 V.
inline std::vector<double> cholmod_dc_from_zero(const emulator::Network& net) {
  const Index ns = net.states();
  std::vector<double> zero(dc_uz(ns), 0.0), jac(dc_uz(net.nnz())), i0(dc_uz(ns)), rowsum(dc_uz(ns), 0.0);
  net.jacobian(zero.data(), jac.data());
  net.currents(zero.data(), i0.data());
  const auto& cp = net.col_ptr();
  const auto& ri = net.row_idx();
  for (Index c = 0; c < ns; ++c)
    for (std::int64_t k = cp[dc_uz(c)]; k < cp[dc_uz(c) + 1]; ++k)
      rowsum[dc_uz(ri[dc_uz(k)])] -= jac[dc_uz(k)];
  std::vector<int> unknown(dc_uz(ns), -1);
  std::vector<Index> queue;
  for (Index s = 0; s < ns; ++s)
    if (rowsum[dc_uz(s)] > 1e-9) unknown[dc_uz(s)] = 0, queue.push_back(s);
  for (std::size_t q = 0; q < queue.size(); ++q)
    for (std::int64_t k = cp[dc_uz(queue[q])]; k < cp[dc_uz(queue[q]) + 1]; ++k) {
      const Index r = ri[dc_uz(k)];
      if (jac[dc_uz(k)] != 0.0 && unknown[dc_uz(r)] < 0) unknown[dc_uz(r)] = 0, queue.push_back(r);
    }
  int nu = 0;
  for (Index s = 0; s < ns; ++s)
    if (unknown[dc_uz(s)] == 0) unknown[dc_uz(s)] = nu++;
  std::vector<Eigen::Triplet<double>> trip;
  for (Index c = 0; c < ns; ++c)
    for (std::int64_t k = cp[dc_uz(c)]; k < cp[dc_uz(c) + 1]; ++k) {
      const Index r = ri[dc_uz(k)];
      if (unknown[dc_uz(r)] >= 0 && unknown[dc_uz(c)] >= 0)
        trip.emplace_back(unknown[dc_uz(r)], unknown[dc_uz(c)], -jac[dc_uz(k)] * 1e4);  // siemens x 1e4: O(1)
    }
  SparseMatrix gm(nu, nu);
  gm.setFromTriplets(trip.begin(), trip.end());
  Eigen::VectorXd b(nu);
  for (Index s = 0; s < ns; ++s)
    if (unknown[dc_uz(s)] >= 0) b[unknown[dc_uz(s)]] = i0[dc_uz(s)] * 1e4;
  Eigen::CholmodSupernodalLLT<SparseMatrix, Eigen::Lower> llt(gm);
  if (llt.info() != Eigen::Success) throw Error("network DC reference: CHOLMOD failed to factorise G");
  const Eigen::VectorXd x = llt.solve(b);
  std::vector<double> v(dc_uz(ns), 0.0);
  for (Index s = 0; s < ns; ++s)
    if (unknown[dc_uz(s)] >= 0) v[dc_uz(s)] = x[unknown[dc_uz(s)]];
  return v;
}

/// Per cell: the CHOLMOD DC point of a linear network (cholmod_dc_from_zero) at its state
/// nodes, the clamp voltage at ideally clamped cells.
inline std::vector<double> network_dc_per_cell(const emulator::Network& net) {
  const std::vector<double> vs = cholmod_dc_from_zero(net);
  const Index cells = net.shape().size();
  std::vector<double> v(dc_uz(cells));
  for (Index c = 0; c < cells; ++c) {
    const Index s = net.state_of_cell(c);
    v[dc_uz(c)] = s >= 0 ? vs[dc_uz(s)] : net.clamp_voltage(c);
  }
  return v;
}

/// The exact DC voltage of every cell: CHOLMOD on the network's own nodal equations (linear
/// model), or the emulator's Newton DC point (MOSFET model, converged to 1e-10 V steps).
inline std::vector<double> exact_dc_per_cell(const Grid& g, const emulator::EmulatorParams& p) {
  if (p.model == emulator::ChannelModel::Mosfet) {
    emulator::Emulator e(g, p);
    return e.dc_voltages();
  }
  return network_dc_per_cell(emulator::Network(g, p, emulator::channel_w_um(p.process, p.body_effect),
                                               p.process.v_gate_volt, p.process.v_high_volt));
}

}  // namespace hfgrid::test
