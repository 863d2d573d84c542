// The analog core in SystemC: attaches to the analog interface of hfgrid::rtl::Chip<W,H,B>
// (docs/chip.md, "Analog interface") and drives an AnalogEngine (analog_engine.h): the RC array
// and the analog half of the SAR ADC (sample-and-hold, capacitive DAC, comparator).
//
// Processes:
//  - config: sensitive to clamp_hi, clamp_lo, h_edge_en, v_edge_en, gate_dac, clamp_dac. Decodes
//    the ports into a grid and reconfigures the array at the present time.
//  - adc: sensitive to every converter's adc_sample and sar_dac and to a configuration change.
//    On the falling edge of adc_sample[j], lane j's S/H holds the node on adc_mux[j];
//    comp[j] = V_held[j] >= V_dac(sar_dac[j]) (+ offset) is rewritten on every change of that
//    lane's held voltage or DAC code, and for every lane when V_high changes.
//  - step (StepMode::Cycle, or a trace period): at rising PCLK edges, advances the array.
// An exception inside a process (an emulator failure) is stored, the simulation is paused, and
// the owner rethrows it from take_error(): no exception crosses the SystemC kernel.
#pragma once

#include <exception>
#include <string>
#include <systemc>
#include <vector>

#include "hfgrid/cosim/analog_engine.h"
#include "hfgrid/rtl/register_map.h"
#include "hfgrid/rtl/sc_common.h"

namespace hfgrid::cosim {

template <unsigned W, unsigned H, unsigned B>
class AnalogCore : public sc_core::sc_module {
 public:
  using G = rtl::Geometry<W, H>;
  using Node = sc_dt::sc_uint<G::kNodeBits>;

  sc_core::sc_in<bool> pclk{"pclk"};
  sc_core::sc_in<sc_dt::sc_bv<G::kCells>> clamp_hi{"clamp_hi"};
  sc_core::sc_in<sc_dt::sc_bv<G::kCells>> clamp_lo{"clamp_lo"};
  sc_core::sc_in<sc_dt::sc_bv<G::kHEdges>> h_edge_en{"h_edge_en"};
  sc_core::sc_in<sc_dt::sc_bv<G::kVEdges>> v_edge_en{"v_edge_en"};
  sc_core::sc_in<sc_dt::sc_uint<rtl::regmap::kGateDacBits>> gate_dac{"gate_dac"};
  sc_core::sc_in<sc_dt::sc_uint<rtl::regmap::kClampDacBits>> clamp_dac{"clamp_dac"};
  // one element per converter (engine.adc_lanes() of them)
  sc_core::sc_vector<sc_core::sc_in<Node>> adc_mux{"adc_mux"};
  sc_core::sc_vector<sc_core::sc_in<bool>> adc_sample{"adc_sample"};
  sc_core::sc_vector<sc_core::sc_in<sc_dt::sc_uint<B>>> sar_dac{"sar_dac"};
  sc_core::sc_vector<sc_core::sc_out<bool>> comp{"comp"};

  /// `engine` outlives the module; the module has one converter lane per engine S/H.
  /// `step_every_cycles` > 0 adds an advance every that many rising edges (1 = StepMode::Cycle);
  /// `traced` are the nodes whose voltages are traced.
  SC_HAS_PROCESS(AnalogCore);
  AnalogCore(const sc_core::sc_module_name& name, AnalogEngine& engine, unsigned step_every_cycles,
             const std::vector<Index>& traced)
      : sc_core::sc_module(name),
        engine_(engine),
        step_every_(step_every_cycles),
        traced_nodes_(traced),
        traced_volt_("v_node", traced.size(), [&](const char*, std::size_t i) {
          const Index c = traced[i];
          const std::string n = "v_x" + std::to_string(c % W) + "_y" + std::to_string(c / W);
          return new Volt(n.c_str());
        }) {
    hi_.assign(G::kCells, 0), lo_.assign(G::kCells, 0), h_.assign(G::kHEdges, 0), v_.assign(G::kVEdges, 0);
    const unsigned lanes = engine.adc_lanes();
    adc_mux.init(lanes), adc_sample.init(lanes), sar_dac.init(lanes), comp.init(lanes);
    sampling_.assign(lanes, 0);
    SC_METHOD(on_config);
    sensitive << clamp_hi << clamp_lo << h_edge_en << v_edge_en << gate_dac << clamp_dac;
    dont_initialize();
    SC_METHOD(on_adc);
    for (unsigned j = 0; j < lanes; ++j) sensitive << adc_sample[j] << sar_dac[j];
    sensitive << config_changed_;
    dont_initialize();
    if (!traced_nodes_.empty()) {
      SC_METHOD(on_publish);
      sensitive << publish_;
      dont_initialize();
    }
    if (step_every_ > 0) {
      SC_METHOD(on_step);
      sensitive << pclk.pos();
      dont_initialize();
    }
  }

