// Testbench model of the analog half of the SAR ADC: an ideal sample-and-hold, an ideal
// capacitive DAC and an ideal comparator, driven by known node voltages. It is testbench code:
// rtl/ never sees a voltage.
//
//   V_high = kVrefVolt * CLAMP_DAC / (2^10 - 1)          (the clamp DAC sets the full scale)
//   V_dac  = V_high * code / 2^B                          (binary-weighted capacitive DAC)
//   comp   = V_held >= V_dac                              (ideal comparator)
// The S/H tracks the multiplexed node while `sample` is high and holds when it falls.
#pragma once

#include <cstdint>
#include <string>
#include <systemc>
#include <vector>

#include "hfgrid/rtl/register_map.h"

namespace hfgrid::tb {

inline constexpr double kVrefVolt = 1.0;  // volts

/// One sample phase as seen by the analog side.
struct SampleRecord {
  unsigned node;        ///< mux address at the start of the phase
  std::uint64_t start;  ///< clock edge count of the first edge with sample high
  unsigned cycles;      ///< edges with sample high (the track phase length)
};

/// The part of the model scenarios use (independent of the ADC width).
class AnalogState {
 public:
  std::vector<double> node_volt;  ///< volts, one per node (linear index)
  std::vector<SampleRecord> samples;
  std::vector<std::string> violations;
  std::vector<unsigned> dac_trace;  ///< every SAR DAC code presented (for the binary-search check)
  bool record_dac = false;
  std::uint64_t edges = 0;
  unsigned clamp_code = rtl::regmap::kClampDacReset;

  double v_high_volt() const {
    return kVrefVolt * clamp_code / static_cast<double>((1u << rtl::regmap::kClampDacBits) - 1);
  }
  /// The node voltage that sits exactly on the lower boundary of `code`, for a B-bit ADC.
  double boundary_volt(unsigned code, unsigned bits) const {
    return v_high_volt() * code / static_cast<double>(1u << bits);
  }
};

template <unsigned B, unsigned NodeBits>
class AnalogModel : public sc_core::sc_module, public AnalogState {
 public:
  sc_core::sc_in<bool> clk{"clk"};
  sc_core::sc_in<sc_dt::sc_uint<NodeBits>> mux{"mux"};
  sc_core::sc_in<bool> sample{"sample"};
  sc_core::sc_in<sc_dt::sc_uint<B>> dac{"dac"};
  sc_core::sc_in<sc_dt::sc_uint<rtl::regmap::kClampDacBits>> clamp_dac{"clamp_dac"};
  sc_core::sc_out<bool> comp{"comp"};

  SC_HAS_PROCESS(AnalogModel);
  AnalogModel(const sc_core::sc_module_name& name, unsigned nodes) : sc_core::sc_module(name) {
    node_volt.assign(nodes, 0.0);
    SC_METHOD(on_edge);
    sensitive << clk.pos();
    dont_initialize();
    SC_METHOD(comparator);
    sensitive << dac << clamp_dac << held_changed_;
  }

 private:
  double held_volt_ = 0.0;
  bool tracking_ = false;
  unsigned track_node_ = 0;
  sc_core::sc_event held_changed_;

  void on_edge() {
    ++edges;
    if (sample.read()) {
      const unsigned node = mux.read().to_uint();
      if (!tracking_) {
        tracking_ = true;
        track_node_ = node;
        samples.push_back({node, edges, 0});
      } else if (node != track_node_) {
        violations.push_back("mux address changed during the sample phase");
      }
      if (node >= node_volt.size()) {
        violations.push_back("mux address outside the array");
      } else {
        held_volt_ = node_volt[node];
      }
      ++samples.back().cycles;
      held_changed_.notify(sc_core::SC_ZERO_TIME);
    } else {
      tracking_ = false;
    }
  }

  void comparator() {
    clamp_code = clamp_dac.read().to_uint();
    const unsigned code = dac.read().to_uint();
    if (record_dac) dac_trace.push_back(code);
    const double v_dac = v_high_volt() * code / static_cast<double>(1u << B);
    comp.write(held_volt_ >= v_dac);
  }
};

}  // namespace hfgrid::tb
