// The emulated chip as a SystemC module with a TLM-2.0 target socket, for virtual platforms with
// their own sc_main: instantiate a TlmChip beside your initiator (a processor model, a bus, a
// router), bind the initiator socket to `socket`, optionally an sc_in<bool> to irq(), and run
// sc_start yourself. The design inside is EmulatedChip's (the rtl chip, the analog core, the APB
// master); every transaction runs as one AMBA 3 APB transfer on the chip's pins, so the register
// semantics, PSLVERR causes and cycle counts are exactly those of the APB path. docs/cosim.md,
// "TLM-2.0 target socket", explains the binding, the timing and the response statuses.
//
//   int sc_main(int, char**) {
//     hfgrid::cosim::CosimConfig cfg;
//     cfg.array = 64;
//     hfgrid::cosim::TlmChip chip("chip", cfg);
//     Cpu cpu("cpu");                      // has a tlm_utils::simple_initiator_socket<Cpu, 32>
//     cpu.socket.bind(chip.socket);
//     cpu.irq(chip.irq());                 // sc_in<bool>
//     sc_core::sc_start(1, sc_core::SC_MS);
//     if (std::exception_ptr e = chip.take_error()) std::rethrow_exception(e);
//   }
//
// Transactions (IEEE 1666-2011 §11.1.1, blocking transport; the socket's own adaptor serves
// nb_transport callers): one 32-bit word at a register offset (hfgrid/rtl/register_map.h; a
// router in front of the chip subtracts the chip's base address). b_transport waits (wait()) for
// the transfer and returns a zero delay: an access issued at a host point (1 ps after a rising
// PCLK edge; every b_transport returns at one) takes exactly (2 + wait states) PCLK periods.
// Transactions issued before the reset has run (it runs from time 0, four PCLK edges) wait for it;
// concurrent callers are served one at a time.
//
// One chip per process, as for EmulatedChip: a TlmChip and an EmulatedChip are the same one
// elaboration (a second construction throws hfgrid::Error). An error inside the chip (an emulator
// failure, an impossible port state, PREADY low for more than max_wait_states) pauses the
// simulation (sc_pause: sc_start returns early) and take_error() returns it; every later
// transaction answers TLM_GENERIC_ERROR_RESPONSE. Unlike EmulatedChip, a TlmChip leaves SystemC's
// report handling (banner, SC_INFO messages) to the platform.
#pragma once

#include <cstdint>
#include <exception>
#include <memory>
#include <systemc>
#include <tlm>

#include "hfgrid/cosim/analog_engine.h"
#include "hfgrid/cosim/emulated_chip.h"

namespace hfgrid::cosim {

namespace detail {
class Elaboration;
}

class TlmChip : public sc_core::sc_module {
 public:
  /// The chip's TLM-2.0 target socket: 32-bit bus, base protocol.
  tlm::tlm_target_socket<32> socket{"socket"};

  /// Elaborates the chip as a child of this module (CosimConfig::host_bus does not apply: the
  /// socket is the only way in). Throws InputError on an unsupported configuration, as
  /// EmulatedChip does, and hfgrid::Error when a chip was already elaborated in this process.
  TlmChip(const sc_core::sc_module_name& name, const CosimConfig& config);
  ~TlmChip() override;
  TlmChip(const TlmChip&) = delete;
  TlmChip& operator=(const TlmChip&) = delete;

  const char* kind() const override { return "hfgrid::cosim::TlmChip"; }

  /// The chip's interrupt line.
  const sc_core::sc_signal_in_if<bool>& irq() const;
  /// The PCLK period (1 / clock_hz rounded to 1 ps).
  sc_core::sc_time clock_period() const;
  /// The reset has run: transactions reach the registers from here on.
  bool out_of_reset() const;
  /// APB transfers run so far, and the wait states of the last.
  std::uint64_t transfers() const;
  unsigned last_wait_states() const;
  /// The analog core: present grid, DAC voltages, samples, configuration log, counters.
  const AnalogEngine& engine() const;
  /// The error that paused the simulation, or null (each error is returned once).
  std::exception_ptr take_error();
  const CosimConfig& config() const { return cfg_; }

 private:
  CosimConfig cfg_;
  std::unique_ptr<detail::Elaboration> elab_;
};

}  // namespace hfgrid::cosim
