// Successive-approximation ADC logic (the digital half of a SAR converter).
//
// The sample-and-hold, the capacitive DAC and the comparator are analog and live in the analog
// core; this module only sequences them: it selects the node (mux_addr), holds `sample` high for
// kSampleCycles cycles (track phase), then decides one bit per clock, MSB first. In bit cycle i
// it presents the trial code (decided bits | 1 << i) on dac_code; on the next clock edge it keeps
// bit i if `comp` is 1, i.e. V_held >= V_dac(trial) with V_dac(c) = c * V_high / 2^B. The result
// is the largest c with V_dac(c) <= V_held, i.e. floor(V_held / V_high * 2^B) clipped to
// [0, 2^B - 1]: the binary search of a SAR converter (Razavi, "Principles of Data Conversion
// System Design", 1995, §6.4; Maxim AN1080).
//
// Timing: `start` seen at clock edge t0 -> busy from t0 for kSampleCycles + kBits cycles; at
// edge t0 + kSampleCycles + kBits the result register is loaded and `done` is high for one cycle.
#pragma once

#include "hfgrid/rtl/sc_common.h"

namespace hfgrid::rtl {

template <unsigned kBits, unsigned kNodeBits, unsigned kSampleCycles = regmap::kSampleCycles>
class SarAdc : public sc_module {
  static_assert(kBits >= regmap::kMinAdcBits && kBits <= regmap::kMaxAdcBits, "the SAR has 6 to 14 bits");
  static_assert(kSampleCycles >= 1 && kSampleCycles <= 15);

 public:
  sc_in<bool> clk{"clk"};
  sc_in<bool> rst_n{"rst_n"};
  sc_in<bool> start{"start"};                       ///< one-cycle request; ignored while busy
  sc_in<sc_uint<kNodeBits>> node{"node"};           ///< node to convert, sampled with `start`
  sc_in<bool> comp{"comp"};                         ///< analog comparator: 1 when V_held >= V_dac
  sc_out<sc_uint<kNodeBits>> mux_addr{"mux_addr"};  ///< analog multiplexer address
  sc_out<bool> sample{"sample"};                    ///< sample-and-hold tracks while high
  sc_out<sc_uint<kBits>> dac_code{"dac_code"};      ///< SAR DAC code (trial value)
  sc_out<sc_uint<kBits>> result{"result"};
  sc_out<bool> done{"done"};
  sc_out<bool> busy{"busy"};

  static constexpr unsigned kConversionCycles = kSampleCycles + kBits;

  SC_HAS_PROCESS(SarAdc);
  explicit SarAdc(const sc_module_name& name) : sc_module(name) {
    SC_METHOD(comb);
    sensitive << start << node << comp << state_ << count_ << code_ << result_ << mux_;
    SC_METHOD(outputs);
    sensitive << state_ << code_ << result_ << mux_ << done_;
    SC_CTHREAD(regs, clk.pos());
    async_reset_signal_is(rst_n, false);
  }

  void trace(sc_trace_file* tf) const {
    trace_sig(tf, start), trace_sig(tf, node), trace_sig(tf, comp), trace_sig(tf, mux_addr);
    trace_sig(tf, sample), trace_sig(tf, dac_code), trace_sig(tf, result), trace_sig(tf, done);
    trace_sig(tf, busy), trace_sig(tf, state_), trace_sig(tf, count_);
  }

 private:
  enum : unsigned { kIdle = 0, kSample = 1, kConvert = 2 };

  sc_signal<sc_uint<2>> state_{"state"}, state_next_{"state_next"};
  sc_signal<sc_uint<4>> count_{"count"}, count_next_{"count_next"};  // sample countdown or bit index
  sc_signal<sc_uint<kBits>> code_{"code"}, code_next_{"code_next"};
  sc_signal<sc_uint<kBits>> result_{"result_q"}, result_next_{"result_next"};
  sc_signal<sc_uint<kNodeBits>> mux_{"mux"}, mux_next_{"mux_next"};
  sc_signal<bool> done_{"done_q"}, done_next_{"done_next"};

  void comb() {
    sc_uint<2> state = state_.read();
    sc_uint<4> count = count_.read();
    sc_uint<kBits> code = code_.read();
    sc_uint<kBits> res = result_.read();
    sc_uint<kNodeBits> mux = mux_.read();
    bool fin = false;
    switch (state.to_uint()) {
      case kIdle:
        if (start.read()) {
          mux = node.read();
          state = kSample;
          count = kSampleCycles - 1;
          code = 0;
        }
        break;
      case kSample:
        if (count == 0) {
          state = kConvert;
          count = kBits - 1;
          code = sc_uint<kBits>(1u << (kBits - 1));  // MSB trial
        } else {
          count = count - 1;
        }
        break;
      default: {  // kConvert: decide bit `count` from the comparator
        const unsigned bit = count.to_uint();
        sc_uint<kBits> decided = code;
        if (!comp.read()) decided[bit] = 0;
        if (bit == 0) {
          res = decided;
          code = decided;
          state = kIdle;
          fin = true;
        } else {
          decided[bit - 1] = 1;  // next trial
          code = decided;
          count = bit - 1;
        }
        break;
      }
    }
    state_next_.write(state);
    count_next_.write(count);
    code_next_.write(code);
    result_next_.write(res);
    mux_next_.write(mux);
    done_next_.write(fin);
  }

  void outputs() {
    mux_addr.write(mux_.read());
    sample.write(state_.read() == kSample);
    busy.write(state_.read() != kIdle);
    dac_code.write(code_.read());
    result.write(result_.read());
    done.write(done_.read());
  }

  void regs() {
    state_.write(kIdle);
    count_.write(0);
    code_.write(0);
    result_.write(0);
    mux_.write(0);
    done_.write(false);
    wait();
    while (true) {
      load(state_, state_next_);
      load(count_, count_next_);
      load(code_, code_next_);
      load(result_, result_next_);
      load(mux_, mux_next_);
      load(done_, done_next_);
      wait();
    }
  }
};

}  // namespace hfgrid::rtl
