// The host driver of the harmonic-function chip (docs/chip.md, docs/chip-driver.md).
//
// It reaches the chip only through rtl::BusInterface (32-bit register reads and writes) and
// names every offset and field from rtl/register_map.h: silicon behind a bus bridge and the
// emulated chip of emulator/cosim are two transports of the same driver. No SystemC here.
//
// Every transfer's status is checked: a PSLVERR makes the driver read ERROR and ERROR_ADDR,
// clear ERROR (W1C) and throw ChipBusError with the decoded causes and the register names.
//
// Waiting for the settled interrupt: the transport may offer an rtl::ChipIrq (the chip's irq line
// with a bounded wait; EmulatedChip is one); without one the driver polls STATUS, each poll a
// register read (on the emulated chip every read advances the simulation by its APB cycles).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "hfgrid/core/error.h"
#include "hfgrid/core/grid.h"
#include "hfgrid/rtl/bus_interface.h"

namespace hfgrid {

/// A transfer the chip rejected (PSLVERR), a chip that is not this chip, or a chip that does not
/// answer as the register map says (a wrong node in the FIFO, a settle that never completes).
class ChipBusError : public Error {
 public:
  ChipBusError(const std::string& what, std::uint32_t error_flags, std::uint32_t error_addr)
      : Error(what), error_flags_(error_flags), error_addr_(error_addr) {}
  std::uint32_t error_flags() const { return error_flags_; }  ///< ERROR register (0 if no PSLVERR)
  std::uint32_t error_addr() const { return error_addr_; }    ///< ERROR_ADDR register
 private:
  std::uint32_t error_flags_ = 0, error_addr_ = 0;
};

using rtl::ChipIrq;

/// What the chip says about itself (ID, VERSION, CAPS_*).
struct ChipInfo {
  std::uint32_t id = 0, version = 0;
  unsigned width = 0, height = 0;  ///< array size, cells
  unsigned adc_bits = 0, sample_cycles = 0, fifo_depth = 0, cells_per_word = 0;
  unsigned dims = 0, gate_dac_bits = 0, clamp_dac_bits = 0;
  unsigned adc_lanes = 1;  ///< SAR converters working in parallel (CAPS_READOUT; 1 without it)
  bool neumann = false, burst = false, descent = false, fixed_ring = false, shadow = false;
  bool readout = false;  ///< CAPS_READOUT and FIFO_PACKED exist

  Index cells() const { return Index{width} * height; }
  std::uint32_t top_code() const { return (1u << adc_bits) - 1u; }
  /// Clock cycles of one conversion: sample phase + one per bit + the result cycle (docs/chip.md, Timing).
  unsigned conversion_cycles() const { return sample_cycles + adc_bits + 1; }
  std::string to_string() const;
};

/// One step of the chip's descent unit (DESC_RESULT, DESC_CODES).
struct DescentStep {
  Index next = 0;  ///< chosen neighbour (the centre when none)
  unsigned dir = 0;
  bool lower = false, none = false, at_goal = false;
  std::uint32_t centre_code = 0, best_code = 0;
};

struct ChipDriverParams {
  bool verify_cells = true;  ///< read the written words back after programming them
  /// CTRL.APPLY after every CELL_DATA word rather than once per program(): the array then passes
  /// through every half-written map, as a chip without a shadow memory would (version 1 of the
  /// register map). For comparisons and benchmarks only: the settled result is the same, the
  /// analog array reconfigures once a word.
  bool apply_every_word = false;
  /// Burst results through FIFO_PACKED (two codes a bus read) when the chip has it; false reads
  /// FIFO_DATA (one code and its node a read, every node checked).
  bool packed_readout = true;
  std::uint64_t poll_limit = 0;         ///< STATUS polls before a wait gives up (0: from the settle length)
  std::uint64_t irq_slack_cycles = 64;  ///< beyond SETTLE_CYCLES + 1 before a missing irq is an error
};

class ChipDriver {
 public:
  /// Identifies the chip (ChipBusError when ID or the VERSION major differ, or a 2-D array with
  /// burst and descent units is not reported) and clears any sticky error. `irq` may be null.
  explicit ChipDriver(rtl::BusInterface& bus, ChipIrq* irq = nullptr, ChipDriverParams params = {});

  const ChipInfo& info() const { return info_; }

  /// CTRL.CLEAR: every cell free.
  void clear();
  /// Programs `cells` (W*H kinds of the array, x fastest): CELL_ADDR, then one CELL_DATA word per
  /// 8 cells (auto-increment) into the chip's shadow cell memory, the words read back when
  /// verify_cells is set, then one CTRL.APPLY, after which the array holds the map (one
  /// reconfiguration; docs/chip.md, "Programming model"; a failed read-back throws before the
  /// array changes). The driver keeps a copy of the cell memory it wrote (or read, or cleared) and
  /// writes only the words that differ, so a goal move costs two words, not W*H/8. Returns the
  /// number of words written.
  std::size_t program(const std::vector<CellKind>& cells);
  /// CTRL.APPLY: the array takes the shadow cell memory (a no-op when nothing is pending).
  void apply();
  /// Forgets the shadow: the next program() writes every word.
  void invalidate_shadow() { shadow_.clear(); }
  /// The cell memory, read through CELL_DATA.
  std::vector<CellKind> read_cells();

  void set_gate_dac(std::uint32_t code);
  void set_clamp_dac(std::uint32_t code);
  void set_settle_cycles(std::uint32_t cycles);
  std::uint32_t settle_cycles();

  /// Settles for `cycles` clock cycles and waits for the SETTLED interrupt. Lengths above the
  /// 24-bit SETTLE_CYCLES range are run as several back-to-back settles (the array keeps
  /// settling; the counter only measures). Returns the cycles actually programmed (sum).
  std::uint64_t settle(std::uint64_t cycles);

  /// One single conversion (ADC_NODE, ADC_DATA).
  std::uint32_t convert(Index node);
  /// Burst over the inclusive rectangle (x0, y0)..(x1, y1), raster order (x fastest). Through
  /// FIFO_PACKED when the chip has it and packed_readout is set (the count of codes and their
  /// VALID flags are checked), else through FIFO_DATA (every entry's node field is checked
  /// against the expected node).
  std::vector<std::uint32_t> burst(unsigned x0, unsigned y0, unsigned x1, unsigned y1);
  /// The whole array by burst.
  std::vector<std::uint32_t> read_all() { return burst(0, 0, info_.width - 1, info_.height - 1); }
  /// One descent step from `node` (DESC_NODE, DESC_RESULT, DESC_CODES).
  DescentStep descend(Index node);

  /// Register transfers run so far (each a 2-cycle APB transfer plus wait states).
  std::uint64_t transfers() const { return transfers_; }

  /// "CODE|RANGE" for an ERROR register value ("none" for 0).
  static std::string decode_error(std::uint32_t flags);
  /// The register name of a byte offset ("0x0XX (unmapped)" if none).
  static std::string register_name(std::uint32_t offset);

 private:
  std::uint32_t rd(std::uint32_t addr);
  void wr(std::uint32_t addr, std::uint32_t data);
  [[noreturn]] void fail(std::uint32_t addr, bool write, std::uint32_t data);
  void check_node(Index node, const char* what) const;
  void wait_settled(std::uint32_t cycles);

  rtl::BusInterface& bus_;
  ChipIrq* irq_ = nullptr;
  ChipDriverParams params_;
  ChipInfo info_;
  std::uint64_t transfers_ = 0;
  std::vector<CellKind> shadow_;  ///< the chip's cell memory as last written/read; empty: unknown
};

}  // namespace hfgrid
