// The host's TLM-2.0 initiator inside the simulation (CosimConfig::host_bus = HostBus::Tlm): the
// owner outside the simulation posts one register access at the host point and runs
// sc_start(bound); the initiator's thread calls b_transport on the chip's target socket with the
// generic payload of one 32-bit word and a zero delay, and pauses the simulation (sc_pause) when
// the call has returned and any delay the target annotated has passed. What the host sees is thus
// the same as with the APB transport (apb_transport.h): the access ends at the host point after
// the transfer's completing edge.
#pragma once

#include <tlm_utils/simple_initiator_socket.h>
#include <cstdint>
#include <systemc>
#include <tlm>

namespace hfgrid::cosim::detail {

class TlmHostInitiator : public sc_core::sc_module {
 public:
  tlm_utils::simple_initiator_socket<TlmHostInitiator, 32> socket{"socket"};

  SC_HAS_PROCESS(TlmHostInitiator);
  explicit TlmHostInitiator(const sc_core::sc_module_name& name);

  /// Posts one access (outside the simulation, at the host point).
  void post(bool write, std::uint32_t addr, std::uint32_t data);
  bool done() const { return done_; }
  // ---- the last access ----
  tlm::tlm_response_status response() const { return trans_.get_response_status(); }
  std::uint32_t rdata() const { return rdata_; }
  /// Its duration as this initiator sees it: the time b_transport consumed plus the delay it
  /// returned (IEEE 1666-2011 §11.1.3).
  sc_core::sc_time seen() const { return seen_; }

 private:
  tlm::tlm_generic_payload trans_;
  unsigned char data_[4] = {};
  bool write_ = false, done_ = true;
  std::uint32_t addr_ = 0, wdata_ = 0, rdata_ = 0;
  sc_core::sc_time seen_;
  sc_core::sc_event kick_;

  void run();  // SC_THREAD
};

}  // namespace hfgrid::cosim::detail
