#include "tlm_platform.h"

#include <tlm_utils/simple_initiator_socket.h>
#include <cmath>
#include <cstring>
#include <iostream>
#include <string>
#include <systemc>
#include <tlm>
#include <vector>

#include "checker.h"
#include "hfgrid/core/cell_kind.h"
#include "hfgrid/core/error.h"
#include "hfgrid/cosim/tlm_chip.h"
#include "hfgrid/rtl/register_map.h"

namespace hfgrid::tb {

namespace {

namespace rm = rtl::regmap;
using sc_core::sc_time;

std::string ps(const sc_time& t) { return std::to_string(std::llround(t.to_seconds() * 1e12)) + " ps"; }

const char* status_name(tlm::tlm_response_status s) {
  switch (s) {
    case tlm::TLM_OK_RESPONSE: return "TLM_OK_RESPONSE";
    case tlm::TLM_INCOMPLETE_RESPONSE: return "TLM_INCOMPLETE_RESPONSE";
    case tlm::TLM_GENERIC_ERROR_RESPONSE: return "TLM_GENERIC_ERROR_RESPONSE";
    case tlm::TLM_ADDRESS_ERROR_RESPONSE: return "TLM_ADDRESS_ERROR_RESPONSE";
    case tlm::TLM_COMMAND_ERROR_RESPONSE: return "TLM_COMMAND_ERROR_RESPONSE";
    case tlm::TLM_BURST_ERROR_RESPONSE: return "TLM_BURST_ERROR_RESPONSE";
    case tlm::TLM_BYTE_ENABLE_ERROR_RESPONSE: return "TLM_BYTE_ENABLE_ERROR_RESPONSE";
  }
  return "?";
}

/// One transaction as an initiator issues it, and what it saw.
struct Access {
  tlm::tlm_command cmd = tlm::TLM_READ_COMMAND;
  std::uint64_t addr = 0;
  std::uint32_t data = 0;  ///< to write, or read
  unsigned length = 4, streaming_width = 4;
  std::vector<unsigned char> byte_enables;  ///< empty: no byte enable array
  sc_time offset;  ///< the initiator's local time offset (the delay argument at the call)
  // ---- results ----
  tlm::tlm_response_status status = tlm::TLM_INCOMPLETE_RESPONSE;
  sc_time returned;  ///< the delay argument at the return
  sc_time end;       ///< sc_time_stamp() at the return
  sc_time seen;      ///< (end + returned) - (call + offset): the transaction's duration from its start
};

Access read(std::uint64_t addr) {
  Access a;
  a.addr = addr;
  return a;
}

Access write(std::uint64_t addr, std::uint32_t data) {
  Access a;
  a.cmd = tlm::TLM_WRITE_COMMAND;
  a.addr = addr, a.data = data;
  return a;
}

/// A processor's bus interface, as a virtual platform would have it: an initiator socket bound to
/// the chip's target socket, and the chip's interrupt line.
class PlatformInitiator : public sc_core::sc_module {
 public:
  tlm_utils::simple_initiator_socket<PlatformInitiator, 32> socket{"socket"};
  sc_core::sc_in<bool> irq{"irq"};

  SC_HAS_PROCESS(PlatformInitiator);
  PlatformInitiator(const sc_core::sc_module_name& name, const cosim::TlmChip& chip, Checker& check)
      : sc_core::sc_module(name), chip_(chip), check_(check) {
    SC_THREAD(main);
    SC_THREAD(rival);
  }
  bool finished() const { return finished_; }

 private:
  const cosim::TlmChip& chip_;
  Checker& check_;
  bool finished_ = false, rival_finished_ = false;
  sc_core::sc_event rival_go_, rival_done_;
  Access rival_access_;

  Access transact(Access a) {
    tlm::tlm_generic_payload trans;
    unsigned char buf[8] = {};
    std::memcpy(buf, &a.data, sizeof a.data);  // host byte order (IEEE 1666-2011 §14.18)
    trans.set_command(a.cmd);
    trans.set_address(a.addr);
    trans.set_data_ptr(buf);
    trans.set_data_length(a.length);
    trans.set_streaming_width(a.streaming_width);
    trans.set_byte_enable_ptr(a.byte_enables.empty() ? nullptr : a.byte_enables.data());
    trans.set_byte_enable_length(static_cast<unsigned>(a.byte_enables.size()));
    trans.set_dmi_allowed(false);
    trans.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
    sc_time delay = a.offset;
    const sc_time call = sc_core::sc_time_stamp();
    socket->b_transport(trans, delay);
    a.end = sc_core::sc_time_stamp();
    a.returned = delay;
    a.seen = a.end + delay - (call + a.offset);
    a.status = trans.get_response_status();
    if (a.cmd == tlm::TLM_READ_COMMAND) std::memcpy(&a.data, buf, sizeof a.data);
    return a;
  }

