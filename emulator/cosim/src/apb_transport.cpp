#include "apb_transport.h"

#include <sstream>

#include "hfgrid/core/error.h"

namespace hfgrid::cosim {

ApbTransport::ApbTransport(const sc_core::sc_module_name& name, sc_core::sc_time period,
                           unsigned max_wait_states)
    : sc_core::sc_module(name), period_(period), max_wait_states_(max_wait_states) {
  SC_METHOD(step);
  sensitive << kick_;
  dont_initialize();
}

void ApbTransport::post(Command c, Completion completion) {
  cmd_ = c;
  completion_ = completion;
  phase_ = Phase::Start;
  done_ = false;
  kick_.notify(sc_core::SC_ZERO_TIME);
}

void ApbTransport::post_reset(Completion completion) { post(Command::Reset, completion); }

void ApbTransport::post_transfer(bool write, std::uint32_t addr, std::uint32_t data, Completion completion) {
  write_ = write, addr_ = addr, data_ = data;
  post(Command::Transfer, completion);
}

void ApbTransport::post_idle(std::uint64_t cycles) {
  count_ = cycles;
  post(Command::Idle);
}

void ApbTransport::post_wait_irq(std::uint64_t max_cycles) {
  count_ = max_cycles;
  post(Command::WaitIrq);
}

// Pause `delay` from now; for a command that ends at an edge, delay = 1 ps: the host point.
void ApbTransport::finish_at_host_point(const sc_core::sc_time& delay) {
  phase_ = Phase::Pausing;
  next_trigger(delay);
}

void ApbTransport::pause_here() {
  if (cmd_ == Command::Transfer) {
    psel.write(false);  // bus idle unless the next transfer starts at this host point
    penable.write(false);
  }
  cmd_ = Command::None;
  done_ = true;
  if (completion_ == Completion::Pause)
    sc_core::sc_pause();
  else
    done_event_.notify(sc_core::SC_ZERO_TIME);
  next_trigger(kick_);
}

sc_core::sc_time ApbTransport::host_point_at_or_after(const sc_core::sc_time& t) const {
  const sc_core::sc_time::value_type period = period_.value(), offset = one_ps_.value(), v = t.value();
  if (v <= offset) return one_ps_;
  const sc_core::sc_time::value_type edges = (v - offset + period - 1) / period;  // ceil
  return sc_core::sc_time::from_value(edges * period + offset);
}

void ApbTransport::step() {
  try {
    if (phase_ == Phase::Pausing) {
      pause_here();
      return;
    }
    switch (cmd_) {
      case Command::None: next_trigger(kick_); return;
      case Command::Reset:
        // PRESETn low for three rising edges, released between edges (it is asynchronous), then
        // one edge with the chip running (testbench/rtl/tb_top.h does the same).
        if (phase_ == Phase::Start) {
          out_of_reset_ = false;
          presetn.write(false);
          psel.write(false);
          penable.write(false);
          pwrite.write(false);
          paddr.write(0);
          pwdata.write(0);
          count_ = 3;
          phase_ = Phase::ResetHold;
          next_trigger(pclk.posedge_event());
        } else if (phase_ == Phase::ResetHold) {
          if (--count_ == 0) {
            phase_ = Phase::ResetRun;
            next_trigger(period_ / 4);  // release a quarter period after the third edge
          } else {
            next_trigger(pclk.posedge_event());
          }
        } else if (phase_ == Phase::ResetRun && count_ == 0) {
          presetn.write(true);
          count_ = 1;
          next_trigger(pclk.posedge_event());
        } else {
          first_edge_ = sc_core::sc_time_stamp();
          out_of_reset_ = true;
          finish_at_host_point(one_ps_);
        }
        return;
      case Command::Idle:
        psel.write(false);
        penable.write(false);
        if (count_ == 0) {
          finish_at_host_point(sc_core::SC_ZERO_TIME);
        } else {
          // The host point after the count-th edge from here: count periods later.
          finish_at_host_point(period_ * static_cast<double>(count_));
        }
        return;
      case Command::WaitIrq:
        if (phase_ == Phase::Start) {
          if (irq.read()) {
            irq_seen_ = true;
            finish_at_host_point(sc_core::SC_ZERO_TIME);
            return;
          }
          irq_seen_ = false;
          if (count_ == 0) {
            finish_at_host_point(sc_core::SC_ZERO_TIME);
            return;
          }
          deadline_ = sc_core::sc_time_stamp() + period_ * static_cast<double>(count_);
          phase_ = Phase::Waiting;
          next_trigger(deadline_ - sc_core::sc_time_stamp(), irq.value_changed_event());
          return;
        }
        if (irq.read()) {  // irq rose in a delta after an edge: pause at that edge's host point
          irq_seen_ = true;
          finish_at_host_point(one_ps_);
        } else if (sc_core::sc_time_stamp() >= deadline_) {
          finish_at_host_point(sc_core::SC_ZERO_TIME);
        } else {
          next_trigger(deadline_ - sc_core::sc_time_stamp(), irq.value_changed_event());
        }
        return;
      case Command::Transfer:
        if (phase_ == Phase::Start) {  // setup phase, driven at the host point
          psel.write(true);
          penable.write(false);
          pwrite.write(write_);
          paddr.write(addr_);
          pwdata.write(write_ ? data_ : 0xDEADBEEFu);  // PWDATA is undefined in a read
          waits_ = 0;
          phase_ = Phase::Setup;
          next_trigger(pclk.posedge_event());
        } else if (phase_ == Phase::Setup) {  // the edge that ends the setup phase
          penable.write(true);
          phase_ = Phase::Access;
          next_trigger(pclk.posedge_event());
        } else {  // an edge that ends an access cycle: the values before it count
          if (pready.read()) {
            slave_error_ = pslverr.read();
            rdata_ = static_cast<std::uint32_t>(prdata.read().to_uint());
            ++transfers_;
            finish_at_host_point(one_ps_);
          } else if (++waits_ > max_wait_states_) {
            std::ostringstream os;
            os << "APB transfer to 0x" << std::hex << addr_ << std::dec << ": PREADY low for more than "
               << max_wait_states_ << " cycles";
            throw Error(os.str());
          } else {
            next_trigger(pclk.posedge_event());
          }
        }
        return;
    }
  } catch (...) {
    if (!error_) error_ = std::current_exception();
    failed_ = true;
    done_event_.notify(sc_core::SC_ZERO_TIME);  // a process waiting for the command sees failed()
    sc_core::sc_pause();
    next_trigger(kick_);
  }
}

}  // namespace hfgrid::cosim
