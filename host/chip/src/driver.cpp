#include "hfgrid/chip/driver.h"

#include <algorithm>
#include <cstdio>

#include "hfgrid/rtl/register_map.h"

namespace hfgrid {

namespace rm = rtl::regmap;

namespace {

std::string hex(std::uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%08X", v);
  return buf;
}

unsigned bits(std::uint32_t v, unsigned lsb, unsigned width) {
  return (v & rm::field_mask(lsb, width)) >> lsb;
}

}  // namespace

std::string ChipInfo::to_string() const {
  return "chip " + hex(id) + " v" + std::to_string(version >> 16) + "." + std::to_string(version & 0xFFFF) +
         ": " + std::to_string(width) + "x" + std::to_string(height) + " cells, " + std::to_string(adc_bits) +
         "-bit ADC (" + std::to_string(sample_cycles) + " sample cycles), FIFO " +
         std::to_string(fifo_depth) + ", " + std::to_string(adc_lanes) +
         (adc_lanes == 1 ? " converter" : " converters") + ", gate DAC " + std::to_string(gate_dac_bits) +
         " bits, clamp DAC " + std::to_string(clamp_dac_bits) + " bits";
}

std::string ChipDriver::decode_error(std::uint32_t flags) {
  if (flags == 0) return "none";
  std::string out;
  for (const rm::Field& f : rm::kFields) {
    if (f.offset != rm::kError || f.width != 1) continue;
    if (flags & (1u << f.lsb)) out += (out.empty() ? "" : "|") + std::string(f.name);
  }
  const std::uint32_t unknown = flags & ~rm::error::kMask;
  if (unknown) out += (out.empty() ? "" : "|") + std::string("unknown ") + hex(unknown);
  return out;
}

std::string ChipDriver::register_name(std::uint32_t offset) {
  if (const rm::Register* r = rm::find_register(offset)) return r->name;
  char buf[32];
  std::snprintf(buf, sizeof buf, "0x%03X (unmapped)", offset);
  return buf;
}

ChipDriver::ChipDriver(rtl::BusInterface& bus, ChipIrq* irq, ChipDriverParams params)
    : bus_(bus), irq_(irq), params_(params) {
  info_.id = rd(rm::kId);
  if (info_.id != rm::kIdValue)
    throw ChipBusError("chip: ID reads " + hex(info_.id) + ", expected " + hex(rm::kIdValue) +
                           " (\"HFGR\"): not a harmonic-function chip, or the bus is not connected",
                       0, 0);
  info_.version = rd(rm::kVersion);
  if ((info_.version >> 16) != (rm::kVersionValue >> 16))
    throw ChipBusError("chip: register-map version " + hex(info_.version) + ", this driver speaks major " +
                           std::to_string(rm::kVersionValue >> 16),
                       0, 0);
  const std::uint32_t arr = rd(rm::kCapsArray), adc = rd(rm::kCapsAdc), feat = rd(rm::kCapsFeatures);
  info_.width = bits(arr, rm::caps::kWidthLsb, rm::caps::kWidthBits);
  info_.height = bits(arr, rm::caps::kHeightLsb, rm::caps::kHeightBits);
  info_.adc_bits = bits(adc, rm::caps::kAdcBitsLsb, 8);
  info_.sample_cycles = bits(adc, rm::caps::kSampleCyclesLsb, 8);
  info_.fifo_depth = bits(adc, rm::caps::kFifoDepthLsb, 8);
  info_.cells_per_word = bits(adc, rm::caps::kCellsPerWordLsb, 8);
  info_.dims = bits(feat, rm::caps::kDimsLsb, 8);
  info_.neumann = feat & rm::caps::kFeatNeumann;
  info_.burst = feat & rm::caps::kFeatBurst;
  info_.descent = feat & rm::caps::kFeatDescent;
  info_.fixed_ring = feat & rm::caps::kFeatFixedRing;
  info_.shadow = feat & rm::caps::kFeatShadow;
  info_.readout = (info_.version & 0xFFFFu) >= 1 && (feat & rm::caps::kFeatReadout) != 0;
  if (info_.readout) {
    const std::uint32_t ro = rd(rm::kCapsReadout);
    info_.adc_lanes = bits(ro, rm::caps::kLanesLsb, rm::caps::kLanesBits);
    info_.fifo_depth = bits(ro, rm::caps::kReadoutDepthLsb, rm::caps::kReadoutDepthBits);
  }
  info_.gate_dac_bits = bits(feat, rm::caps::kGateDacBitsLsb, 8);
  info_.clamp_dac_bits = bits(feat, rm::caps::kClampDacBitsLsb, 8);
  const bool sane = info_.dims == 2 && info_.width >= 2 && info_.height >= 2 &&
                    info_.cells() <= Index{rm::kMaxCells} && info_.cells_per_word == rm::kCellsPerWord &&
                    info_.cells() % rm::kCellsPerWord == 0 && info_.adc_bits >= rm::kMinAdcBits &&
                    info_.adc_bits <= rm::kMaxAdcBits && info_.fifo_depth > 0 && info_.burst &&
                    rm::adc_lanes_valid(info_.width, info_.adc_lanes) && info_.descent && info_.fixed_ring &&
                    info_.shadow;
  if (!sane)
    throw ChipBusError("chip: unsupported capabilities (CAPS_ARRAY " + hex(arr) + ", CAPS_ADC " + hex(adc) +
                           ", CAPS_FEATURES " + hex(feat) +
                           "): the driver needs a 2-D array, 8 cells a word, burst, descent, the fixed ring "
                           "and the shadow cell memory",
                       0, 0);
  // a sticky error from an earlier user of the chip is not ours
  const std::uint32_t stale = rd(rm::kError);
  if (stale != 0) wr(rm::kError, stale);
  wr(rm::kIrqStatus, rm::irq::kMask);
  (void)read_cells();  // the shadow: program() then writes only the words that differ
}

std::uint32_t ChipDriver::rd(std::uint32_t addr) {
  ++transfers_;
  const rtl::BusRead r = bus_.read(addr);
  if (!r) fail(addr, false, 0);
  return r.data;
}

void ChipDriver::wr(std::uint32_t addr, std::uint32_t data) {
  ++transfers_;
  if (bus_.write(addr, data) != rtl::BusStatus::Ok) fail(addr, true, data);
}

void ChipDriver::fail(std::uint32_t addr, bool write, std::uint32_t data) {
  // ERROR and ERROR_ADDR reads never raise PSLVERR (docs/chip.md); if they do, say so plainly
  const rtl::BusRead e = bus_.read(rm::kError), ea = bus_.read(rm::kErrorAddr);
  transfers_ += 2;
  const std::uint32_t flags = e ? e.data : 0, eaddr = ea ? ea.data : 0;
  if (e && flags != 0) {
    (void)bus_.write(rm::kError, flags);  // W1C: the chip answers normally afterwards
    (void)bus_.write(rm::kIrqStatus, rm::irq::kError);
    transfers_ += 2;
  }
  std::string what = "chip: PSLVERR on " + std::string(write ? "write " + hex(data) + " to " : "read of ") +
                     register_name(addr) + ": ERROR = " + (e ? decode_error(flags) : "unreadable") +
                     ", ERROR_ADDR = " + (ea ? register_name(eaddr) : "unreadable");
  throw ChipBusError(what, flags, eaddr);
}

void ChipDriver::check_node(Index node, const char* what) const {
  if (node < 0 || node >= info_.cells())
    throw InputError(std::string(what) + ": node " + std::to_string(node) + " outside the chip's " +
                     std::to_string(info_.width) + "x" + std::to_string(info_.height) + " array");
}

void ChipDriver::clear() {
  wr(rm::kCtrl, rm::ctrl::kClear);
  shadow_.assign(static_cast<std::size_t>(info_.cells()), CellKind::Free);
}

std::size_t ChipDriver::program(const std::vector<CellKind>& cells) {
  if (static_cast<Index>(cells.size()) != info_.cells())
    throw InputError("chip program: " + std::to_string(cells.size()) + " cells given, the array has " +
                     std::to_string(info_.cells()));
  const std::size_t per = rm::kCellsPerWord;
  auto word_of = [&](std::size_t w) {
    std::uint32_t word = 0;
    for (unsigned i = 0; i < per; ++i)
      word |= std::uint32_t{cell_kind_code(cells[w * per + i])} << (rm::kCellFieldBits * i);
    return word;
  };
  const bool known = shadow_.size() == cells.size();
  std::vector<CellKind> before = std::move(shadow_);
  shadow_.clear();  // unknown while the words go out (a PSLVERR leaves part of them written)
  std::vector<std::size_t> written;
  std::size_t next = static_cast<std::size_t>(-1);  // the word CELL_ADDR points at
  for (std::size_t w = 0; w < cells.size() / per; ++w) {
    if (known && std::equal(cells.begin() + static_cast<std::ptrdiff_t>(w * per),
                            cells.begin() + static_cast<std::ptrdiff_t>((w + 1) * per),
                            before.begin() + static_cast<std::ptrdiff_t>(w * per)))
      continue;
    if (next != w) wr(rm::kCellAddr, static_cast<std::uint32_t>(w * per));
    wr(rm::kCellData, word_of(w));
    if (params_.apply_every_word) apply();
    written.push_back(w);
    next = w + 1;
  }
  if (params_.verify_cells) {
    next = static_cast<std::size_t>(-1);
    for (std::size_t w : written) {
      if (next != w) wr(rm::kCellAddr, static_cast<std::uint32_t>(w * per));
      const std::uint32_t back = rd(rm::kCellData);
      next = w + 1;
      if (back != word_of(w))
        throw ChipBusError("chip: CELL_DATA word " + std::to_string(w) + " (cells " +
                               std::to_string(w * per) + "..) reads back as " + hex(back) + ", programmed " +
                               hex(word_of(w)),
                           0, 0);
    }
  }
  // One reconfiguration of the array for the whole map, after the read-back: a word that did not
  // arrive as written never reaches the array.
  apply();
  shadow_ = cells;
  return written.size();
}

std::vector<CellKind> ChipDriver::read_cells() {
  std::vector<CellKind> out(static_cast<std::size_t>(info_.cells()));
  wr(rm::kCellAddr, 0);
  for (std::size_t w = 0; w < out.size(); w += rm::kCellsPerWord) {
    const std::uint32_t word = rd(rm::kCellData);
    for (unsigned i = 0; i < rm::kCellsPerWord; ++i) {
      const auto code = static_cast<std::uint8_t>((word >> (rm::kCellFieldBits * i)) & 0x7u);
      const auto kind = cell_kind_from_code(code);
      if (!kind)
        throw ChipBusError(
            "chip: cell " + std::to_string(w + i) + " holds the invalid kind code " + std::to_string(code), 0,
            0);
      out[w + i] = *kind;
    }
  }
  shadow_ = out;
  return out;
}

void ChipDriver::apply() { wr(rm::kCtrl, rm::ctrl::kApply); }

void ChipDriver::set_gate_dac(std::uint32_t code) { wr(rm::kGateDac, code); }
void ChipDriver::set_clamp_dac(std::uint32_t code) { wr(rm::kClampDac, code); }
void ChipDriver::set_settle_cycles(std::uint32_t cycles) { wr(rm::kSettleCycles, cycles); }
std::uint32_t ChipDriver::settle_cycles() { return rd(rm::kSettleCycles); }

void ChipDriver::wait_settled(std::uint32_t cycles) {
  // SETTLED and irq rise at edge t + SETTLE_CYCLES + 1 (docs/chip.md, Timing)
  const std::uint64_t budget = std::uint64_t{cycles} + 1 + params_.irq_slack_cycles;
  if (irq_ != nullptr) {
    if (!irq_->wait(budget))
      throw ChipBusError("chip: no interrupt within " + std::to_string(budget) + " cycles of CTRL.SETTLE (" +
                             std::to_string(cycles) + " settle cycles programmed)",
                         0, 0);
  }
  // without an irq line: poll STATUS; each read is one 2-cycle transfer
  const std::uint64_t polls = params_.poll_limit ? params_.poll_limit : budget / 2 + 16;
  std::uint32_t st = rd(rm::kStatus);
  for (std::uint64_t i = 0; (st & rm::status::kSettled) == 0; ++i) {
    if (i >= polls)
      throw ChipBusError(
          "chip: STATUS.SETTLED not set after " + std::to_string(polls) + " polls (STATUS " + hex(st) + ")",
          0, 0);
    st = rd(rm::kStatus);
  }
  const std::uint32_t flags = rd(rm::kIrqStatus);
  if ((flags & rm::irq::kSettled) == 0)
    throw ChipBusError("chip: STATUS.SETTLED without IRQ_STATUS.SETTLED (IRQ_STATUS " + hex(flags) + ")", 0,
                       0);
  wr(rm::kIrqStatus, rm::irq::kSettled);
}

std::uint64_t ChipDriver::settle(std::uint64_t cycles) {
  if (cycles == 0) throw InputError("settle: 0 cycles (SETTLE_CYCLES must be at least 1)");
  const std::uint64_t max_chunk = (std::uint64_t{1} << rm::kSettleCycleBits) - 1;
  wr(rm::kIrqEnable, rm::irq::kSettled);
  std::uint64_t left = cycles;
  while (left > 0) {
    const auto chunk = static_cast<std::uint32_t>(std::min(left, max_chunk));
    wr(rm::kSettleCycles, chunk);
    wr(rm::kIrqStatus, rm::irq::kMask);
    wr(rm::kCtrl, rm::ctrl::kSettle);
    wait_settled(chunk);
    left -= chunk;
  }
  wr(rm::kIrqEnable, 0);
  return cycles;
}

std::uint32_t ChipDriver::convert(Index node) {
  check_node(node, "convert");
  wr(rm::kAdcNode, static_cast<std::uint32_t>(node));
  const std::uint32_t d = rd(rm::kAdcData);  // waits (PREADY low) while the conversion runs
  if ((d & rm::adc_data::kValid) == 0)
    throw ChipBusError("chip: ADC_DATA not valid after a conversion of node " + std::to_string(node), 0, 0);
  return bits(d, rm::adc_data::kCodeLsb, rm::adc_data::kCodeBits);
}

std::vector<std::uint32_t> ChipDriver::burst(unsigned x0, unsigned y0, unsigned x1, unsigned y1) {
  if (x0 > x1 || y0 > y1 || x1 >= info_.width || y1 >= info_.height)
    throw InputError("burst: rectangle (" + std::to_string(x0) + "," + std::to_string(y0) + ")..(" +
                     std::to_string(x1) + "," + std::to_string(y1) + ") is not inside the " +
                     std::to_string(info_.width) + "x" + std::to_string(info_.height) + " array");
  wr(rm::kBurstOrigin, (x0 << rm::rect::kXLsb) | (y0 << rm::rect::kYLsb));
  wr(rm::kBurstEnd, (x1 << rm::rect::kXLsb) | (y1 << rm::rect::kYLsb));
  wr(rm::kCtrl, rm::ctrl::kBurst);
  const std::size_t n = std::size_t{x1 - x0 + 1} * (y1 - y0 + 1);
  std::vector<std::uint32_t> codes;
  codes.reserve(n);
  if (info_.readout && params_.packed_readout) {
    namespace fp = rm::fifo_packed;
    while (codes.size() < n) {
      const std::uint32_t w = rd(rm::kFifoPacked);  // waits while the burst fills the FIFO
      const bool second = codes.size() + 1 < n;     // every word holds two codes but the odd last
      if ((w & fp::kValid0) == 0 || ((w & fp::kValid1) != 0) != second)
        throw ChipBusError("chip: FIFO_PACKED word " + hex(w) + " after " + std::to_string(codes.size()) +
                               " of " + std::to_string(n) + " codes: expected " + (second ? "two" : "one"),
                           0, 0);
      codes.push_back(bits(w, fp::kCode0Lsb, fp::kCodeBits));
      if (second) codes.push_back(bits(w, fp::kCode1Lsb, fp::kCodeBits));
    }
    return codes;
  }
  for (unsigned y = y0; y <= y1; ++y)
    for (unsigned x = x0; x <= x1; ++x) {
      const std::uint32_t e = rd(rm::kFifoData);  // waits while the burst fills the FIFO
      const std::uint32_t node = e >> rm::fifo_data::kNodeLsb, expect = x + info_.width * y;
      if (node != expect)
        throw ChipBusError("chip: FIFO entry for node " + std::to_string(node) + ", expected node " +
                               std::to_string(expect) + " (raster order)",
                           0, 0);
      codes.push_back(bits(e, rm::fifo_data::kCodeLsb, 16));
    }
  return codes;
}

DescentStep ChipDriver::descend(Index node) {
  check_node(node, "descend");
  wr(rm::kDescNode, static_cast<std::uint32_t>(node));
  const std::uint32_t r = rd(rm::kDescResult);  // waits while the step runs
  const std::uint32_t c = rd(rm::kDescCodes);
  if ((r & rm::desc::kValid) == 0)
    throw ChipBusError("chip: DESC_RESULT not valid after a step from node " + std::to_string(node), 0, 0);
  DescentStep s;
  s.next = bits(r, rm::desc::kNextLsb, rm::desc::kNextBits);
  s.dir = bits(r, rm::desc::kDirLsb, rm::desc::kDirBits);
  s.lower = r & rm::desc::kLower;
  s.none = r & rm::desc::kNone;
  s.at_goal = r & rm::desc::kAtGoal;
  s.centre_code = bits(c, rm::desc::kCentreCodeLsb, 16);
  s.best_code = bits(c, rm::desc::kBestCodeLsb, 16);
  return s;
}

}  // namespace hfgrid
