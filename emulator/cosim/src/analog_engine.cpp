#include "hfgrid/cosim/analog_engine.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "hfgrid/core/error.h"
#include "hfgrid/cosim/dac_mapping.h"
#include "hfgrid/rtl/register_map.h"

namespace hfgrid::cosim {

namespace {

std::size_t uz(Index i) { return static_cast<std::size_t>(i); }

std::string cell_name(Index cell, unsigned width) {
  return "(" + std::to_string(cell % width) + "," + std::to_string(cell / width) + ")";
}

Grid free_grid(unsigned width, unsigned height) {
  return Grid(GridShape({static_cast<Index>(width), static_cast<Index>(height)}), CellKind::Free);
}

void set_cells(Grid& grid, const std::vector<CellChange>& cells) {
  for (const CellChange& c : cells) grid[c.cell] = c.kind;
}

/// Builds the emulator of a configuration at t = 0: the network of `grid` at the preset voltages,
/// then the DAC voltages (the same calls in the analog core and in a replay).
emulator::Emulator make_emulator(const Grid& grid, const ConfigChange& c,
                                 const emulator::EmulatorParams& params) {
  emulator::Emulator e(grid, params);
  const double vg = gate_dac_volt(params, c.gate_code), vh = clamp_dac_volt(params, c.clamp_code);
  if (vg != params.process.v_gate_volt) e.set_gate_voltage(vg);
  if (vh != params.process.v_high_volt) e.set_v_high(vh);
  return e;
}

/// Applies the change from `from` to `to` (grid, then gate, then clamp) at the present time;
/// `grid` is the grid `to` leaves in force.
void apply(emulator::Emulator& e, const ConfigChange& from, const ConfigChange& to, const Grid& grid,
           const emulator::EmulatorParams& params) {
  if (!to.cells.empty()) e.reconfigure(grid);
  if (to.gate_code != from.gate_code) e.set_gate_voltage(gate_dac_volt(params, to.gate_code));
  if (to.clamp_code != from.clamp_code) e.set_v_high(clamp_dac_volt(params, to.clamp_code));
}

ConfigChange reset_state() {
  ConfigChange c;
  c.gate_code = rtl::regmap::kGateDacReset;
  c.clamp_code = rtl::regmap::kClampDacReset;
  return c;
}

}  // namespace

std::vector<CellChange> cell_changes(const Grid& from, const Grid& to) {
  if (!(from.shape() == to.shape()))
    throw InputError("cell_changes: grids of shapes " + from.shape().to_string() + " and " +
                     to.shape().to_string());
  std::vector<CellChange> out;
  for (Index c = 0; c < to.size(); ++c)
    if (from[c] != to[c]) out.push_back({c, to[c]});
  return out;
}

Grid ConfigLog::grid_at(std::size_t k) const {
  if (k >= changes.size())
    throw InputError("ConfigLog::grid_at: entry " + std::to_string(k) + " of " +
                     std::to_string(changes.size()));
  Grid grid = free_grid(width, height);
  for (std::size_t i = 0; i <= k; ++i) set_cells(grid, changes[i].cells);
  return grid;
}

StepMode parse_step_mode(const std::string& text, const std::string& what) {
  if (text == "time") return StepMode::Time;
  if (text == "cycle") return StepMode::Cycle;
  throw InputError(what + ": unknown step mode '" + text + "' (expected time|cycle)");
}

const char* to_string(StepMode mode) { return mode == StepMode::Time ? "time" : "cycle"; }

AnalogEngine::AnalogEngine(unsigned width, unsigned height, unsigned adc_bits,
                           const emulator::EmulatorParams& params, std::optional<std::uint64_t> noise_seed,
                           double comparator_offset_volt, bool record_samples, unsigned adc_lanes)
    : width_(width),
      height_(height),
      adc_bits_(adc_bits),
      params_(params),
      noise_seed_(noise_seed),
      comparator_offset_volt_(comparator_offset_volt),
      record_samples_(record_samples),
      grid_(free_grid(width, height)),
      gate_code_(rtl::regmap::kGateDacReset),
      clamp_code_(rtl::regmap::kClampDacReset),
      v_gate_volt_(gate_dac_volt(params, gate_code_)),
      v_high_volt_(clamp_dac_volt(params, clamp_code_)),
      emulator_(make_emulator(grid_, reset_state(), params)) {
  if (!rtl::regmap::adc_lanes_valid(width, adc_lanes))
    throw InputError("adc_lanes (--adcs): " + std::to_string(adc_lanes) + " converters for a " +
                     std::to_string(width) + "-cell-wide array (expected 1.." +
                     std::to_string(rtl::regmap::kMaxAdcLanes) + " dividing the width)");
  held_volt_.assign(adc_lanes, 0.0);
  if (!std::isfinite(comparator_offset_volt))
    throw InputError("comparator_offset_volt (--comp-offset): must be finite");
  if (params.process.v_high_volt <= 0.0)
    throw InputError("v_high_volt (--v-high): must be > 0 (the ADC's full scale)");
  log_.width = width;
  log_.height = height;
  log_.changes.push_back(reset_state());
}

Grid AnalogEngine::decode(unsigned width, unsigned height, const std::vector<std::uint8_t>& hi,
                          const std::vector<std::uint8_t>& lo, const std::vector<std::uint8_t>& h,
                          const std::vector<std::uint8_t>& v) {
  const Index w = width, ht = height, cells = w * ht;
  if (hi.size() != uz(cells) || lo.size() != uz(cells) || h.size() != uz((w + 1) * ht) ||
      v.size() != uz(w * (ht + 1)))
    throw Error("analog core: port widths do not match a " + std::to_string(width) + "x" +
                std::to_string(height) + " array");
  // Channel enables of cell (x, y): h bit x + (W+1) y joins (x-1, y) and (x, y); v bit x + W y
  // joins (x, y-1) and (x, y) (docs/chip.md, "Analog interface").
  auto h_at = [&](Index x, Index y) { return h[uz(x + (w + 1) * y)] != 0; };
  auto v_at = [&](Index x, Index y) { return v[uz(x + w * y)] != 0; };
  Grid grid(GridShape({w, ht}), CellKind::Free);
  for (Index y = 0; y < ht; ++y) {
    for (Index x = 0; x < w; ++x) {
      const Index c = x + w * y;
      if (hi[uz(c)] && lo[uz(c)])
        throw Error("analog core: cell " + cell_name(c, width) +
                    " is clamped to V_high and to ground at once");
      if (hi[uz(c)]) {
        grid[c] = CellKind::DirichletObstacle;
      } else if (lo[uz(c)]) {
        grid[c] = CellKind::Goal;
      } else if (!h_at(x, y) && !h_at(x + 1, y) && !v_at(x, y) && !v_at(x, y + 1)) {
        grid[c] = CellKind::NeumannObstacle;  // unclamped and isolated
      }
    }
  }
  // The network the emulator builds from this grid has a channel on unless an end is Neumann;
  // the ports must say the same, channel by channel (the ring is never Neumann).
  auto neu = [&](Index x, Index y) {
    return x >= 0 && y >= 0 && x < w && y < ht && grid[x + w * y] == CellKind::NeumannObstacle;
  };
  for (Index y = 0; y < ht; ++y)
    for (Index x = 0; x <= w; ++x)
      if (h_at(x, y) != !(neu(x - 1, y) || neu(x, y)))
        throw Error("analog core: h_edge_en bit " + std::to_string(x + (w + 1) * y) +
                    " (x channel into cell " + cell_name(x + w * y, width) + ") is " +
                    (h_at(x, y) ? "on" : "off") +
                    ", but a channel is on exactly when neither end is a Neumann obstacle");
  for (Index y = 0; y <= ht; ++y)
    for (Index x = 0; x < w; ++x)
      if (v_at(x, y) != !(neu(x, y - 1) || neu(x, y)))
        throw Error("analog core: v_edge_en bit " + std::to_string(x + w * y) + " (y channel into cell " +
                    cell_name(x + w * y, width) + ") is " + (v_at(x, y) ? "on" : "off") +
                    ", but a channel is on exactly when neither end is a Neumann obstacle");
  return grid;
}

void AnalogEngine::advance(double t_s) {
  ++stats_.advances;
  if (t_s <= emulator_.time_s()) return;
  if (frozen_) {
    if (drift_used_volt_ + (t_s - frozen_since_s_) * frozen_rate_v_per_s_ <= kFreezeDriftVolt) {
      ++stats_.frozen_advances;
      return;
    }
    frozen_ = false;  // the drift bound is used up: integrate from the change on
  }
  if (!emulator_.quiescent()) ++stats_.integrations;
  emulator_.advance_to(t_s);
}

// max |dv/dt| = max |I| / C of `net` at the present cell voltages (volts per second).
double AnalogEngine::drift_rate(const emulator::Network& net) {
  const Index ns = net.states();
  v_state_.resize(uz(ns));
  i_state_.resize(uz(ns));
  for (Index s = 0; s < ns; ++s) v_state_[uz(s)] = emulator_.voltage(net.cell_of_state(s));
  if (ns > 0) net.currents(v_state_.data(), i_state_.data());
  double i_max = 0.0;
  for (double i : i_state_) i_max = std::max(i_max, std::fabs(i));
  return i_max / net.c_node_farad();
}

void AnalogEngine::configure(double t_s, const Grid& grid, unsigned gate_code, unsigned clamp_code) {
  // Code 0 is not a DAC state the chip produces (the register block rejects it); it appears only
  // before the reset's first clock edge loads the reset codes.
  if (gate_code == 0) gate_code = gate_code_;
  if (clamp_code == 0) clamp_code = clamp_code_;
  const bool grid_changed = !(grid == grid_);
  if (!grid_changed && gate_code == gate_code_ && clamp_code == clamp_code_) return;
  advance(t_s);
  const double v_gate = gate_dac_volt(params_, gate_code), v_high = clamp_dac_volt(params_, clamp_code);
  if (frozen_) {
    // The emulator lags at the start of an equilibrium chain. The new network may join the chain
    // (applied at the emulator's time) if the drift this leaves unintegrated stays in the budget:
    // its own motion over the lag, |dv/dt|_new (t_s - t_emulator).
    drift_used_volt_ += (t_s - frozen_since_s_) * frozen_rate_v_per_s_;
    const emulator::Network next(grid, params_, emulator::channel_w_um(params_.process, params_.body_effect),
                                 v_gate, v_high);
    const double rate = drift_rate(next);
    if (drift_used_volt_ + rate * (t_s - emulator_.time_s()) > kFreezeDriftVolt) {
      frozen_ = false;  // catch up under the old network, then change at t_s
      if (!emulator_.quiescent()) ++stats_.integrations;
      emulator_.advance_to(t_s);
    }
  }
  const ConfigChange& from = log_.changes.back();
  ConfigChange to{emulator_.time_s(), grid_changed ? cell_changes(grid_, grid) : std::vector<CellChange>{},
                  gate_code, clamp_code};
  apply(emulator_, from, to, grid, params_);
  stats_.reconfigurations += grid_changed ? 1 : 0;
  stats_.gate_changes += gate_code != gate_code_ ? 1 : 0;
  stats_.clamp_changes += clamp_code != clamp_code_ ? 1 : 0;
  grid_ = grid;
  gate_code_ = gate_code;
  clamp_code_ = clamp_code;
  v_gate_volt_ = v_gate;
  v_high_volt_ = v_high;
  log_.changes.push_back(std::move(to));
  // Start (or continue) an equilibrium chain; a moving network leaves it at the next advance.
  if (!frozen_) drift_used_volt_ = 0.0;
  frozen_rate_v_per_s_ = drift_rate(emulator_.network());
  frozen_since_s_ = t_s;
  frozen_ = true;
}

void AnalogEngine::hold(double t_s, Index node, unsigned lane) {
  if (node < 0 || node >= static_cast<Index>(width_) * height_)
    throw Error("analog core: adc_mux[" + std::to_string(lane) + "] selects node " + std::to_string(node) +
                ", outside the array");
  const unsigned lanes = adc_lanes();
  if (lane >= lanes || rtl::regmap::adc_lane(static_cast<unsigned>(node % width_), lanes) != lane)
    throw Error("analog core: adc_mux[" + std::to_string(lane) + "] selects node " + std::to_string(node) +
                ", which is not in that converter's columns (x mod " + std::to_string(lanes) + ")");
  advance(t_s);
  ++stats_.samples;
  const double v = emulator_.voltage(node);
  double& held = held_volt_[lane];
  held = noise_seed_ ? v + kt_c_noise_volt(node) : v;
  if (record_samples_) samples_.push_back({t_s, node, v, held, lane});
}

double AnalogEngine::kt_c_noise_volt(Index node) {
  // kT/C noise of the sampled charge: sigma = sqrt(k T / C) (Johns & Martin 1997, Analog
  // Integrated Circuit Design, eq. (4.33)). The draw is Emulator::sample()'s for this node: the
  // k-th sample of seed s adds sigma standard_normal(s ^ 0x9e3779b97f4a7c15 k, cell) to each state
  // node (ideal clamps carry none); drawing one node instead of the whole array keeps a noisy
  // readout O(1) per conversion. test_analog_engine.cpp checks the two agree.
  ++noise_draws_;
  const emulator::Network& net = emulator_.network();
  if (net.state_of_cell(node) < 0) return 0.0;
  constexpr double kBoltzmannJoulePerKelvin = 1.380649e-23;  // CODATA 2018 (exact)
  const double sigma =
      std::sqrt(kBoltzmannJoulePerKelvin * params_.process.temperature_kelvin / net.c_node_farad());
  const std::uint64_t draw = *noise_seed_ ^ (0x9e3779b97f4a7c15ULL * noise_draws_);
  return sigma * emulator::standard_normal(draw, static_cast<std::uint64_t>(node));
}

bool AnalogEngine::compare(unsigned code, unsigned lane) {
  ++stats_.comparisons;
  return held_volt_.at(lane) >= sar_dac_volt(v_high_volt_, code, adc_bits_) + comparator_offset_volt_;
}

double AnalogEngine::lsb_volt() const { return v_high_volt_ / static_cast<double>(1u << adc_bits_); }

emulator::Emulator AnalogEngine::replay(const ConfigLog& log, const emulator::EmulatorParams& params,
                                        double t_s) {
  if (log.changes.empty()) throw InputError("replay: empty configuration log");
  const std::vector<ConfigChange>& c = log.changes;
  Grid grid = free_grid(log.width, log.height);
  set_cells(grid, c.front().cells);
  emulator::Emulator e = make_emulator(grid, c.front(), params);
  for (std::size_t i = 1; i < c.size() && c[i].t_s <= t_s; ++i) {
    e.advance_to(c[i].t_s);
    set_cells(grid, c[i].cells);
    apply(e, c[i - 1], c[i], grid, params);
  }
  return e;
}

}  // namespace hfgrid::cosim
