#include "tlm_host_initiator.h"

#include <cstring>

namespace hfgrid::cosim::detail {

TlmHostInitiator::TlmHostInitiator(const sc_core::sc_module_name& name) : sc_core::sc_module(name) {
  SC_THREAD(run);
}

void TlmHostInitiator::post(bool write, std::uint32_t addr, std::uint32_t data) {
  write_ = write, addr_ = addr, wdata_ = data;
  done_ = false;
  kick_.notify(sc_core::SC_ZERO_TIME);
}

void TlmHostInitiator::run() {
  for (;;) {
    wait(kick_);
    // A payload as §14.7 wants it for a new transaction: every attribute set, the response
    // status TLM_INCOMPLETE_RESPONSE, no byte enables, no streaming, no DMI hint.
    trans_.set_command(write_ ? tlm::TLM_WRITE_COMMAND : tlm::TLM_READ_COMMAND);
    trans_.set_address(addr_);
    std::memcpy(data_, &wdata_, sizeof data_);  // host byte order (§14.18)
    trans_.set_data_ptr(data_);
    trans_.set_data_length(sizeof data_);
    trans_.set_streaming_width(sizeof data_);
    trans_.set_byte_enable_ptr(nullptr);
    trans_.set_byte_enable_length(0);
    trans_.set_dmi_allowed(false);
    trans_.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
    sc_core::sc_time delay = sc_core::SC_ZERO_TIME;
    const sc_core::sc_time start = sc_core::sc_time_stamp();
    socket->b_transport(trans_, delay);
    seen_ = sc_core::sc_time_stamp() - start + delay;
    if (delay > sc_core::SC_ZERO_TIME) wait(delay);  // an annotating target: let its time pass
    std::memcpy(&rdata_, data_, sizeof rdata_);
    done_ = true;
    sc_core::sc_pause();
  }
}

}  // namespace hfgrid::cosim::detail
