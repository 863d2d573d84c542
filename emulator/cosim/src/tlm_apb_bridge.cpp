#include "tlm_apb_bridge.h"

#include <cstring>
#include <limits>

#include "hfgrid/rtl/register_map.h"

namespace hfgrid::cosim::detail {

namespace rm = rtl::regmap;

namespace {
constexpr unsigned kWordBytes = 4;  // one APB data word (PWDATA, PRDATA)
}

tlm::tlm_response_status payload_status(const tlm::tlm_generic_payload& trans) {
  // §14.12 (data length) and §14.15 (streaming width): one word a transfer. A streaming width
  // of 4 or more never wraps within 4 bytes: the same as no streaming.
  if (trans.get_data_length() != kWordBytes || trans.get_streaming_width() < kWordBytes)
    return tlm::TLM_BURST_ERROR_RESPONSE;
  // §14.13-14.14: the byte enable array repeats over the data; every byte must be enabled.
  if (const unsigned char* be = trans.get_byte_enable_ptr()) {
    const unsigned n = trans.get_byte_enable_length();
    if (n == 0) return tlm::TLM_BYTE_ENABLE_ERROR_RESPONSE;
    for (unsigned i = 0; i < kWordBytes; ++i)
      if (be[i % n] != TLM_BYTE_ENABLED) return tlm::TLM_BYTE_ENABLE_ERROR_RESPONSE;
  }
  if (trans.get_address() > std::numeric_limits<std::uint32_t>::max()) return tlm::TLM_ADDRESS_ERROR_RESPONSE;
  if (trans.get_data_ptr() == nullptr) return tlm::TLM_GENERIC_ERROR_RESPONSE;  // §14.11: none to act on
  return tlm::TLM_OK_RESPONSE;
}

tlm::tlm_response_status slave_error_status(std::uint32_t addr, bool write) {
  // The chip raises PSLVERR for the first cause in its order (docs/chip.md, "PSLVERR"): ADDR for
  // an address that is no register of the table or not word-aligned, then READ_ONLY for a write
  // to a read-only register; the rest concern the value or the chip's state.
  const rm::Register* reg = addr % kWordBytes == 0 ? rm::find_register(addr) : nullptr;
  if (reg == nullptr) return tlm::TLM_ADDRESS_ERROR_RESPONSE;
  if (write && reg->access == rm::Access::ReadOnly) return tlm::TLM_COMMAND_ERROR_RESPONSE;
  return tlm::TLM_GENERIC_ERROR_RESPONSE;
}

TlmApbBridge::TlmApbBridge(const sc_core::sc_module_name& name, ApbTransport& apb, bool reset_at_start)
    : sc_core::sc_module(name), apb_(apb) {
  socket.register_b_transport(this, &TlmApbBridge::b_transport);
  if (reset_at_start) {
    SC_METHOD(start_reset);  // initialized and with no sensitivity: runs once, at time 0
  }
}

void TlmApbBridge::start_reset() { apb_.post_reset(ApbTransport::Completion::Notify); }

bool TlmApbBridge::wait_done() {
  while (!apb_.done()) {
    if (apb_.failed()) return false;
    wait(apb_.done_event());
  }
  return !apb_.failed();
}

bool TlmApbBridge::wait_for_bus() {
  while (!apb_.out_of_reset() || !apb_.done()) {  // the reset (or a host command) still runs
    if (apb_.failed()) return false;
    wait(apb_.done_event());
  }
  const sc_core::sc_time now = sc_core::sc_time_stamp();
  const sc_core::sc_time start = apb_.host_point_at_or_after(now);
  if (start > now) wait(start - now);
  return !apb_.failed();
}

void TlmApbBridge::b_transport(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay) {
  const tlm::tlm_command cmd = trans.get_command();
  if (cmd == tlm::TLM_IGNORE_COMMAND) {
    trans.set_response_status(tlm::TLM_OK_RESPONSE);
    return;
  }
  if (const tlm::tlm_response_status s = payload_status(trans); s != tlm::TLM_OK_RESPONSE) {
    trans.set_response_status(s);  // never reached the bus: no chip time, the delay unchanged
    return;
  }
  // Synchronise (§11.1.3): the transaction starts at sc_time_stamp() + delay.
  if (delay > sc_core::SC_ZERO_TIME) wait(delay);
  delay = sc_core::SC_ZERO_TIME;

  struct Lock {  // sc_mutex has no RAII guard of its own
    sc_core::sc_mutex& m;
    explicit Lock(sc_core::sc_mutex& mutex) : m(mutex) { m.lock(); }
    ~Lock() { m.unlock(); }
    Lock(const Lock&) = delete;
    Lock& operator=(const Lock&) = delete;
  } lock(bus_);

  const bool write = cmd == tlm::TLM_WRITE_COMMAND;
  const auto addr = static_cast<std::uint32_t>(trans.get_address());
  std::uint32_t data = 0;
  if (write) std::memcpy(&data, trans.get_data_ptr(), kWordBytes);  // host byte order (§14.18)
  if (!wait_for_bus()) {
    trans.set_response_status(tlm::TLM_GENERIC_ERROR_RESPONSE);
    return;
  }
  apb_.post_transfer(write, addr, data, ApbTransport::Completion::Notify);
  if (!wait_done()) {  // PREADY low for more than max_wait_states: the error waits in take_error()
    trans.set_response_status(tlm::TLM_GENERIC_ERROR_RESPONSE);
    return;
  }
  if (apb_.slave_error()) {
    trans.set_response_status(slave_error_status(addr, write));
    return;
  }
  if (!write) {
    const std::uint32_t rdata = apb_.rdata();
    std::memcpy(trans.get_data_ptr(), &rdata, kWordBytes);
  }
  trans.set_response_status(tlm::TLM_OK_RESPONSE);
}

}  // namespace hfgrid::cosim::detail
