// Settle timer: after CTRL.SETTLE the array is left alone for SETTLE_CYCLES clock cycles while
// the resistive grid relaxes to its steady state (Tarassenko & Blake 1990; Connolly & Grupen
// 1993 §3.3); then `done` pulses and the register block raises SETTLED.
//
// Timing: `start` seen at edge t0 -> `busy` is high for exactly SETTLE_CYCLES cycles (edges
// t0 .. t0 + C - 1); `done` is high in the cycle after edge t0 + C.
#pragma once

#include "hfgrid/rtl/sc_common.h"

namespace hfgrid::rtl {

class SettleTimer : public sc_module {
 public:
  using Cycles = sc_uint<regmap::kSettleCycleBits>;

  sc_in<bool> clk{"clk"};
  sc_in<bool> rst_n{"rst_n"};
  sc_in<Word> wdata{"wdata"};
  sc_in<bool> cycles_we{"cycles_we"};  ///< load SETTLE_CYCLES from wdata (validated by the register block)
  sc_in<bool> start{"start"};
  sc_out<Cycles> cycles{"cycles"};  ///< SETTLE_CYCLES read-back
  sc_out<bool> busy{"busy"};
  sc_out<bool> done{"done"};

  SC_HAS_PROCESS(SettleTimer);
  explicit SettleTimer(const sc_module_name& name);

  void trace(sc_trace_file* tf) const;

 private:
  sc_signal<Cycles> cycles_{"cycles_q"}, cycles_next_{"cycles_next"};
  sc_signal<Cycles> count_{"count"}, count_next_{"count_next"};
  sc_signal<bool> busy_{"busy_q"}, busy_next_{"busy_next"};
  sc_signal<bool> done_{"done_q"}, done_next_{"done_next"};

  void comb();
  void outputs();
  void regs();
};

}  // namespace hfgrid::rtl
