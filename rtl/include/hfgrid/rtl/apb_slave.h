// AMBA 3 APB slave front end (ARM IHI 0024B, "AMBA 3 APB Protocol Specification v1.0").
//
// A transfer is a setup phase (PSEL, !PENABLE) followed by one or more access cycles (PSEL,
// PENABLE); it completes in the access cycle where PREADY is high. This module tracks the phase
// and presents the access to the register block as a request (req_sel high in every access
// cycle); the register block answers combinationally with ready / rdata / err, and commits the
// transfer's effects on the clock edge that ends it. PSLVERR and PRDATA are driven only in the
// completing cycle (the only cycle in which APB defines them); otherwise they are 0. An access
// cycle that follows no setup phase (a protocol violation) is not passed on: it completes at
// once with no effect.
#pragma once

#include "hfgrid/rtl/sc_common.h"

namespace hfgrid::rtl {

class ApbSlave : public sc_module {
 public:
  sc_in<bool> pclk{"pclk"};
  sc_in<bool> presetn{"presetn"};
  sc_in<bool> psel{"psel"};
  sc_in<bool> penable{"penable"};
  sc_in<bool> pwrite{"pwrite"};
  sc_in<Word> paddr{"paddr"};
  sc_in<Word> pwdata{"pwdata"};
  sc_out<Word> prdata{"prdata"};
  sc_out<bool> pready{"pready"};
  sc_out<bool> pslverr{"pslverr"};

  sc_out<bool> req_sel{"req_sel"};
  sc_out<bool> req_write{"req_write"};
  sc_out<Word> req_addr{"req_addr"};
  sc_out<Word> req_wdata{"req_wdata"};
  sc_in<bool> rsp_ready{"rsp_ready"};
  sc_in<Word> rsp_rdata{"rsp_rdata"};
  sc_in<bool> rsp_err{"rsp_err"};

  SC_HAS_PROCESS(ApbSlave);
  explicit ApbSlave(const sc_module_name& name);

  void trace(sc_trace_file* tf) const;

 private:
  sc_signal<bool> setup_seen_{"setup_seen"}, setup_seen_next_{"setup_seen_next"};

  void comb();
  void regs();
};

}  // namespace hfgrid::rtl
