#include "hfgrid/rtl/settle_timer.h"

namespace hfgrid::rtl {

SettleTimer::SettleTimer(const sc_module_name& name) : sc_module(name) {
  SC_METHOD(comb);
  sensitive << wdata << cycles_we << start << cycles_ << count_ << busy_;
  SC_METHOD(outputs);
  sensitive << cycles_ << busy_ << done_;
  SC_CTHREAD(regs, clk.pos());
  async_reset_signal_is(rst_n, false);
}

void SettleTimer::comb() {
  Cycles cyc = cycles_.read();
  Cycles count = count_.read();
  bool busy_n = busy_.read();
  bool done_n = false;
  if (cycles_we.read()) cyc = wdata.read().range(regmap::kSettleCycleBits - 1, 0);
  if (start.read() && !busy_n) {
    count = cycles_.read();
    busy_n = true;
  } else if (busy_n) {
    if (count == 1) {
      busy_n = false;
      done_n = true;
    } else {
      count = count - 1;
    }
  }
  cycles_next_.write(cyc);
  count_next_.write(count);
  busy_next_.write(busy_n);
  done_next_.write(done_n);
}

void SettleTimer::outputs() {
  cycles.write(cycles_.read());
  busy.write(busy_.read());
  done.write(done_.read());
}

void SettleTimer::regs() {
  cycles_.write(regmap::kSettleCyclesReset);
  count_.write(0);
  busy_.write(false);
  done_.write(false);
  wait();
  while (true) {
    load(cycles_, cycles_next_);
    load(count_, count_next_);
    load(busy_, busy_next_);
    load(done_, done_next_);
    wait();
  }
}

void SettleTimer::trace(sc_trace_file* tf) const {
  trace_sig(tf, cycles_we), trace_sig(tf, start), trace_sig(tf, cycles), trace_sig(tf, busy);
  trace_sig(tf, done), trace_sig(tf, count_);
}

}  // namespace hfgrid::rtl
