// Register-level operations on the emulated chip for the co-simulation testbench and benchmark:
// the register sequences a host performs, written against hfgrid::rtl::BusInterface only (plus
// the EmulatedChip's clock for waiting). Each checks its bus status and throws on a failure.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "hfgrid/core/grid.h"
#include "hfgrid/cosim/emulated_chip.h"

namespace hfgrid::tb {

/// Throws hfgrid::Error naming the register when a transfer raised PSLVERR.
std::uint32_t reg_read(rtl::BusInterface& bus, std::uint32_t addr, const char* name);
void reg_write(rtl::BusInterface& bus, std::uint32_t addr, std::uint32_t data, const char* name);

/// CELL_DATA word `word` (cells 8 word .. 8 word + 7) of `grid`, one kind code a nibble.
std::uint32_t cell_word(const Grid& grid, Index word);
/// Writes every CELL_DATA word of `grid` from CELL_ADDR 0 (auto-increment), then CTRL.APPLY.
void program_grid(rtl::BusInterface& bus, const Grid& grid);
/// Writes only the words where `grid` differs from `before`, then CTRL.APPLY.
void program_changes(rtl::BusInterface& bus, const Grid& before, const Grid& grid);

/// Starts a settle of `cycles`, waits for irq (IRQ_ENABLE.SETTLED must be set). Returns the cycle
/// of the CTRL.SETTLE write's completing edge; throws when no interrupt came in cycles + 16.
std::uint64_t settle(cosim::EmulatedChip& chip, std::uint32_t cycles);

/// One burst over the whole array: (node, code) of every FIFO entry in the order read.
struct BurstResult {
  std::vector<std::uint32_t> node, code;
  std::uint64_t cycles = 0;  ///< from the CTRL.BURST write to the last FIFO_DATA read
};
BurstResult burst_readout(cosim::EmulatedChip& chip);

/// One single conversion through ADC_NODE / ADC_DATA.
std::uint32_t single_conversion(rtl::BusInterface& bus, std::uint32_t node);

}  // namespace hfgrid::tb
