// The emulated chip's TLM-2.0 target: a transactor that runs every blocking transport call
// (IEEE 1666-2011 §11.1.1) as one AMBA 3 APB transfer (ARM IHI 0024B) on the chip's pins,
// through the same APB master state machine the host's own transfers use (apb_transport.h). The
// register map table and the rtl's register block therefore decide every register's behaviour,
// over TLM as over APB; the transactor only translates the generic payload.
//
// Timing: b_transport consumes the time with wait() and returns the delay argument as zero.
//  * It first waits out the incoming delay (the initiator's local time offset, §11.1.3): the
//    transaction's start is then the initiator's local time, which the chip's clock has reached.
//  * The transfer begins at the first host point (1 ps after a rising PCLK edge) at or after
//    that start, and ends at the host point after its completing edge: (2 + wait states) PCLK
//    periods later (setup, access, PREADY low; IHI 0024B §3). An initiator that calls at a host
//    point, as every initiator does after a previous call returned, therefore sees exactly
//    (2 + wait states) periods; a call between host points first waits for the next one.
// Why not annotate (return at once with delay += duration, the loosely-timed style): the chip's
// registers change with its clock (the settle timer counts, a conversion fills ADC_DATA, a burst
// fills the FIFO), so what a read returns depends on the cycle in which it happens. A target that
// answered ahead of simulated time would have to know the chip's future state; the rtl computes it
// only as the kernel advances. Waiting keeps the register values, the irq line and the analog
// state consistent with the initiator's time, and the duration the initiator observes is still
// the APB transfer's (docs/cosim.md, "TLM-2.0 target socket").
//
// Accepted: TLM_READ_COMMAND and TLM_WRITE_COMMAND of exactly one 32-bit word (data length 4,
// streaming width >= 4, no byte enable disabled) at an address below 2^32 (the register offset on
// PADDR). TLM_IGNORE_COMMAND completes with TLM_OK_RESPONSE and no transfer. Response statuses
// follow §14.17 ("Response status attribute"):
//  * data length other than 4 or streaming width below 4: TLM_BURST_ERROR_RESPONSE, no transfer
//    (APB moves one word a transfer and has no bursts);
//  * a disabled byte enable: TLM_BYTE_ENABLE_ERROR_RESPONSE, no transfer (APB3 has no PSTRB; write
//    strobes came with APB4, IHI 0024C);
//  * an address of 2^32 or more: TLM_ADDRESS_ERROR_RESPONSE, no transfer (PADDR is 32 bits);
//  * PSLVERR from the chip (the transfer ran and the chip recorded it in ERROR, ERROR_ADDR and
//    IRQ_STATUS, as over APB): TLM_ADDRESS_ERROR_RESPONSE when the address is not a register of the
//    map (the chip's cause is then ERROR.ADDR, the first in its order, docs/chip.md "PSLVERR"),
//    TLM_COMMAND_ERROR_RESPONSE for a write to a read-only register (ERROR.READ_ONLY, the second),
//    else TLM_GENERIC_ERROR_RESPONSE (a bad value or a busy chip: none of the specific statuses).
// Data: the word is in the data array in host byte order, as §14.18 ("Endianness") puts a word as
// wide as the bus. No DMI (registers have side effects) and no debug transport (a debug read of
// FIFO_DATA would pop it): the socket's defaults refuse both.
#pragma once

#include <tlm_utils/simple_target_socket.h>
#include <cstdint>
#include <systemc>
#include <tlm>

#include "apb_transport.h"

namespace hfgrid::cosim::detail {

/// The status §14.17 gives a payload the transactor cannot put on the APB bus as one transfer;
/// TLM_OK_RESPONSE when it can.
tlm::tlm_response_status payload_status(const tlm::tlm_generic_payload& trans);
/// The status of a transfer the chip answered with PSLVERR.
tlm::tlm_response_status slave_error_status(std::uint32_t addr, bool write);

class TlmApbBridge : public sc_core::sc_module {
 public:
  tlm_utils::simple_target_socket<TlmApbBridge, 32> socket{"socket"};

  SC_HAS_PROCESS(TlmApbBridge);
  /// `reset_at_start`: post the chip's reset at the start of the simulation (a platform with no
  /// host to run it); transactions wait for the reset's end either way.
  TlmApbBridge(const sc_core::sc_module_name& name, ApbTransport& apb, bool reset_at_start);

 private:
  ApbTransport& apb_;
  sc_core::sc_mutex bus_{"bus"};  ///< one transaction on the APB bus at a time

  void b_transport(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay);
  void start_reset();  // SC_METHOD, once at initialization
  /// Waits until the reset has run and the transport is idle, then until a host point; false when
  /// the transport failed.
  bool wait_for_bus();
  /// Waits for the posted command; false when the transport failed.
  bool wait_done();
};

}  // namespace hfgrid::cosim::detail
