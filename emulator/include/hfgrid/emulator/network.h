// The RC network of the analog array: one node per grid cell, a capacitance to ground at every
// node, a transistor channel between every pair of neighbouring nodes, clamps, and the ring.
//
// Nodes and unknowns:
//  - Free and Neumann-obstacle cells are always state nodes (a voltage that obeys
//    C dv/dt = sum of channel currents). A Neumann obstacle's channels are all off: its node is
//    isolated (or joined only by leakage).
//  - Clamped cells (Dirichlet obstacles and sources at V_high, goals at 0 V) are held through a
//    switch of finite on-resistance r_switch: then they are state nodes too, joined to their
//    supply by the switch. With ideal clamps they are eliminated: not unknowns, their voltage is
//    the supply's, and every channel to them is a channel to a fixed voltage.
//  - The ring: a node on the edge of a non-periodic axis has, per missing neighbour, one channel
//    to the ring clamp at V_high (the foundation's ghost ring, docs/grid-model.md).
// Every transistor has a fixed identity (its slot: the cell, axis and direction it joins), so its
// Pelgrom mismatch survives reconfiguration.
#pragma once

#include <cstdint>
#include <vector>

#include "hfgrid/core/grid.h"
#include "hfgrid/emulator/process.h"

namespace hfgrid::emulator {

/// One transistor channel between extended nodes a and b (a state id in [0, states()), or
/// Network::high_node() / Network::ground_node() for a fixed voltage).
struct Channel {
  Index a = 0, b = 0;
  Index cell_a = -1, cell_b = -1;  ///< the cells it joins; cell_b = -1 for a ring channel
  double dvt_volt = 0.0;           ///< Pelgrom threshold mismatch of this transistor
  bool on = true;                  ///< gate at V_gate; false: gate at 0 V (a Neumann end)
};

/// A clamp switch (finite clamps only): state node -> supply node through r_switch_ohm.
struct ClampSwitch {
  Index node = 0;
  Index supply = 0;  ///< Network::high_node() or Network::ground_node()
};

class Network {
 public:
  /// Builds the network of `grid` (its cells' kinds as they stand). `w_um` is the channel width
  /// (fixed at construction of the emulator, see channel_w_um); `v_gate_volt` and `v_high_volt`
  /// the present gate and clamp voltages. Throws InputError on invalid parameters.
  Network(const Grid& grid, const EmulatorParams& params, double w_um, double v_gate_volt,
          double v_high_volt);

  Index states() const { return static_cast<Index>(cell_of_state_.size()); }
  Index high_node() const { return states(); }
  Index ground_node() const { return states() + 1; }
  /// Cell -> state node, or -1 for an ideally clamped cell.
  Index state_of_cell(Index cell) const { return state_of_cell_[static_cast<std::size_t>(cell)]; }
  Index cell_of_state(Index s) const { return cell_of_state_[static_cast<std::size_t>(s)]; }
  const std::vector<Index>& state_of_cell() const { return state_of_cell_; }
  /// The voltage an ideally clamped cell is held at, or the supply of a finite clamp's switch.
  double clamp_voltage(Index cell) const;
  const GridShape& shape() const { return shape_; }
  const Grid& grid() const { return grid_; }

  const std::vector<Channel>& channels() const { return channels_; }
  const std::vector<ClampSwitch>& switches() const { return switches_; }
  const EmulatorParams& params() const { return params_; }
  double w_um() const { return w_um_; }
  double v_gate_volt() const { return v_gate_volt_; }
  double v_high_volt() const { return v_high_volt_; }
  double c_node_farad() const { return params_.process.c_node_farad; }

  /// Currents into every state node (amperes) at state voltages v (volts).
  void currents(const double* v_volt, double* i_amp) const;
  /// The Jacobian dI/dv (siemens) at v, written as values on the fixed CSC pattern.
  void jacobian(const double* v_volt, double* values_siemens) const;

  /// The CSC sparsity pattern of dI/dv over the state nodes: every neighbour pair of state nodes
  /// (off channels as explicit zeros, so a Free <-> Neumann change keeps it) and the diagonal.
  const std::vector<std::int64_t>& col_ptr() const { return col_ptr_; }
  const std::vector<std::int64_t>& row_idx() const { return row_idx_; }
  std::int64_t nnz() const { return static_cast<std::int64_t>(row_idx_.size()); }

  /// Conductance (siemens) of one channel in the linear model (the MOSFET's small-signal
  /// conductance at Vds = 0, V_s = V_high / 2 with its own threshold), or of leakage when off.
  double linear_conductance(const Channel& ch) const;
  /// Conductance (siemens) of a channel's leakage path (0 without leakage).
  double leak_conductance() const { return params_.leakage ? params_.process.g_off_siemens : 0.0; }
  /// KP W / L, amperes per volt squared.
  double beta() const { return beta_; }

  /// Marks the state nodes whose voltage is tied to a supply through conducting elements;
  /// the others belong to floating components (charge conserved, no DC path).
  std::vector<char> anchored() const;
  /// The connected components of state nodes under conducting elements (component id per node).
  std::vector<Index> components(Index* count) const;

 private:
  struct ChannelPos {
    std::int64_t aa = -1, ab = -1, ba = -1, bb = -1;
  };
  void add_channel(Index cell_a, Index cell_b, double dvt_volt);
  void build_pattern();
  /// Current from b into a and its partial derivatives.
  void eval(const Channel& ch, double va, double vb, double& i, double& di_dva, double& di_dvb) const;
  Index node_of_cell(Index cell) const;
  /// Where a channel's end at `cell` connects: its node, or (rail topology) its supply rail.
  Index terminal_of_cell(Index cell) const;

  Grid grid_;
  GridShape shape_;
  EmulatorParams params_;
  double w_um_, v_gate_volt_, v_high_volt_, beta_, sigma_vt_volt_ = 0.0, ut_volt_, vov_mid_volt_;
  std::vector<Index> state_of_cell_, cell_of_state_;
  std::vector<Channel> channels_;
  std::vector<ClampSwitch> switches_;
  std::vector<std::int64_t> col_ptr_, row_idx_;
  std::vector<ChannelPos> pos_;
  std::vector<std::int64_t> diag_pos_;
  std::vector<double> gmin_count_;  ///< MOSFET terminals at each state node (GMIN to bulk)
};

/// Pelgrom mismatch of transistor `slot`: a standard normal deviate from a counter-based
/// generator (splitmix64 of seed and slot, Box-Muller), so each transistor's draw depends only
/// on the seed and its identity.
double standard_normal(std::uint64_t seed, std::uint64_t slot);

}  // namespace hfgrid::emulator
