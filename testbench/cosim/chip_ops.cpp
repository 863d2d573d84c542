#include "chip_ops.h"

#include <sstream>

#include "hfgrid/core/error.h"
#include "hfgrid/rtl/register_map.h"

namespace hfgrid::tb {

namespace rm = rtl::regmap;

namespace {
std::string hex(std::uint32_t v) {
  std::ostringstream os;
  os << "0x" << std::hex << v;
  return os.str();
}
}  // namespace

std::uint32_t reg_read(rtl::BusInterface& bus, std::uint32_t addr, const char* name) {
  const rtl::BusRead r = bus.read(addr);
  if (!r) throw Error(std::string("read of ") + name + " (" + hex(addr) + ") raised PSLVERR");
  return r.data;
}

void reg_write(rtl::BusInterface& bus, std::uint32_t addr, std::uint32_t data, const char* name) {
  if (bus.write(addr, data) != rtl::BusStatus::Ok)
    throw Error(std::string("write of ") + hex(data) + " to " + name + " (" + hex(addr) + ") raised PSLVERR");
}

std::uint32_t cell_word(const Grid& grid, Index word) {
  std::uint32_t w = 0;
  for (unsigned i = 0; i < rm::kCellsPerWord; ++i)
    w |= static_cast<std::uint32_t>(cell_kind_code(grid[word * rm::kCellsPerWord + i]))
         << (rm::kCellFieldBits * i);
  return w;
}

void program_grid(rtl::BusInterface& bus, const Grid& grid) {
  reg_write(bus, rm::kCellAddr, 0, "CELL_ADDR");
  for (Index word = 0; word < grid.size() / rm::kCellsPerWord; ++word)
    reg_write(bus, rm::kCellData, cell_word(grid, word), "CELL_DATA");
  reg_write(bus, rm::kCtrl, rm::ctrl::kApply, "CTRL");
}

void program_changes(rtl::BusInterface& bus, const Grid& before, const Grid& grid) {
  for (Index word = 0; word < grid.size() / rm::kCellsPerWord; ++word) {
    const std::uint32_t w = cell_word(grid, word);
    if (w == cell_word(before, word)) continue;
    reg_write(bus, rm::kCellAddr, static_cast<std::uint32_t>(word * rm::kCellsPerWord), "CELL_ADDR");
    reg_write(bus, rm::kCellData, w, "CELL_DATA");
  }
  reg_write(bus, rm::kCtrl, rm::ctrl::kApply, "CTRL");
}

std::uint64_t settle(cosim::EmulatedChip& chip, std::uint32_t cycles) {
  reg_write(chip, rm::kSettleCycles, cycles, "SETTLE_CYCLES");
  reg_write(chip, rm::kIrqStatus, rm::irq::kSettled, "IRQ_STATUS");
  reg_write(chip, rm::kCtrl, rm::ctrl::kSettle, "CTRL");
  const std::uint64_t start = chip.cycles();
  if (!chip.wait_irq(cycles + 16))
    throw Error("no settled interrupt within " + std::to_string(cycles + 16) + " cycles of CTRL.SETTLE");
  return start;
}

BurstResult burst_readout(cosim::EmulatedChip& chip) {
  const std::uint32_t caps = reg_read(chip, rm::kCapsArray, "CAPS_ARRAY");
  const std::uint32_t w = caps & 0xFFFF, h = caps >> 16;
  reg_write(chip, rm::kBurstOrigin, 0, "BURST_ORIGIN");
  reg_write(chip, rm::kBurstEnd, (w - 1) | (h - 1) << 16, "BURST_END");
  const std::uint64_t c0 = chip.cycles();
  reg_write(chip, rm::kCtrl, rm::ctrl::kBurst, "CTRL");
  BurstResult r;
  r.node.reserve(w * h), r.code.reserve(w * h);
  for (std::uint32_t i = 0; i < w * h; ++i) {
    const std::uint32_t e = reg_read(chip, rm::kFifoData, "FIFO_DATA");
    r.node.push_back(e >> 16);
    r.code.push_back(e & 0xFFFF);
  }
  r.cycles = chip.cycles() - c0;
  return r;
}

std::uint32_t single_conversion(rtl::BusInterface& bus, std::uint32_t node) {
  reg_write(bus, rm::kAdcNode, node, "ADC_NODE");
  return reg_read(bus, rm::kAdcData, "ADC_DATA") & 0xFFFF;
}

}  // namespace hfgrid::tb
