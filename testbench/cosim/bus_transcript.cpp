#include "bus_transcript.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>

#include "hfgrid/chip/driver.h"
#include "hfgrid/chip/settle.h"
#include "hfgrid/core/error.h"
#include "hfgrid/rtl/register_map.h"

namespace hfgrid::tb {

namespace rm = rtl::regmap;

namespace {

std::int64_t to_ps(double seconds) { return std::llround(seconds * 1e12); }

std::string describe(const TransferRecord& r) {
  std::ostringstream os;
  os << (r.write ? "write" : "read") << " 0x" << std::hex << r.addr << " data 0x" << r.data << std::dec << " "
     << rtl::to_string(r.status) << ", " << r.wait_states << " wait states, cycle " << r.cycle << ", "
     << r.duration_ps << " ps";
  return os.str();
}

}  // namespace

void RecordingBus::record(bool write, std::uint32_t addr, std::uint32_t data, rtl::BusStatus status) {
  log_.push_back(
      {write, addr, data, status, chip_.last_wait_states(), chip_.cycles(), to_ps(chip_.last_transfer_s())});
}

rtl::BusRead RecordingBus::read(std::uint32_t addr) {
  const rtl::BusRead r = chip_.read(addr);
  record(false, addr, r.data, r.status);
  return r;
}

rtl::BusStatus RecordingBus::write(std::uint32_t addr, std::uint32_t data) {
  const rtl::BusStatus s = chip_.write(addr, data);
  record(true, addr, data, s);
  return s;
}

BusTranscript run_driver_scenario(cosim::EmulatedChip& chip, const Grid& grid) {
  const auto n = static_cast<unsigned>(chip.config().array);
  RecordingBus bus(chip);
  ChipDriver driver(bus, &chip);
  driver.set_gate_dac(255);  // the preset's R_on: the settle bound's datasheet figure
  chip.run_cycles(2000);     // power-up: the all-free array charges to V_high
  driver.program(grid.cells());
  const SettleBound bound = settle_bound(grid.cells(), n, n, ChipAnalogSpec{}, chip.config().adc_bits);
  BusTranscript t;
  t.settle_cycles = driver.settle(settle_cycles_for(bound, 0, 1.0));
  t.period_ps = to_ps(chip.clock_period_s());
  t.codes = driver.read_all();
  const Index cells = grid.size();
  for (Index node : {Index{0}, cells / 2 + n / 2, cells - 1}) driver.convert(node);
  const auto free_cell = std::find(grid.cells().begin() + cells / 3, grid.cells().end(), CellKind::Free);
  if (free_cell != grid.cells().end()) driver.descend(free_cell - grid.cells().begin());
  // Every register as the host reads it (FIFO_DATA and FIFO_PACKED with an empty FIFO: PSLVERR).
  for (const rm::Register& r : rm::kRegisters) bus.read(r.offset);
  // Transfers the chip rejects, each with the chip's record of it.
  const std::uint32_t no_node = n * n;
  const struct {
    bool write;
    std::uint32_t addr, data;
  } rejected[] = {{false, 0x07C, 0},
                  {false, 0x002, 0},
                  {false, 0x1000, 0},
                  {true, rm::kId, 1},
                  {true, rm::kGateDac, 0},
                  {true, rm::kClampDac, 1024},
                  {true, rm::kAdcNode, no_node},
                  {true, rm::kCtrl, rm::ctrl::kSettle | rm::ctrl::kApply}};
  for (const auto& x : rejected) {
    if (x.write)
      bus.write(x.addr, x.data);
    else
      bus.read(x.addr);
    bus.read(rm::kError);
    bus.read(rm::kErrorAddr);
    bus.write(rm::kError, rm::error::kMask);
  }
  t.transfers = bus.transfers();
  return t;
}

void write_transcript(const std::string& path, const BusTranscript& t) {
  std::ofstream out(path);
  out << "period_ps " << t.period_ps << "\nsettle_cycles " << t.settle_cycles << "\ntransfers "
      << t.transfers.size() << "\n";
  for (const TransferRecord& r : t.transfers)
    out << r.write << " " << r.addr << " " << r.data << " " << static_cast<int>(r.status) << " "
        << r.wait_states << " " << r.cycle << " " << r.duration_ps << "\n";
  out << "codes " << t.codes.size() << "\n";
  for (std::uint32_t c : t.codes) out << c << "\n";
  if (!out) throw Error("cannot write " + path);
}

BusTranscript read_transcript(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error("cannot read " + path);
  BusTranscript t;
  std::string word;
  std::size_t count = 0;
  in >> word >> t.period_ps >> word >> t.settle_cycles >> word >> count;
  t.transfers.resize(count);
  for (TransferRecord& r : t.transfers) {
    int status = 0;
    in >> r.write >> r.addr >> r.data >> status >> r.wait_states >> r.cycle >> r.duration_ps;
    r.status = static_cast<rtl::BusStatus>(status);
  }
  in >> word >> count;
  t.codes.resize(count);
  for (std::uint32_t& c : t.codes) in >> c;
  if (!in) throw Error(path + ": not a complete transcript");
  return t;
}

void compare_transcripts(const BusTranscript& apb, const BusTranscript& tlm, Checker& check) {
  check(apb.period_ps == tlm.period_ps && apb.period_ps > 0, "the same PCLK period");
  check(apb.settle_cycles == tlm.settle_cycles, "the same settle");
  check(apb.transfers.size() == tlm.transfers.size(),
        "the same number of transfers: " + std::to_string(apb.transfers.size()) + " over APB, " +
            std::to_string(tlm.transfers.size()) + " over TLM");
  const std::size_t n = std::min(apb.transfers.size(), tlm.transfers.size());
  std::size_t same = 0, waited = 0, rejected = 0;
  unsigned max_waits = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const TransferRecord &a = apb.transfers[i], &b = tlm.transfers[i];
    if (check(a == b, "transfer " + std::to_string(i) + ": APB " + describe(a) + "; TLM " + describe(b)))
      ++same;
    for (const TransferRecord* r : {&a, &b})
      check(r->duration_ps == (2 + static_cast<std::int64_t>(r->wait_states)) * apb.period_ps,
            "transfer " + std::to_string(i) + " lasts (2 + wait states) PCLK periods: " + describe(*r));
    waited += a.wait_states > 0;
    rejected += a.status != rtl::BusStatus::Ok;
    max_waits = std::max(max_waits, a.wait_states);
  }
  check(!apb.codes.empty() && apb.codes == tlm.codes,
        "the same " + std::to_string(apb.codes.size()) + " read-out codes");
  std::cout << n << " transfers (" << same << " identical; " << waited << " with wait states, at most "
            << max_waits << "; " << rejected << " PSLVERR), " << apb.codes.size() << " codes, settle "
            << apb.settle_cycles << " cycles, last transfer at cycle "
            << (n > 0 ? apb.transfers[n - 1].cycle : 0) << "; a transfer without wait states lasts "
            << 2 * apb.period_ps << " ps over both buses\n";
}

}  // namespace hfgrid::tb
