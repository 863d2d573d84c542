// The RC network: channel currents and their Jacobian.
#include "hfgrid/emulator/network.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "hfgrid/core/error.h"

namespace hfgrid::emulator {

namespace {

std::size_t uz(Index i) { return static_cast<std::size_t>(i); }

std::uint64_t splitmix64(std::uint64_t x) {
  // Steele, Lea & Flood, "Fast splittable pseudorandom number generators", OOPSLA 2014.
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

/// Drain current of a level-1 NMOS with vd >= vs and its conductances (ngspice mos1load.c,
/// Shichman & Hodges 1968): cutoff, linear and saturation regions with (1 + LAMBDA Vds).
struct Mos1 {
  double id = 0, gm = 0, gds = 0, gmbs = 0;
};

Mos1 mos1(const ProcessParams& p, bool body, double beta, double dvt, double vg, double vd, double vs) {
  Mos1 r;
  const double vgs = vg - vs, vds = vd - vs, vbs = -vs;  // bulk at ground
  double von = p.vt0_volt + dvt, arg = 0.0;
  if (body && p.gamma_sqrt_volt > 0.0) {
    const double sphi = std::sqrt(p.phi_volt);
    double sarg = vbs <= 0.0 ? std::sqrt(p.phi_volt - vbs) : sphi - vbs / (2.0 * sphi);
    if (sarg < 0.0) sarg = 0.0;
    von += p.gamma_sqrt_volt * (sarg - sphi);
    arg = sarg > 0.0 ? p.gamma_sqrt_volt / (2.0 * sarg) : 0.0;
  }
  const double vgst = vgs - von;
  if (vgst <= 0.0) return r;  // cutoff (level 1 has no subthreshold current)
  const double lam = p.lambda_per_volt;
  const double betap = beta * (1.0 + lam * vds);
  if (vgst <= vds) {  // saturation
    r.id = 0.5 * betap * vgst * vgst;
    r.gm = betap * vgst;
    r.gds = 0.5 * lam * beta * vgst * vgst;
  } else {  // linear region
    r.id = betap * vds * (vgst - 0.5 * vds);
    r.gm = betap * vds;
    r.gds = betap * (vgst - vds) + lam * beta * vds * (vgst - 0.5 * vds);
  }
  r.gmbs = r.gm * arg;
  return r;
}

}  // namespace

double standard_normal(std::uint64_t seed, std::uint64_t slot) {
  const std::uint64_t h1 = splitmix64(seed ^ splitmix64(2 * slot + 1));
  const std::uint64_t h2 = splitmix64(h1 ^ 0xda942042e4dd58b5ULL);
  const double u1 = (static_cast<double>(h1 >> 11) + 1.0) * 0x1.0p-53;  // (0, 1]
  const double u2 = static_cast<double>(h2 >> 11) * 0x1.0p-53;          // [0, 1)
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);    // Box & Muller 1958
}

Network::Network(const Grid& grid, const EmulatorParams& params, double w_um, double v_gate_volt,
                 double v_high_volt)
    : grid_(grid),
      shape_(grid.shape()),
      params_(params),
      w_um_(w_um),
      v_gate_volt_(v_gate_volt),
      v_high_volt_(v_high_volt) {
  EmulatorParams check = params;
  check.process.v_gate_volt = v_gate_volt;
  check.process.v_high_volt = v_high_volt;
  validate(check);
  if (!(w_um > 0.0) || !std::isfinite(w_um)) throw InputError("channel width: must be > 0");
  const ProcessParams& p = params.process;
  beta_ = p.kp_amp_per_volt2 * w_um / p.l_um;
  // Pelgrom, Duinmaijer & Welbers 1989, eq. (8): sigma(dVt) = A_VT / sqrt(W L).
  if (params.mismatch_seed) sigma_vt_volt_ = p.a_vt_volt_um / std::sqrt(w_um * p.l_um);
  ut_volt_ = thermal_voltage(p);
  vov_mid_volt_ = mid_overdrive_volt(p, params.body_effect, v_gate_volt);

  state_of_cell_.assign(uz(grid.size()), -1);
  for (Index c = 0; c < grid.size(); ++c) {
    if (params.ideal_clamps && is_clamped(grid[c])) continue;
    state_of_cell_[uz(c)] = static_cast<Index>(cell_of_state_.size());
    cell_of_state_.push_back(c);
  }
  gmin_count_.assign(uz(states()), 0.0);
  const int n = shape_.dims();
  channels_.reserve(uz(grid.size() * n) + uz(2 * grid.size() / std::max<Index>(shape_.extent(0), 1)));
  for (Index c = 0; c < grid.size(); ++c) {
    for (int a = 0; a < n; ++a) {
      const std::uint64_t base =
          (static_cast<std::uint64_t>(c) * static_cast<std::uint64_t>(n) + static_cast<std::uint64_t>(a)) * 2;
      const Index up = shape_.neighbor(c, a, +1);
      auto dvt = [&](std::uint64_t slot) {
        return params.mismatch_seed ? sigma_vt_volt_ * standard_normal(*params.mismatch_seed, slot) : 0.0;
      };
      if (up < 0)
        add_channel(c, -1, dvt(base));
      else if (up != c)
        add_channel(c, up, dvt(base));
      if (shape_.neighbor(c, a, -1) < 0) add_channel(c, -1, dvt(base + 1));
    }
  }
  // Finite clamps: a switch from each clamped node to its supply.
  if (!params.ideal_clamps) {
    for (Index s = 0; s < states(); ++s) {
      const CellKind k = grid[cell_of_state(s)];
      if (is_clamped(k)) switches_.push_back({s, k == CellKind::Goal ? ground_node() : high_node()});
    }
  }
  if (params.model == ChannelModel::Mosfet) {
    for (const auto& ch : channels_) {
      if (!ch.on) continue;
      if (ch.a < states()) gmin_count_[uz(ch.a)] += 1.0;
      if (ch.b < states()) gmin_count_[uz(ch.b)] += 1.0;
    }
  }
  build_pattern();
}

Index Network::node_of_cell(Index cell) const {
  if (cell < 0) return high_node();  // the ring
  const Index s = state_of_cell_[uz(cell)];
  if (s >= 0) return s;
  return grid_[cell] == CellKind::Goal ? ground_node() : high_node();
}

Index Network::terminal_of_cell(Index cell) const {
  // The rail topology: a channel's end at a clamped cell is switched to that cell's supply rail,
  // not to its node (docs/analog-model.md, "Clamp topology"); with ideal clamps the two coincide.
  if (cell >= 0 && params_.clamp_topology == ClampTopology::Rail && is_clamped(grid_[cell]))
    return grid_[cell] == CellKind::Goal ? ground_node() : high_node();
  return node_of_cell(cell);
}

double Network::clamp_voltage(Index cell) const { return grid_[cell] == CellKind::Goal ? 0.0 : v_high_volt_; }

void Network::add_channel(Index cell_a, Index cell_b, double dvt_volt) {
  Channel ch;
  ch.dvt_volt = dvt_volt;
  ch.cell_a = cell_a;
  ch.cell_b = cell_b;
  ch.a = terminal_of_cell(cell_a);
  ch.b = terminal_of_cell(cell_b);
  ch.on = grid_[cell_a] != CellKind::NeumannObstacle &&
          (cell_b < 0 || grid_[cell_b] != CellKind::NeumannObstacle);
  // Keep the state terminal first.
  if (ch.a >= states() && ch.b < states()) {
    std::swap(ch.a, ch.b);
    std::swap(ch.cell_a, ch.cell_b);
  }
  if (ch.a >= states()) return;  // both ends held: it carries no current that moves a node
  channels_.push_back(ch);
}

void Network::build_pattern() {
  const Index ns = states();
  // Counting sort into columns (no per-column allocation: 1M columns at 1024^2), then each
  // column sorted and deduplicated in place.
  std::vector<std::int64_t> start(uz(ns) + 1, 0);
  for (Index s = 0; s < ns; ++s) start[uz(s) + 1] += 1;
  for (const auto& ch : channels_)
    if (ch.a < ns && ch.b < ns) start[uz(ch.a) + 1] += 1, start[uz(ch.b) + 1] += 1;
  for (Index s = 0; s < ns; ++s) start[uz(s) + 1] += start[uz(s)];
  std::vector<Index> rows(uz(start.back()));
  std::vector<std::int64_t> fill(start.begin(), start.end() - 1);
  for (Index s = 0; s < ns; ++s) rows[uz(fill[uz(s)]++)] = s;
  for (const auto& ch : channels_)
    if (ch.a < ns && ch.b < ns) rows[uz(fill[uz(ch.b)]++)] = ch.a, rows[uz(fill[uz(ch.a)]++)] = ch.b;
  col_ptr_.assign(uz(ns) + 1, 0);
  row_idx_.clear();
  row_idx_.reserve(rows.size());
  for (Index s = 0; s < ns; ++s) {
    const auto b = rows.begin() + start[uz(s)], e = rows.begin() + start[uz(s) + 1];
    std::sort(b, e);
    const auto last = std::unique(b, e);
    row_idx_.insert(row_idx_.end(), b, last);
    col_ptr_[uz(s) + 1] = static_cast<std::int64_t>(row_idx_.size());
  }
  auto find = [&](Index row, Index col) -> std::int64_t {
    const auto b = row_idx_.begin() + col_ptr_[uz(col)], e = row_idx_.begin() + col_ptr_[uz(col) + 1];
    const auto it = std::lower_bound(b, e, row);
    return static_cast<std::int64_t>(it - row_idx_.begin());
  };
  diag_pos_.resize(uz(ns));
  for (Index s = 0; s < ns; ++s) diag_pos_[uz(s)] = find(s, s);
  pos_.resize(channels_.size());
  for (std::size_t k = 0; k < channels_.size(); ++k) {
    const auto& ch = channels_[k];
    ChannelPos& p = pos_[k];
    if (ch.a >= ns) continue;
    p.aa = diag_pos_[uz(ch.a)];
    if (ch.b < ns) {
      p.bb = diag_pos_[uz(ch.b)];
      p.ab = find(ch.a, ch.b);  // row a, column b
      p.ba = find(ch.b, ch.a);
    }
  }
}

double Network::linear_conductance(const Channel& ch) const {
  if (!ch.on) return leak_conductance();
  // Level-1 small-signal conductance at Vds = 0: KP (W/L) (V_gs - Vt), at V_s = V_high / 2.
  const double vov = vov_mid_volt_ - ch.dvt_volt;
  return vov > 0.0 ? beta_ * vov : 0.0;
}

void Network::eval(const Channel& ch, double va, double vb, double& i, double& dia, double& dib) const {
  if (!ch.on) {
    if (!params_.leakage) {
      i = dia = dib = 0.0;
      return;
    }
    const double g = params_.process.g_off_siemens;
    if (params_.model == ChannelModel::Linear) {
      i = g * (vb - va);
      dia = -g;
      dib = g;
      return;
    }
    // Subthreshold conduction of an off channel at a fixed gate (Mead 1989, Analog VLSI and
    // Neural Systems, eq. (2.21) with the drain and source terms): I = I_s (e^{-V_s/U_T} -
    // e^{-V_d/U_T}) scaled so that the small-signal conductance at Vds = 0 is g_off, written as
    // a function of Vds alone: I = sgn(Vds) g_off U_T (1 - exp(-|Vds| / U_T)).
    const double d = vb - va, ad = std::fabs(d), e = std::exp(-ad / ut_volt_);
    i = (d >= 0 ? 1.0 : -1.0) * g * ut_volt_ * (1.0 - e);
    dib = g * e;
    dia = -dib;
    return;
  }
  if (params_.model == ChannelModel::Linear) {
    const double g = linear_conductance(ch);
    i = g * (vb - va);
    dia = -g;
    dib = g;
    return;
  }
  const ProcessParams& p = params_.process;
  const bool body = params_.body_effect;
  if (vb >= va) {  // b is the drain
    const Mos1 m = mos1(p, body, beta_, ch.dvt_volt, v_gate_volt_, vb, va);
    i = m.id;
    dib = m.gds;
    dia = -(m.gm + m.gds + m.gmbs);
  } else {  // a is the drain: the current flows out of a
    const Mos1 m = mos1(p, body, beta_, ch.dvt_volt, v_gate_volt_, va, vb);
    i = -m.id;
    dia = -m.gds;
    dib = m.gm + m.gds + m.gmbs;
  }
}

void Network::currents(const double* v, double* out) const {
  const Index ns = states();
  auto volt = [&](Index node) { return node < ns ? v[node] : (node == high_node() ? v_high_volt_ : 0.0); };
  std::fill(out, out + ns, 0.0);
  for (const auto& ch : channels_) {
    if (ch.a >= ns) continue;
    double i, dia, dib;
    eval(ch, v[ch.a], volt(ch.b), i, dia, dib);
    out[ch.a] += i;
    if (ch.b < ns) out[ch.b] -= i;
  }
  const double gsw = 1.0 / params_.process.r_switch_ohm;
  for (const auto& sw : switches_) out[sw.node] += gsw * (volt(sw.supply) - v[sw.node]);
  if (params_.model == ChannelModel::Mosfet && params_.process.gmin_siemens > 0.0) {
    const double gmin = params_.process.gmin_siemens;
    for (Index s = 0; s < ns; ++s) out[s] -= gmin * gmin_count_[uz(s)] * v[s];
  }
}

void Network::jacobian(const double* v, double* val) const {
  const Index ns = states();
  auto volt = [&](Index node) { return node < ns ? v[node] : (node == high_node() ? v_high_volt_ : 0.0); };
  std::fill(val, val + nnz(), 0.0);
  for (std::size_t k = 0; k < channels_.size(); ++k) {
    const auto& ch = channels_[k];
    if (ch.a >= ns) continue;
    double i, dia, dib;
    eval(ch, v[ch.a], volt(ch.b), i, dia, dib);
    const ChannelPos& p = pos_[k];
    val[p.aa] += dia;  // d(I into a)/dva
    if (ch.b < ns) {
      val[p.ab] += dib;  // d(I into a)/dvb
      val[p.ba] -= dia;  // d(I into b)/dva
      val[p.bb] -= dib;
    }
  }
  const double gsw = 1.0 / params_.process.r_switch_ohm;
  for (const auto& sw : switches_) val[diag_pos_[uz(sw.node)]] -= gsw;
  if (params_.model == ChannelModel::Mosfet && params_.process.gmin_siemens > 0.0) {
    const double gmin = params_.process.gmin_siemens;
    for (Index s = 0; s < ns; ++s) val[diag_pos_[uz(s)]] -= gmin * gmin_count_[uz(s)];
  }
}

namespace {
bool conducts(const Network& net, const Channel& ch) {
  if (!ch.on) return net.leak_conductance() > 0.0;
  if (net.params().model == ChannelModel::Linear) return net.linear_conductance(ch) > 0.0;
  return true;
}
}  // namespace

// Not label_components (core/grid_algorithms.h): these components are over state nodes, not grid
// cells, and a link is a conducting channel, decided per channel (an off channel conducts only by
// leakage, a linear channel below threshold not at all), not by a property of the cells it joins.
std::vector<Index> Network::components(Index* count) const {
  const Index ns = states();
  std::vector<Index> parent(uz(ns));
  std::iota(parent.begin(), parent.end(), Index{0});
  auto root = [&](Index x) {
    while (parent[uz(x)] != x) x = parent[uz(x)] = parent[uz(parent[uz(x)])];
    return x;
  };
  for (const auto& ch : channels_) {
    if (ch.a >= ns || ch.b >= ns || !conducts(*this, ch)) continue;
    const Index ra = root(ch.a), rb = root(ch.b);
    if (ra != rb) parent[uz(std::max(ra, rb))] = std::min(ra, rb);
  }
  std::vector<Index> id(uz(ns), -1), comp(uz(ns));
  Index k = 0;
  for (Index s = 0; s < ns; ++s) {
    const Index r = root(s);
    if (id[uz(r)] < 0) id[uz(r)] = k++;
    comp[uz(s)] = id[uz(r)];
  }
  if (count) *count = k;
  return comp;
}

std::vector<char> Network::anchored() const {
  const Index ns = states();
  Index k = 0;
  const std::vector<Index> comp = components(&k);
  std::vector<char> comp_anchored(uz(k), 0);
  for (const auto& ch : channels_)
    if (ch.a < ns && ch.b >= ns && conducts(*this, ch)) comp_anchored[uz(comp[uz(ch.a)])] = 1;
  for (const auto& sw : switches_) comp_anchored[uz(comp[uz(sw.node)])] = 1;
  if (params_.model == ChannelModel::Mosfet && params_.process.gmin_siemens > 0.0)
    for (Index s = 0; s < ns; ++s)
      if (gmin_count_[uz(s)] > 0.0) comp_anchored[uz(comp[uz(s)])] = 1;
  std::vector<char> out(uz(ns));
  for (Index s = 0; s < ns; ++s) out[uz(s)] = comp_anchored[uz(comp[uz(s)])];
  return out;
}

}  // namespace hfgrid::emulator
