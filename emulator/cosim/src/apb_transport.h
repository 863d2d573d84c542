// The emulated chip's bus transport: an AMBA 3 APB master (ARM IHI 0024B) inside the SystemC
// simulation, commanded from outside it. The owner posts a command (reset, a transfer, idle
// cycles, wait for the interrupt), notifies kick() and runs sc_start(bound); the transport pauses
// the simulation (sc_pause) 1 ps after the rising edge that ends the command: the "host point"
// where every command starts and ends. The pause 1 ps after the edge (not at the edge) lets the
// edge's delta cycles settle first, so the owner reads settled combinational outputs (irq).
//
// A command may instead be posted from a process inside the simulation (the TLM-2.0 target's
// transactor, tlm_apb_bridge.h) with Completion::Notify: then the transport notifies
// done_event() at the host point rather than pausing, and the same state machine drives the
// same pins, so both paths run one and the same APB transfer.
//
// Transfer timing, as the testbench's bus-functional master (testbench/rtl/apb_master.cpp):
// setup phase driven at the host point (PSEL, !PENABLE), access phase from the next edge
// (PENABLE), completion at the first later edge where PREADY is high; PRDATA and PSLVERR are
// sampled at that edge (the values before it). Back-to-back transfers take 2 cycles.
#pragma once

#include <cstdint>
#include <exception>
#include <systemc>

#include "hfgrid/rtl/sc_common.h"

namespace hfgrid::cosim {

class ApbTransport : public sc_core::sc_module {
 public:
  using Word = rtl::Word;

  sc_core::sc_in<bool> pclk{"pclk"};
  sc_core::sc_out<bool> presetn{"presetn"};
  sc_core::sc_out<bool> psel{"psel"};
  sc_core::sc_out<bool> penable{"penable"};
  sc_core::sc_out<bool> pwrite{"pwrite"};
  sc_core::sc_out<Word> paddr{"paddr"};
  sc_core::sc_out<Word> pwdata{"pwdata"};
  sc_core::sc_in<Word> prdata{"prdata"};
  sc_core::sc_in<bool> pready{"pready"};
  sc_core::sc_in<bool> pslverr{"pslverr"};
  sc_core::sc_in<bool> irq{"irq"};

  enum class Command { None, Reset, Transfer, Idle, WaitIrq };
  /// Who waits for a command: the owner outside the simulation (the transport pauses the
  /// simulation at the command's host point) or a process inside it (done_event() is notified).
  enum class Completion { Pause, Notify };

  SC_HAS_PROCESS(ApbTransport);
  ApbTransport(const sc_core::sc_module_name& name, sc_core::sc_time period, unsigned max_wait_states);

  // ---- posting commands (at the host point: from outside the simulation with Pause, from a
  //      process inside it with Notify) ----
  void post_reset(Completion completion = Completion::Pause);
  void post_transfer(bool write, std::uint32_t addr, std::uint32_t data,
                     Completion completion = Completion::Pause);
  void post_idle(std::uint64_t cycles);
  void post_wait_irq(std::uint64_t max_cycles);

  bool done() const { return done_; }
  /// Notified at the host point that ends a Completion::Notify command, and when a command fails.
  const sc_core::sc_event& done_event() const { return done_event_; }
  /// A command failed (the error waits in take_error()); the transport accepts no more commands.
  bool failed() const { return failed_; }
  /// The reset has run (PRESETn released and one edge with the chip running).
  bool out_of_reset() const { return out_of_reset_; }
  /// The first host point (1 ps after a rising PCLK edge; the clock's edges are at multiples of
  /// the period from time 0) at or after `t`.
  sc_core::sc_time host_point_at_or_after(const sc_core::sc_time& t) const;
  std::exception_ptr take_error() {
    std::exception_ptr e = error_;
    error_ = nullptr;
    return e;
  }
  // ---- results ----
  bool slave_error() const { return slave_error_; }
  std::uint32_t rdata() const { return rdata_; }
  unsigned wait_states() const { return waits_; }
  bool irq_seen() const { return irq_seen_; }
  std::uint64_t transfers() const { return transfers_; }
  /// The time of the rising edge after the reset release (cycle 1), for cycle counting.
  sc_core::sc_time first_edge() const { return first_edge_; }

 private:
  sc_core::sc_time period_;
  sc_core::sc_time one_ps_{1, sc_core::SC_PS};
  unsigned max_wait_states_;
  Command cmd_ = Command::None;
  Completion completion_ = Completion::Pause;
  enum class Phase { Start, Setup, Access, ResetHold, ResetRun, Waiting, Pausing } phase_ = Phase::Start;
  bool write_ = false;
  std::uint32_t addr_ = 0, data_ = 0;
  std::uint64_t count_ = 0;
  sc_core::sc_time deadline_;
  bool done_ = true, slave_error_ = false, irq_seen_ = false, failed_ = false, out_of_reset_ = false;
  std::uint32_t rdata_ = 0;
  unsigned waits_ = 0;
  std::uint64_t transfers_ = 0;
  sc_core::sc_time first_edge_;
  sc_core::sc_event kick_, done_event_;
  std::exception_ptr error_;

  void post(Command c, Completion completion = Completion::Pause);
  void step();        // the command's state machine (dynamic sensitivity)
  void pause_here();  // the host point: end the command and pause
  void finish_at_host_point(const sc_core::sc_time& delay);
};

}  // namespace hfgrid::cosim
