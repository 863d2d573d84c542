#include "hfgrid/cosim/tlm_chip.h"

#include "chip_sim.h"

namespace hfgrid::cosim {

TlmChip::TlmChip(const sc_core::sc_module_name& name, const CosimConfig& config)
    : sc_core::sc_module(name), cfg_(config) {
  // Built here, inside this module's constructor, so that the design is this module's child.
  elab_ = std::make_unique<detail::Elaboration>(
      config, detail::SimOptions{.tlm_target = true, .reset_at_start = true, .quiet = false});
  socket.bind(*elab_->sim->target_socket());  // hierarchical: this socket is the transactor's
}

TlmChip::~TlmChip() = default;

const sc_core::sc_signal_in_if<bool>& TlmChip::irq() const { return elab_->sim->irq_signal(); }
sc_core::sc_time TlmChip::clock_period() const { return elab_->period; }
bool TlmChip::out_of_reset() const { return elab_->sim->transport().out_of_reset(); }
std::uint64_t TlmChip::transfers() const { return elab_->sim->transport().transfers(); }
unsigned TlmChip::last_wait_states() const { return elab_->sim->transport().wait_states(); }
const AnalogEngine& TlmChip::engine() const { return *elab_->engine; }
std::exception_ptr TlmChip::take_error() { return elab_->take_error(); }

}  // namespace hfgrid::cosim
