// The analog core's engine: the emulator (RC network, SUNDIALS) behind the chip's analog
// interface, and the analog half of the SAR ADC. Plain C++ (no SystemC): the SystemC module
// (analog_core.h) only turns port activity into the calls below, so the event scheme is here.
//
// Events (docs/cosim.md, "Event scheme"): the emulator integrates only up to the time of an
// event and only when the event needs the array's state:
//  - configure(): a change of the cell controls (clamp_hi/lo, h/v_edge_en) or a DAC code. The
//    array is integrated up to the change with the old network, then reconfigured with every node
//    voltage preserved (Emulator::reconfigure / set_gate_voltage / set_v_high).
//  - hold(): the sample-and-hold's falling edge: integrate to that instant, hold the node.
//  - compare(): a comparator decision; it needs only the held voltage (no integration).
// In StepMode::Cycle the SystemC module also calls advance() at every rising PCLK edge. CVODE's
// output mode (CV_NORMAL: step past, interpolate) makes both modes see the same solution.
// A settled array (Emulator::quiescent()) costs one comparison per advance.
//
// Equilibrium shortcut (map programming): when a reconfiguration leaves the array at an
// equilibrium of the new network (e.g. an obstacle clamped to V_high written into a region that is
// at V_high already), the core does not integrate: the state moves at most |dv/dt| t, and for the
// linear model max|dv/dt| never grows (dv/dt obeys the same M-matrix ODE, discrete maximum
// principle), so the core keeps the state while the drift sum over the chain of such changes,
// sum |dv/dt|_max * (time under that network), stays <= kFreezeDriftVolt, and integrates normally
// from then on. The emulator then sees the chain's changes at the chain's start time (the config
// log says so, and a replay makes the same calls). A network change then costs a rebuild, not a CVODE run
// and a DC operating point.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "hfgrid/core/grid.h"
#include "hfgrid/emulator/emulator.h"

namespace hfgrid::cosim {

/// How the analog core advances the emulator.
enum class StepMode {
  Time,   ///< integrate straight to the next event
  Cycle,  ///< advance one clock period at every rising edge (and to each event)
};

StepMode parse_step_mode(const std::string& text, const std::string& what = "--mode");
const char* to_string(StepMode mode);

/// One sample instant of the S/H.
struct SampleRecord {
  double t_s = 0.0;          ///< the falling edge of adc_sample, seconds
  Index node = 0;            ///< the multiplexed node
  double v_node_volt = 0.0;  ///< the node's voltage at t_s (noise-free)
  double v_held_volt = 0.0;  ///< what the S/H holds (with kT/C noise when enabled)
  unsigned lane = 0;         ///< the converter (its own S/H) that sampled
};

/// One cell whose kind a configuration change set.
struct CellChange {
  Index cell = 0;
  CellKind kind = CellKind::Free;
  bool operator==(const CellChange&) const = default;
};

/// The cells that differ between two grids of one shape, in ascending index (`to`'s kinds).
std::vector<CellChange> cell_changes(const Grid& from, const Grid& to);

/// One applied configuration: from t_s on, the array has the previous entry's grid with `cells`
/// set (the first entry: an all-free grid with `cells` set) and these DAC codes. Only the cells
/// that changed are kept, so a log of many single-cell changes stays small.
struct ConfigChange {
  double t_s = 0.0;
  std::vector<CellChange> cells;
  unsigned gate_code = 0, clamp_code = 0;
};

/// Every applied configuration of a width x height array, the reset state first.
struct ConfigLog {
  unsigned width = 0, height = 0;
  std::vector<ConfigChange> changes;

  /// The grid in force from changes[k] on (k < changes.size()).
  Grid grid_at(std::size_t k) const;
};

/// Work counters of the analog core.
/// The largest drift (volts) the equilibrium shortcut leaves unintegrated.
inline constexpr double kFreezeDriftVolt = 1e-9;

struct AnalogStats {
  std::uint64_t advances = 0;          ///< advance requests (events, cycles, queries)
  std::uint64_t frozen_advances = 0;   ///< advances skipped by the equilibrium shortcut
  std::uint64_t integrations = 0;      ///< advances that ran CVODE (not quiescent, time moved)
  std::uint64_t reconfigurations = 0;  ///< grid changes applied
  std::uint64_t gate_changes = 0, clamp_changes = 0;
  std::uint64_t samples = 0, comparisons = 0;
};

class AnalogEngine {
 public:
  /// A width x height array in the chip's reset state (every cell free, GATE_DAC and CLAMP_DAC
  /// at their reset codes) at t = 0, with `adc_lanes` converters, each with its own S/H and
  /// comparator (lane j samples the columns x with x mod K == j; rtl/readout.h). Throws
  /// InputError on invalid parameters.
  AnalogEngine(unsigned width, unsigned height, unsigned adc_bits, const emulator::EmulatorParams& params,
               std::optional<std::uint64_t> noise_seed, double comparator_offset_volt, bool record_samples,
               unsigned adc_lanes = 1);