  /// The status, the duration from the transaction's start and a zero returned delay.
  void expect(const Access& a, tlm::tlm_response_status status, const sc_time& duration,
              const std::string& what) {
    check_(a.status == status, what + ": " + status_name(a.status) + ", expected " + status_name(status));
    check_(a.seen == duration, what + ": took " + ps(a.seen) + ", expected " + ps(duration));
    check_(a.returned == sc_core::SC_ZERO_TIME,
           what + ": the delay returned is zero (" + ps(a.returned) + ")");
  }

  std::uint32_t reg(std::uint32_t addr) { return transact(read(addr)).data; }

  void rival() {
    for (;;) {
      wait(rival_go_);
      rival_access_ = transact(rival_access_);
      rival_finished_ = true;
      rival_done_.notify();
    }
  }

  void main() {
    const sc_time period = chip_.clock_period(), one_ps(1, sc_core::SC_PS);
    const unsigned bits = chip_.config().adc_bits;
    auto at_host_point = [&](const sc_time& t) { return (t - one_ps).value() % period.value() == 0; };

    // Issued at time 0, before the reset has run: the transaction waits for it.
    const Access first = transact(read(rm::kId));
    check_(first.status == tlm::TLM_OK_RESPONSE && first.data == rm::kIdValue, "ID at time 0");
    // The reset (apb_transport.cpp): PRESETn low for three rising edges after time 0, released,
    // one edge running: it ends at the host point after the fourth edge.
    check_(chip_.out_of_reset() && at_host_point(first.end) && first.end == 6 * period + one_ps,
           "the access issued at time 0 ran after the reset (4 periods + 1 ps) and took 2 periods: ends at " +
               ps(first.end));
    std::cout << "reset and first access done at " << ps(first.end) << " (PCLK " << ps(period) << ")\n";

    // Back-to-back accesses from host points: exactly the APB transfer's 2 cycles each.
    sc_time t0 = sc_core::sc_time_stamp();
    for (int i = 0; i < 10; ++i) {
      const Access a = transact(read(rm::kVersion));
      expect(a, tlm::TLM_OK_RESPONSE, 2 * period, "VERSION read " + std::to_string(i));
      check_(a.data == rm::kVersionValue, "VERSION value");
    }
    check_(sc_core::sc_time_stamp() - t0 == 20 * period, "ten back-to-back reads take 20 PCLK periods");
    expect(transact(write(rm::kGateDac, 200)), tlm::TLM_OK_RESPONSE, 2 * period, "GATE_DAC write");
    check_(reg(rm::kGateDac) == 200, "GATE_DAC reads back 200");
    // A conversion: ADC_DATA back-to-back after ADC_NODE waits 2 + B cycles (docs/chip.md, Timing).
    expect(transact(write(rm::kAdcNode, 0)), tlm::TLM_OK_RESPONSE, 2 * period, "ADC_NODE write");
    const Access adc = transact(read(rm::kAdcData));
    expect(adc, tlm::TLM_OK_RESPONSE, (4.0 + bits) * period, "ADC_DATA read back-to-back");
    check_(chip_.last_wait_states() == 2 + bits && (adc.data & rm::adc_data::kValid) != 0,
           "ADC_DATA: 2 + B wait states, VALID (" + std::to_string(chip_.last_wait_states()) + ")");
    std::cout << "one register access: " << ps(2 * period) << "; ADC_DATA after ADC_NODE: " << ps(adc.seen)
              << " (" << chip_.last_wait_states() << " wait states)\n";

    // A loosely-timed initiator's local time offset is waited out first (§11.1.3): a whole number
    // of periods keeps the transaction at a host point, a fraction moves it to the next one.
    Access lt = read(rm::kId);
    lt.offset = 2 * period;
    const sc_time call = sc_core::sc_time_stamp();
    lt = transact(lt);
    expect(lt, tlm::TLM_OK_RESPONSE, 2 * period, "a read with a 2-period time offset");
    check_(lt.end == call + 4 * period, "... ends 2 + 2 periods after the call");
    lt = read(rm::kId);
    lt.offset = sc_time::from_value(period.value() * 3 / 10);
    lt = transact(lt);
    expect(lt, tlm::TLM_OK_RESPONSE, period - lt.offset + 2 * period,
           "a read with a 0.3-period time offset (waits for the next host point)");

    // Payloads the APB bus cannot carry: rejected at once, no transfer, the delay left as it was.
    const std::uint64_t transfers0 = chip_.transfers();
    t0 = sc_core::sc_time_stamp();
    struct Bad {
      Access a;
      tlm::tlm_response_status status;
      const char* what;
    };
    std::vector<Bad> bad;
    Access a = read(rm::kId);
    a.length = 2;
    bad.push_back({a, tlm::TLM_BURST_ERROR_RESPONSE, "a 16-bit read"});
    a.length = 8, a.streaming_width = 8;
    bad.push_back({a, tlm::TLM_BURST_ERROR_RESPONSE, "a 64-bit read"});
    a.length = 4, a.streaming_width = 2;
    bad.push_back({a, tlm::TLM_BURST_ERROR_RESPONSE, "a streaming width of 2"});
    a.streaming_width = 4, a.byte_enables = {0xFF, 0xFF, 0x00, 0x00};
    bad.push_back({a, tlm::TLM_BYTE_ENABLE_ERROR_RESPONSE, "a read of the low half word"});
    Access w = write(rm::kGateDac, 7);
    w.byte_enables = {0x00};
    bad.push_back({w, tlm::TLM_BYTE_ENABLE_ERROR_RESPONSE, "a write with every byte disabled"});
    bad.push_back({read(std::uint64_t{1} << 32), tlm::TLM_ADDRESS_ERROR_RESPONSE, "an address beyond PADDR"});
    Access ignore = read(rm::kFifoData);
    ignore.cmd = tlm::TLM_IGNORE_COMMAND;
    bad.push_back({ignore, tlm::TLM_OK_RESPONSE, "TLM_IGNORE_COMMAND"});
    for (Bad& b : bad) {
      b.a.offset = sc_time(5, sc_core::SC_NS);
      const Access r = transact(b.a);
      check_(r.status == b.status, std::string(b.what) + ": " + status_name(r.status));
      check_(r.returned == b.a.offset && r.seen == sc_core::SC_ZERO_TIME,
             std::string(b.what) + ": no time consumed, the delay unchanged");
    }
    check_(chip_.transfers() == transfers0 && sc_core::sc_time_stamp() == t0,
           "rejected payloads run no APB transfer and consume no time");
    check_(reg(rm::kError) == 0 && reg(rm::kGateDac) == 200, "... and leave the chip as it was");
    a = read(rm::kId);
    a.byte_enables = {0xFF};  // repeated over the word (§14.13): every byte enabled
    a = transact(a);
    expect(a, tlm::TLM_OK_RESPONSE, 2 * period, "a read with every byte enabled");
    check_(a.data == rm::kIdValue, "... reads ID");

    // PSLVERR: the transfer ran (2 cycles) and the chip recorded it exactly as over APB.
    const struct {
      Access a;
      tlm::tlm_response_status status;
      std::uint32_t flag;
      const char* what;
    } rejected[] = {
        {read(0x07C), tlm::TLM_ADDRESS_ERROR_RESPONSE, rm::error::kAddr, "a read past the map"},
        {read(0x002), tlm::TLM_ADDRESS_ERROR_RESPONSE, rm::error::kAddr, "an unaligned read"},
        {read(0x1000), tlm::TLM_ADDRESS_ERROR_RESPONSE, rm::error::kAddr, "a read above 4 KiB"},
        {write(rm::kId, 1), tlm::TLM_COMMAND_ERROR_RESPONSE, rm::error::kReadOnly, "a write to ID"},
        {write(rm::kGateDac, 0), tlm::TLM_GENERIC_ERROR_RESPONSE, rm::error::kCode, "GATE_DAC 0"},
        {write(rm::kCtrl, rm::ctrl::kSettle), tlm::TLM_GENERIC_ERROR_RESPONSE, rm::error::kNoGoal,
         "CTRL.SETTLE without a goal"},
        {read(rm::kFifoData), tlm::TLM_GENERIC_ERROR_RESPONSE, rm::error::kFifoEmpty, "FIFO_DATA when empty"},
    };
    for (const auto& r : rejected) {
      const std::uint64_t n0 = chip_.transfers();
      expect(transact(r.a), r.status, 2 * period, r.what);
      check_(chip_.transfers() == n0 + 1, std::string(r.what) + ": one APB transfer");
      const std::uint32_t error = reg(rm::kError), error_addr = reg(rm::kErrorAddr);
      check_(error == r.flag && error_addr == static_cast<std::uint32_t>(r.a.addr),
             std::string(r.what) + ": ERROR " + std::to_string(error) + ", ERROR_ADDR " +
                 std::to_string(error_addr));
      check_((reg(rm::kIrqStatus) & rm::irq::kError) != 0, std::string(r.what) + ": IRQ_STATUS.ERROR");
      transact(write(rm::kError, rm::error::kMask));
      transact(write(rm::kIrqStatus, rm::irq::kMask));
    }

    // Two initiators at the same instant: served one after the other.
    rival_access_ = read(rm::kVersion);
    t0 = sc_core::sc_time_stamp();
    rival_go_.notify();  // immediate: the rival calls at this very instant
    const Access mine = transact(read(rm::kId));
    if (!rival_finished_) wait(rival_done_);
    check_(mine.data == rm::kIdValue && rival_access_.data == rm::kVersionValue,
           "two initiators: both answered");
    check_(mine.end - t0 == 2 * period && rival_access_.end - t0 == 4 * period,
           "two initiators: the second waits for the first (" + ps(mine.end - t0) + ", " +
               ps(rival_access_.end - t0) + ")");

    // The interrupt: a goal, a settle of 100 cycles; irq at edge t + SETTLE_CYCLES + 1.
    transact(write(rm::kCellAddr, 16));
    transact(write(rm::kCellData, std::uint32_t{cell_kind_code(CellKind::Goal)} << rm::kCellFieldBits));
    transact(write(rm::kIrqEnable, rm::irq::kSettled));
    transact(write(rm::kSettleCycles, 100));
    const Access settle = transact(write(rm::kCtrl, rm::ctrl::kSettle));
    check_(settle.status == tlm::TLM_OK_RESPONSE && !irq.read(), "CTRL.SETTLE accepted, irq low");
    const sc_time edge = settle.end - one_ps;
    wait(200 * period, irq.posedge_event());
    check_(irq.read() && sc_core::sc_time_stamp() == edge + 101 * period,
           "irq rises 101 cycles after the CTRL.SETTLE edge (" + ps(sc_core::sc_time_stamp() - edge) + ")");
    check_(reg(rm::kIrqStatus) == rm::irq::kSettled, "IRQ_STATUS.SETTLED");

    // No direct memory interface, no debug transport: registers have side effects.
    tlm::tlm_generic_payload p;
    unsigned char buf[4] = {};
    p.set_command(tlm::TLM_READ_COMMAND);
    p.set_address(rm::kFifoData);
    p.set_data_ptr(buf);
    p.set_data_length(4);
    p.set_streaming_width(4);
    tlm::tlm_dmi dmi;
    check_(!socket->get_direct_mem_ptr(p, dmi), "no DMI");
    check_(socket->transport_dbg(p) == 0, "no debug transport");

    finished_ = true;
    sc_core::sc_stop();
  }
};

}  // namespace

int run_tlm_platform(const cosim::CosimConfig& cfg) {
  Checker check;
  {
    cosim::TlmChip chip("chip", cfg);
    PlatformInitiator cpu("cpu", chip, check);
    cpu.socket.bind(chip.socket);
    cpu.irq(chip.irq());
    sc_core::sc_start(sc_core::sc_time(1, sc_core::SC_MS));
    check(cpu.finished(), "the initiator ran every check before 1 ms of simulated time");
    std::exception_ptr e = chip.take_error();
    check(!e, "no error inside the chip");
  }
  // One chip per process (checked after the first is destroyed: an exception thrown once
  // SystemC's coroutines have run leaves AddressSanitizer's view of the main stack stale;
  // docs/cosim.md, "Limits").
  try {
    cosim::EmulatedChip second(cfg);
    check(false, "an EmulatedChip after a TlmChip is rejected");
  } catch (const Error& e) {
    check(std::string(e.what()).find("one emulated chip per process") != std::string::npos,
          std::string("an EmulatedChip after a TlmChip: ") + e.what());
  }
  return check.finish();
}

}  // namespace hfgrid::tb
