#include "hfgrid/rtl/apb_slave.h"

namespace hfgrid::rtl {

ApbSlave::ApbSlave(const sc_module_name& name) : sc_module(name) {
  SC_METHOD(comb);
  sensitive << psel << penable << pwrite << paddr << pwdata << rsp_ready << rsp_rdata << rsp_err
            << setup_seen_;
  SC_CTHREAD(regs, pclk.pos());
  async_reset_signal_is(presetn, false);
}

void ApbSlave::comb() {
  const bool access = psel.read() && penable.read() && setup_seen_.read();
  const bool ready = !access || rsp_ready.read();
  req_sel.write(access);
  req_write.write(pwrite.read());
  req_addr.write(paddr.read());
  req_wdata.write(pwdata.read());
  pready.write(ready);
  pslverr.write(access && ready && rsp_err.read());
  prdata.write(access && ready && !pwrite.read() ? rsp_rdata.read() : Word(0));
  // The phase after this edge: an access follows a setup, and continues while PREADY is low.
  setup_seen_next_.write((psel.read() && !penable.read()) || (access && !ready));
}

void ApbSlave::regs() {
  setup_seen_.write(false);
  wait();
  while (true) {
    load(setup_seen_, setup_seen_next_);
    wait();
  }
}

void ApbSlave::trace(sc_trace_file* tf) const {
  trace_sig(tf, psel), trace_sig(tf, penable), trace_sig(tf, pwrite), trace_sig(tf, paddr);
  trace_sig(tf, pwdata), trace_sig(tf, prdata), trace_sig(tf, pready), trace_sig(tf, pslverr);
  trace_sig(tf, setup_seen_);
}

}  // namespace hfgrid::rtl
