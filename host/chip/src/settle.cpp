#include "hfgrid/chip/settle.h"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "hfgrid/core/error.h"
#include "hfgrid/core/grid_algorithms.h"

namespace hfgrid {

double empty_array_tau_s(unsigned n, const ChipAnalogSpec& spec) {
  const double s = std::sin(std::numbers::pi / (2.0 * (n + 1.0)));
  return spec.rc_s() / (8.0 * s * s);
}

SettleBound settle_bound(const std::vector<CellKind>& cells, unsigned width, unsigned height,
                         const ChipAnalogSpec& spec, unsigned adc_bits, double error_lsb) {
  const Index w = width, h = height, n = w * h;
  if (static_cast<Index>(cells.size()) != n)
    throw InputError("settle bound: " + std::to_string(cells.size()) + " cells for a " + std::to_string(w) +
                     "x" + std::to_string(h) + " array");
  if (!(spec.r_on_ohm > 0.0) || !(spec.c_node_farad > 0.0) || !(spec.clock_hz > 0.0) ||
      !(spec.r_switch_ohm >= 0.0) || !std::isfinite(spec.r_on_ohm * spec.c_node_farad * spec.clock_hz))
    throw InputError(
        "settle bound: chip spec needs r_on_ohm, c_node_farad, clock_hz > 0 and r_switch_ohm >= 0");
  if (!(error_lsb > 0.0)) throw InputError("settle bound: error_lsb must be positive");
  // With rail clamps the free cells form the ideal-clamp network; each clamped node is an RC of
  // its own (eigenvalue g_switch in units of 1/R_on), taken into lambda_min at the end.
  const bool ideal = spec.r_switch_ohm == 0.0 || spec.rail_clamps;
  const double g_switch =
      spec.r_switch_ohm == 0.0 ? 0.0 : spec.r_on_ohm / spec.r_switch_ohm;  // units of 1/R_on

  // state nodes: every non-Neumann cell (ideal clamps: every unclamped one)
  auto is_node = [&](Index c) {
    const CellKind k = cells[static_cast<std::size_t>(c)];
    return k != CellKind::NeumannObstacle && (!ideal || !is_clamped(k));
  };
  auto neighbours = [&](Index c, Index out[4]) {  // -1 for the ring
    const Index x = c % w, y = c / w;
    out[0] = y > 0 ? c - w : -1;
    out[1] = x > 0 ? c - 1 : -1;
    out[2] = x + 1 < w ? c + 1 : -1;
    out[3] = y + 1 < h ? c + w : -1;
  };
  // components of the state nodes: an on channel joins two neighbouring state nodes, so they are
  // the grid components of the state-node cells; grounded = holds a clamp node, touches an ideal
  // clamp, or touches the ring
  const ComponentLabels comps = label_components(GridShape({w, h}), is_node);
  auto grounds = [&](Index c) {
    if (!ideal && is_clamped(cells[static_cast<std::size_t>(c)])) return true;
    Index nb[4];
    neighbours(c, nb);
    for (Index b : nb)
      if (b < 0 || (cells[static_cast<std::size_t>(b)] != CellKind::NeumannObstacle && !is_node(b)))
        return true;  // the ring, or an ideally clamped neighbour
    return false;
  };
  std::vector<char> comp_grounded(static_cast<std::size_t>(comps.count()), 0);
  for (Index c = 0; c < n; ++c)
    if (is_node(c) && grounds(c)) comp_grounded[static_cast<std::size_t>(comps.of(c))] = 1;

  SettleBound out;
  std::vector<Index> row(static_cast<std::size_t>(n), -1);
  std::vector<Index> slot_of_comp(static_cast<std::size_t>(comps.count()), -1);
  std::vector<std::size_t> slot;  // per row: its component's slot (the grounded components numbered)
  std::size_t nc = 0;
  for (Index c = 0; c < n; ++c) {
    if (!is_node(c)) continue;
    const auto comp = static_cast<std::size_t>(comps.of(c));
    if (!comp_grounded[comp]) {
      out.floating += cells[static_cast<std::size_t>(c)] == CellKind::Free;
      continue;
    }
    if (slot_of_comp[comp] < 0) slot_of_comp[comp] = static_cast<Index>(nc++);
    row[static_cast<std::size_t>(c)] = static_cast<Index>(slot.size());
    slot.push_back(static_cast<std::size_t>(slot_of_comp[comp]));
  }
  const auto m = static_cast<Index>(slot.size());
  out.nodes = m;
  const double ln_factor = std::log(std::sqrt(static_cast<double>(std::max<Index>(m, 1))) *
                                    std::ldexp(1.0, static_cast<int>(adc_bits)) / error_lsb);
  if (m == 0) {
    out.cycles = 1;
    return out;
  }
  // L in units of 1/R_on: 1 per on channel, the switch conductance on finite clamp nodes
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(static_cast<std::size_t>(5 * m));
  for (Index c = 0; c < n; ++c) {
    const Index r = row[static_cast<std::size_t>(c)];
    if (r < 0) continue;
    double diag = !ideal && is_clamped(cells[static_cast<std::size_t>(c)]) ? g_switch : 0.0;
    Index nb[4];
    neighbours(c, nb);
    for (Index b : nb) {
      if (b >= 0 && cells[static_cast<std::size_t>(b)] == CellKind::NeumannObstacle) continue;  // channel off
      diag += 1.0;
      if (b >= 0 && row[static_cast<std::size_t>(b)] >= 0)
        t.emplace_back(r, row[static_cast<std::size_t>(b)], -1.0);
    }
    t.emplace_back(r, r, diag);
  }
  Eigen::SparseMatrix<double> a(m, m);
  a.setFromTriplets(t.begin(), t.end());
  Eigen::SimplicialLLT<Eigen::SparseMatrix<double>> llt(a);
  if (llt.info() != Eigen::Success)
    throw Error("settle bound: the network's Laplacian is not positive definite");

  // per-component normalisation (slot): no underflow in slow-decaying components
  Eigen::VectorXd x = Eigen::VectorXd::Ones(m);
  double best_rho = std::numeric_limits<double>::infinity();  // upper bound of rho(L^-1) = 1/lambda_min
  double rho_ray = 0.0;                                       // lower estimate of it
  for (int it = 1; it <= 500; ++it) {
    const Eigen::VectorXd y = llt.solve(x);
    std::vector<double> cmax(nc, 0.0), cxx(nc, 0.0), cxy(nc, 0.0), cymax(nc, 0.0);
    for (Index i = 0; i < m; ++i) {
      const std::size_t s = slot[static_cast<std::size_t>(i)];
      const double xi = x[i], yi = y[i];
      cmax[s] = std::max(cmax[s], yi / xi);  // Collatz-Wielandt: x > 0, L^-1 >= 0
      cxx[s] += xi * xi;
      cxy[s] += xi * yi;
      cymax[s] = std::max(cymax[s], yi);
    }
    const double rho = *std::max_element(cmax.begin(), cmax.end());
    best_rho = std::min(best_rho, rho);
    double ray = 0.0;
    for (std::size_t s = 0; s < nc; ++s) ray = std::max(ray, cxy[s] / cxx[s]);
    rho_ray = std::max(rho_ray, ray);
    out.iterations = it;
    for (Index i = 0; i < m; ++i) x[i] = y[i] / cymax[slot[static_cast<std::size_t>(i)]];
    if (best_rho <= rho_ray * (1.0 + 1e-4)) break;
  }
  if (spec.rail_clamps && g_switch > 0.0) {  // the clamped nodes' own decay (docs/chip-driver.md §2)
    best_rho = std::max(best_rho, 1.0 / g_switch);
    rho_ray = std::max(rho_ray, 1.0 / g_switch);
  }
  out.lambda_min = 1.0 / best_rho;
  out.lambda_ray = 1.0 / rho_ray;
  out.tau_s = spec.rc_s() * best_rho;
  out.settle_s = out.tau_s * ln_factor;
  out.cycles =
      std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::ceil(out.settle_s * spec.clock_hz)));
  return out;
}

std::uint64_t settle_cycles_for(const SettleBound& bound, std::uint64_t fixed_cycles, double margin) {
  if (fixed_cycles != 0) return fixed_cycles;
  return static_cast<std::uint64_t>(std::ceil(static_cast<double>(bound.cycles) * margin));
}

}  // namespace hfgrid
