// The chip in a SystemC user's own platform: a TlmChip (hfgrid/cosim/tlm_chip.h) and an
// initiator module bound to its target socket and its irq line, elaborated and run by this
// process with sc_start, as a virtual platform's sc_main would. Checks the timing a TLM initiator
// sees (exactly the APB cycles, IEEE 1666-2011 §11.1.3 synchronisation of a time offset, two
// initiators served in turn), the response statuses of §14.17 for payloads the chip cannot take
// and for PSLVERR, the chip's own record of rejected transfers, and the interrupt.
#pragma once

#include "hfgrid/cosim/emulated_chip.h"

namespace hfgrid::tb {

/// Exit code 0 when every check passed, 1 when one failed.
int run_tlm_platform(const cosim::CosimConfig& cfg);

}  // namespace hfgrid::tb