  /// The grid the port bits stand for (cell linear index x + W y). clamp_hi -> DirichletObstacle,
  /// clamp_lo -> Goal, an unclamped cell with every channel off -> NeumannObstacle, else Free.
  /// Throws hfgrid::Error when a cell is clamped both ways or a channel's enable disagrees with
  /// the rule "on unless an end is Neumann" (docs/chip.md): the ports are then not an array state
  /// the chip can produce.
  static Grid decode(unsigned width, unsigned height, const std::vector<std::uint8_t>& clamp_hi,
                     const std::vector<std::uint8_t>& clamp_lo, const std::vector<std::uint8_t>& h_edge_en,
                     const std::vector<std::uint8_t>& v_edge_en);

  /// Integrates the array to t_s (>= the present time).
  void advance(double t_s);
  /// Applies a configuration at t_s: integrates to t_s, then changes whatever differs. A DAC code
  /// 0 (only before the reset's first clock edge; the register block rejects 0) is ignored.
  void configure(double t_s, const Grid& grid, unsigned gate_code, unsigned clamp_code);
  /// The falling edge of lane `lane`'s S/H at t_s: it holds `node` (plus kT/C noise when
  /// enabled). Throws hfgrid::Error when the node is outside the array or not in the lane's
  /// columns (its multiplexer cannot reach it).
  void hold(double t_s, Index node, unsigned lane = 0);
  /// comp of lane `lane` for SAR DAC `code`: V_held >= V_high * code / 2^B + offset.
  bool compare(unsigned code, unsigned lane = 0);

  double time_s() const { return emulator_.time_s(); }
  double held_volt(unsigned lane = 0) const { return held_volt_.at(lane); }
  unsigned adc_lanes() const { return static_cast<unsigned>(held_volt_.size()); }
  double v_high_volt() const { return v_high_volt_; }
  double v_gate_volt() const { return v_gate_volt_; }
  unsigned gate_code() const { return gate_code_; }
  unsigned clamp_code() const { return clamp_code_; }
  const Grid& grid() const { return grid_; }
  unsigned width() const { return width_; }
  unsigned height() const { return height_; }
  unsigned adc_bits() const { return adc_bits_; }
  /// One LSB of the ADC at the present V_high, volts.
  double lsb_volt() const;
  const emulator::EmulatorParams& params() const { return params_; }
  emulator::Emulator& emulator() { return emulator_; }
  const emulator::Emulator& emulator() const { return emulator_; }
  const std::vector<SampleRecord>& samples() const { return samples_; }
  /// Every applied configuration, the reset state first.
  const ConfigLog& config_log() const { return log_; }
  const AnalogStats& stats() const { return stats_; }

  /// A fresh emulator that replays config_log() up to (and including) the change at or before
  /// t_s, left at the time of that change: the emulator on its own, for scoreboards.
  static emulator::Emulator replay(const ConfigLog& log, const emulator::EmulatorParams& params, double t_s);

 private:
  unsigned width_, height_, adc_bits_;
  emulator::EmulatorParams params_;
  std::optional<std::uint64_t> noise_seed_;
  double comparator_offset_volt_;
  bool record_samples_;
  Grid grid_;
  unsigned gate_code_, clamp_code_;
  double v_gate_volt_, v_high_volt_;
  emulator::Emulator emulator_;
  std::vector<double> held_volt_;  // one S/H a lane
  std::vector<SampleRecord> samples_;
  ConfigLog log_;
  AnalogStats stats_;
  bool frozen_ = false;               // the state is an equilibrium of the present network
  double frozen_rate_v_per_s_ = 0.0;  // max |dv/dt| there
  double frozen_since_s_ = 0.0;       // when the present network was applied (simulation time)
  double drift_used_volt_ = 0.0;      // drift left unintegrated by earlier networks of this chain
  std::vector<double> v_state_, i_state_;
  std::uint64_t noise_draws_ = 0;  // samples drawn, as Emulator::sample() counts them

  double drift_rate(const emulator::Network& net);
  /// The kT/C noise the next sample adds to `node` (volts): the draw Emulator::sample() would
  /// give this node (kept in step with it), without drawing the whole array.
  double kt_c_noise_volt(Index node);
};

}  // namespace hfgrid::cosim