  /// The first error a process raised (and clears it); null when none.
  std::exception_ptr take_error() {
    std::exception_ptr e = error_;
    error_ = nullptr;
    return e;
  }

  /// Brings the array (and the traced voltages) up to the present simulation time.
  void sync() {
    engine_.advance(now_s());
    publish();
  }

  void trace(sc_core::sc_trace_file* tf) const {
    if (tf == nullptr) return;
    for (const auto& s : traced_volt_) sc_core::sc_trace(tf, s, s.name());
    sc_core::sc_trace(tf, v_held_, v_held_.name());
    sc_core::sc_trace(tf, v_dac_, v_dac_.name());
    sc_core::sc_trace(tf, v_high_, v_high_.name());
    sc_core::sc_trace(tf, v_gate_, v_gate_.name());
    sc_core::sc_trace(tf, quiescent_, quiescent_.name());
  }

 private:
  AnalogEngine& engine_;
  unsigned step_every_;
  unsigned edge_count_ = 0;
  std::vector<Index> traced_nodes_;
  // Traced analog values, written by on_publish only.
  using Volt = sc_core::sc_signal<double>;
  sc_core::sc_vector<Volt> traced_volt_;
  Volt v_held_{"v_held"}, v_dac_{"v_dac"}, v_high_{"v_high"}, v_gate_{"v_gate"};
  sc_core::sc_signal<bool> quiescent_{"quiescent"};
  sc_core::sc_event config_changed_, publish_;
  std::vector<std::uint8_t> hi_, lo_, h_, v_;
  std::vector<std::uint8_t> sampling_;  // lane j's S/H tracks
  bool compare_all_ = true;             // V_high changed: every comparator decides again
  std::exception_ptr error_;

  static double now_s() { return sc_core::sc_time_stamp().to_seconds(); }

  void fail() {
    if (!error_) error_ = std::current_exception();
    sc_core::sc_pause();
  }

  // Asks for the traced values to be rewritten (only when something is traced: the readout path
  // stays cheap). One process writes them, in the next delta cycle.
  void publish() {
    if (!traced_nodes_.empty()) publish_.notify(sc_core::SC_ZERO_TIME);
  }

  void on_publish() {
    const emulator::Emulator& e = engine_.emulator();
    for (std::size_t i = 0; i < traced_nodes_.size(); ++i) traced_volt_[i].write(e.voltage(traced_nodes_[i]));
    v_high_.write(engine_.v_high_volt());
    v_gate_.write(engine_.v_gate_volt());
    v_held_.write(engine_.held_volt());
    v_dac_.write(engine_.v_high_volt() * sar_dac[0].read().to_uint() / static_cast<double>(1u << B));
    quiescent_.write(e.quiescent());
  }

  template <int N>
  static void unpack(const sc_dt::sc_bv<N>& bits, std::vector<std::uint8_t>& out) {
    for (int i = 0; i < N; ++i) out[static_cast<std::size_t>(i)] = bits.get_bit(i) != 0 ? 1 : 0;
  }

  void on_config() {
    try {
      unpack(clamp_hi.read(), hi_);
      unpack(clamp_lo.read(), lo_);
      unpack(h_edge_en.read(), h_);
      unpack(v_edge_en.read(), v_);
      const Grid grid = AnalogEngine::decode(W, H, hi_, lo_, h_, v_);
      engine_.configure(now_s(), grid, gate_dac.read().to_uint(), clamp_dac.read().to_uint());
      publish();
      compare_all_ = true;
      config_changed_.notify(sc_core::SC_ZERO_TIME);  // V_high may have changed: comp again
    } catch (...) {
      fail();
    }
  }

  void on_adc() {
    try {
      const bool all = compare_all_;
      compare_all_ = false;
      for (unsigned j = 0; j < sampling_.size(); ++j) {
        const bool s = adc_sample[j].read();
        const bool held = sampling_[j] != 0 && !s;
        if (held)  // the falling edge: hold
          engine_.hold(now_s(), static_cast<Index>(adc_mux[j].read().to_uint()), j);
        sampling_[j] = s ? 1 : 0;
        if (all || held || sar_dac[j].event()) comp[j].write(engine_.compare(sar_dac[j].read().to_uint(), j));
      }
      publish();
    } catch (...) {
      fail();
    }
  }

  void on_step() {
    try {
      if (++edge_count_ < step_every_) return;
      edge_count_ = 0;
      engine_.advance(now_s());
      publish();
    } catch (...) {
      fail();
    }
  }
};

}  // namespace hfgrid::cosim
