// Testbench model of the analog half of the SAR ADC: an ideal sample-and-hold, an ideal
// capacitive DAC and an ideal comparator, driven by known node voltages. It is testbench code:
// rtl/ never sees a voltage.
//
//   V_high = kVrefVolt * CLAMP_DAC / (2^10 - 1)          (the clamp DAC sets the full scale)
//   V_dac  = V_high * code / 2^B                          (binary-weighted capacitive DAC)
//   comp   = V_held >= V_dac                              (ideal comparator)
// The S/H tracks the multiplexed node while `sample` is high and holds when it falls. One S/H,
// DAC and comparator per converter lane; lane j may only select nodes of the columns x with
// x mod K == j (rtl/readout.h), anything else is a violation.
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
  unsigned lane = 0;    ///< the converter
};

/// The part of the model scenarios use (independent of the ADC width).
class AnalogState {
 public:
  std::vector<double> node_volt;  ///< volts, one per node (linear index)
  std::vector<SampleRecord> samples;
  std::vector<std::string> violations;
  std::vector<unsigned> dac_trace;  ///< every SAR DAC code lane 0 presented (binary-search check)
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
  sc_core::sc_vector<sc_core::sc_in<sc_dt::sc_uint<NodeBits>>> mux{"mux"};
  sc_core::sc_vector<sc_core::sc_in<bool>> sample{"sample"};
  sc_core::sc_vector<sc_core::sc_in<sc_dt::sc_uint<B>>> dac{"dac"};
  sc_core::sc_in<sc_dt::sc_uint<rtl::regmap::kClampDacBits>> clamp_dac{"clamp_dac"};
  sc_core::sc_vector<sc_core::sc_out<bool>> comp{"comp"};

  SC_HAS_PROCESS(AnalogModel);
  /// A `width` x `nodes / width` array read by `lanes` converters.
  AnalogModel(const sc_core::sc_module_name& name, unsigned nodes, unsigned width, unsigned lanes)
      : sc_core::sc_module(name), width_(width) {
    node_volt.assign(nodes, 0.0);
    mux.init(lanes), sample.init(lanes), dac.init(lanes), comp.init(lanes);
    lanes_.resize(lanes);
    SC_METHOD(on_edge);
    sensitive << clk.pos();
    dont_initialize();
    SC_METHOD(comparator);
    for (unsigned j = 0; j < lanes; ++j) sensitive << dac[j];
    sensitive << clamp_dac << held_changed_;
  }

 private:
  struct Lane {
    double held_volt = 0.0;
    bool tracking = false;
    unsigned track_node = 0;
    std::size_t record = 0;  // index of its sample phase in `samples`
  };
  unsigned width_;
  std::vector<Lane> lanes_;
  sc_core::sc_event held_changed_;

  void on_edge() {
    ++edges;
    const unsigned k = static_cast<unsigned>(lanes_.size());
    for (unsigned j = 0; j < k; ++j) {
      Lane& l = lanes_[j];
      if (!sample[j].read()) {
        l.tracking = false;
        continue;
      }
      const unsigned node = mux[j].read().to_uint();
      if (!l.tracking) {
        l.tracking = true;
        l.track_node = node;
        l.record = samples.size();
        samples.push_back({node, edges, 0, j});
      } else if (node != l.track_node) {
        violations.push_back("mux address changed during the sample phase");
      }
      if (node >= node_volt.size()) {
        violations.push_back("mux address outside the array");
      } else {
        if (rtl::regmap::adc_lane(node % width_, k) != j)
          violations.push_back("converter " + std::to_string(j) + " selects node " + std::to_string(node) +
                               ", not in its columns");
        l.held_volt = node_volt[node];
      }
      ++samples[l.record].cycles;
      held_changed_.notify(sc_core::SC_ZERO_TIME);
    }
  }

  void comparator() {
    clamp_code = clamp_dac.read().to_uint();
    for (unsigned j = 0; j < lanes_.size(); ++j) {
      const unsigned code = dac[j].read().to_uint();
      if (record_dac && j == 0 && dac[j].event()) dac_trace.push_back(code);
      const double v_dac = v_high_volt() * code / static_cast<double>(1u << B);
      comp[j].write(lanes_[j].held_volt >= v_dac);
    }
  }
};

}  // namespace hfgrid::tb
