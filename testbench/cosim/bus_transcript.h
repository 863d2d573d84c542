// One host-driver scenario on the emulated chip, recorded transfer by transfer, so that runs over
// the two host buses (CosimConfig::host_bus: the APB transport, or a TLM-2.0 initiator into the
// chip's target socket) can be compared in full: every register access's address, data, status,
// wait states, completion cycle and duration, and every read-out code. SystemC elaborates one
// design per process, so each run is its own process and writes its transcript to a file.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "checker.h"
#include "hfgrid/core/grid.h"
#include "hfgrid/cosim/emulated_chip.h"
#include "hfgrid/rtl/bus_interface.h"

namespace hfgrid::tb {

/// One register access as the host saw it.
struct TransferRecord {
  bool write = false;
  std::uint32_t addr = 0;
  std::uint32_t data = 0;  ///< written, or read (whatever the bus returned, also with PSLVERR)
  rtl::BusStatus status = rtl::BusStatus::Ok;
  unsigned wait_states = 0;
  std::uint64_t cycle = 0;       ///< EmulatedChip::cycles() when the access returned
  std::int64_t duration_ps = 0;  ///< EmulatedChip::last_transfer_s(), picoseconds
  bool operator==(const TransferRecord&) const = default;
};

struct BusTranscript {
  std::int64_t period_ps = 0;       ///< PCLK
  std::uint64_t settle_cycles = 0;  ///< the driver's settle (the host's settle bound)
  std::vector<TransferRecord> transfers;
  std::vector<std::uint32_t> codes;  ///< the driver's read-out of the whole array (raster order)
};

/// A BusInterface that forwards to the chip's host bus and records every access.
class RecordingBus : public rtl::BusInterface {
 public:
  explicit RecordingBus(cosim::EmulatedChip& chip) : chip_(chip) {}
  rtl::BusRead read(std::uint32_t addr) override;
  rtl::BusStatus write(std::uint32_t addr, std::uint32_t data) override;
  const std::vector<TransferRecord>& transfers() const { return log_; }

 private:
  cosim::EmulatedChip& chip_;
  std::vector<TransferRecord> log_;
  void record(bool write, std::uint32_t addr, std::uint32_t data, rtl::BusStatus status);
};

/// The scenario, through the host driver (hfgrid::ChipDriver) unchanged: identify the chip, GATE_DAC
/// 255, power-up, program `grid` (read back), settle for the host's settle bound, read every node
/// out (burst), single conversions and a descent step (wait states); then every register of the
/// map in table order, and transfers the chip rejects (unmapped, unaligned, read-only, bad values),
/// each followed by ERROR and ERROR_ADDR.
BusTranscript run_driver_scenario(cosim::EmulatedChip& chip, const Grid& grid);

void write_transcript(const std::string& path, const BusTranscript& t);
BusTranscript read_transcript(const std::string& path);

/// Every transfer and code of `tlm` equal to `apb`'s, and every transfer's duration
/// (2 + wait states) PCLK periods in both. Prints a summary.
void compare_transcripts(const BusTranscript& apb, const BusTranscript& tlm, Checker& check);

}  // namespace hfgrid::tb
