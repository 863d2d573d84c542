// libFuzzer target: random APB transfer sequences against the rtl chip (rtl/include/hfgrid/rtl/
// chip.h, Chip16x16Adc8), checked cycle by cycle against a reference model of the register map.
//
// The input is decoded into at most kMaxOps operations: transfers (reads and writes of mapped,
// unaligned and unmapped addresses, with data fitted to the register's fields or not), idle
// cycles, wait states (and transfers abandoned in them), protocol violations (a setup phase
// with PSEL dropped before the access phase, PENABLE without PSEL, an access phase with no setup
// phase, address or direction changed between setup and access), comparator levels for the SAR
// logic, and PRESETn asserted mid-sequence. Each input starts from a reset (PRESETn low for
// kResetCycles), and ends with the chip read back: ID first, then every register, then the whole
// cell memory. SystemC elaborates one design per process, so the design is built once and reset
// between inputs.
//
// The pins are driven from here between sc_start() calls, one clock cycle per call; a method
// samples PREADY, PSLVERR, PRDATA and irq at each rising edge, as a master does. A tracker
// follows the APB phases from the pins alone (IHI 0024B §2: a transfer is a setup cycle, PSEL
// and not PENABLE, then access cycles, PSEL and PENABLE, until PREADY) and hands each completed
// transfer to the model. What the model knows comes from the table: which offsets exist, each
// register's access type, reset value and fields; from cell_codes.h the valid cell codes; and,
// for the behaviour the table cannot hold, each register's role (kRoles below, checked at
// compile time to cover the table exactly, with an access type that matches). The checks:
// - the slave (apb_slave.h): PSLVERR and PRDATA are 0 outside the completing cycle; an access
//   cycle that follows no setup completes at once (PREADY) with no effect; a wait lasts at most
//   kMaxWaitCycles (docs/chip.md bounds every wait by a conversion or a descent step);
// - PSLVERR (docs/chip.md): an unmapped or unaligned address, a write to an RO register, a
//   write with bits outside the register's fields, a DAC code or settle time of 0, a burst
//   corner outside the array, CTRL.BURST with the corners inverted, a CELL_DATA access past the
//   array, an invalid cell code, CTRL.SETTLE with no goal cell, and a node or CELL_ADDR value
//   outside the array are refused; a read is refused only at FIFO_DATA; writes the doc allows while busy
//   (CELL_ADDR in range, CELL_DATA inside the array with valid codes, ERROR, IRQ_ENABLE,
//   IRQ_STATUS within their fields, CTRL = 0) complete;
// - a refused transfer changes nothing but ERROR (its flag, where the model can name the first
//   cause: ADDR, READ_ONLY, FIFO_EMPTY, or the CODE / RANGE of a register the doc allows while
//   busy), ERROR_ADDR (its PADDR) and IRQ_STATUS.ERROR;
// - reads: constants and reset values as the table gives them (a reset value the table only
//   describes, reset_note, is learned once per process and must stay the same), RW storage
//   reads back the last accepted write, CELL_DATA reads back the model's copy of the shadow cell
//   memory (cleared by CTRL.CLEAR), CELL_ADDR advances by kCellsPerWord per accepted CELL_DATA
//   access, ERROR and IRQ_STATUS hold every flag raised and not cleared (W1C), ERROR_ADDR is the
//   last refused PADDR, WO reads 0, no read sets a bit outside the register's fields, ADC codes
//   fit the CAPS_ADC resolution and FIFO nodes the array, STATUS is consistent (BUSY is the OR of
//   its four causes, FIFO_EMPTY / FIFO_FULL / FIFO_LEVEL agree, ERROR is ERROR != 0,
//   GOAL_PRESENT is a goal cell in the shadow memory, PENDING a CELL_DATA write since the last
//   accepted CTRL.APPLY, CTRL.SETTLE or CTRL.CLEAR);
// - irq is low while IRQ_ENABLE is 0 and high while an enabled flag is known to be set;
// - after every input the chip still answers: ID reads back its constant.
//
// ASan and SystemC: the coroutines of SC_CTHREADs switch stacks, which AddressSanitizer does not
// follow (google/sanitizers#189, the reason the sanitizer build skips one test); see
// docs/fuzzing.md for the sanitizers this target is built with.
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <systemc>
#include <vector>

#include "fuzz_util.h"
#include "hfgrid/rtl/chip.h"
#include "hfgrid/rtl/chip_pins.h"

namespace {

namespace rm = hfgrid::rtl::regmap;
using Chip = hfgrid::rtl::Chip16x16Adc8;
using hfgrid::rtl::Word;

constexpr unsigned kMaxOps = 4096;         ///< operations decoded from one input
constexpr unsigned kMaxCycles = 1u << 17;  ///< clock cycles one input may drive (bounded time)
constexpr unsigned kMaxWaitCycles = 1024;  ///< a longer wait state is a hang
constexpr unsigned kResetCycles = 3;       ///< PRESETn low at the start of each input

// ---- what the table cannot say: each register's role ----

enum class Role : std::uint8_t {
  Constant,    ///< RO, never changes (identification and capabilities)
  Status,      ///< RO, follows the chip's state (STATUS)
  ErrorFlags,  ///< W1C, sticky flags raised by refused transfers (ERROR)
  ErrorAddr,   ///< RO, PADDR of the last refused transfer
  IrqFlags,    ///< W1C, sticky flags raised by events and refused transfers (IRQ_STATUS)
  Storage,     ///< RW, reads back the last accepted write
  Pointer,     ///< RW, the cell pointer: CELL_DATA accesses advance it
  CellWindow,  ///< RW, kCellsPerWord cells of the cell memory at the pointer
  Command,     ///< WO, starts an operation
  StartNode,   ///< RW, a node: a write starts an operation, a read returns the node
  Result,      ///< RO, the result of an operation (may wait while it runs)
  Fifo,        ///< RO, a read pops (and is refused when empty)
};

struct RoleEntry {
  std::uint32_t offset;
  Role role;
  /// docs/chip.md, "Allowed while busy": a write that is never refused for BUSY.
  bool allowed_while_busy;
  /// The register whose kFields entries give this one's bits: itself, or (IRQ_ENABLE, "bits as
  /// IRQ_STATUS") another.
  std::uint32_t fields_of;
  /// What a written value must be beyond fitting the fields (docs/chip.md, "PSLVERR", CODE and RANGE).
  enum class Value : std::uint8_t {
    Any,
    NonZero,  ///< a DAC code or settle time: 0 is invalid
    Corner,   ///< a rectangle corner: x < W and y < H (rect:: fields)
  } value;
};

using V = RoleEntry::Value;
constexpr RoleEntry kRoles[] = {
    {rm::kId, Role::Constant, false, rm::kId, V::Any},
    {rm::kVersion, Role::Constant, false, rm::kVersion, V::Any},
    {rm::kCapsArray, Role::Constant, false, rm::kCapsArray, V::Any},
    {rm::kCapsAdc, Role::Constant, false, rm::kCapsAdc, V::Any},
    {rm::kCapsFeatures, Role::Constant, false, rm::kCapsFeatures, V::Any},
    {rm::kCtrl, Role::Command, false, rm::kCtrl, V::Any},
    {rm::kStatus, Role::Status, false, rm::kStatus, V::Any},
    {rm::kError, Role::ErrorFlags, true, rm::kError, V::Any},
    {rm::kErrorAddr, Role::ErrorAddr, false, rm::kErrorAddr, V::Any},
    {rm::kIrqEnable, Role::Storage, true, rm::kIrqStatus, V::Any},
    {rm::kIrqStatus, Role::IrqFlags, true, rm::kIrqStatus, V::Any},
    {rm::kGateDac, Role::Storage, false, rm::kGateDac, V::NonZero},
    {rm::kClampDac, Role::Storage, false, rm::kClampDac, V::NonZero},
    {rm::kSettleCycles, Role::Storage, false, rm::kSettleCycles, V::NonZero},
    {rm::kCapsReadout, Role::Constant, false, rm::kCapsReadout, V::Any},
    {rm::kCellAddr, Role::Pointer, true, rm::kCellAddr, V::Any},
    {rm::kCellData, Role::CellWindow, true, rm::kCellData, V::Any},
    {rm::kAdcNode, Role::StartNode, false, rm::kAdcNode, V::Any},
    {rm::kAdcData, Role::Result, false, rm::kAdcData, V::Any},
    {rm::kBurstOrigin, Role::Storage, false, rm::kBurstOrigin, V::Corner},
    {rm::kBurstEnd, Role::Storage, false, rm::kBurstEnd, V::Corner},
    {rm::kFifoData, Role::Fifo, false, rm::kFifoData, V::Any},
    {rm::kFifoPacked, Role::Fifo, false, rm::kFifoPacked, V::Any},
    {rm::kDescNode, Role::StartNode, false, rm::kDescNode, V::Any},
    {rm::kDescResult, Role::Result, false, rm::kDescResult, V::Any},
    {rm::kDescCodes, Role::Result, false, rm::kDescCodes, V::Any},
};
constexpr unsigned kRoleCount = sizeof(kRoles) / sizeof(kRoles[0]);

constexpr rm::Access access_of(Role r) {
  switch (r) {
    case Role::Constant:
    case Role::Status:
    case Role::ErrorAddr:
    case Role::Result:
    case Role::Fifo: return rm::Access::ReadOnly;
    case Role::ErrorFlags:
    case Role::IrqFlags: return rm::Access::ReadWrite1Clear;
    case Role::Command: return rm::Access::WriteOnly;
    case Role::Storage:
    case Role::Pointer:
    case Role::CellWindow:
    case Role::StartNode: return rm::Access::ReadWrite;
  }
  return rm::Access::ReadOnly;
}

/// kRoles names every register of kRegisters once, in the same order, with a matching access type:
/// a register added to the table fails here until its role is known.
constexpr bool roles_match_table() {
  if (kRoleCount != rm::kRegisterCount) return false;
  for (unsigned i = 0; i < kRoleCount; ++i)
    if (kRoles[i].offset != rm::kRegisters[i].offset || access_of(kRoles[i].role) != rm::kRegisters[i].access)
      return false;
  return true;
}
static_assert(roles_match_table(), "kRoles must give every register of kRegisters a role, in table order");

/// The table's index of an address; -1 for an unmapped or unaligned one.
int register_index(std::uint32_t addr) {
  for (unsigned i = 0; i < rm::kRegisterCount; ++i)
    if (rm::kRegisters[i].offset == addr) return static_cast<int>(i);
  return -1;
}
int index_of(std::uint32_t offset) {
  const int i = register_index(offset);
  if (i < 0) hfgrid::fuzz::fail("the table has no register at offset " + std::to_string(offset));
  return i;
}

/// A field of the table, by register and name (aborts when the table has none).
const rm::Field& field(std::uint32_t offset, const char* name) {
  for (const rm::Field& f : rm::kFields)
    if (f.offset == offset && std::string(f.name) == name) return f;
  hfgrid::fuzz::fail(std::string("the table has no field ") + name);
}
std::uint32_t mask_of(const rm::Field& f) { return rm::field_mask(f.lsb, f.width); }
std::uint32_t get(std::uint32_t word, const rm::Field& f) { return (word & mask_of(f)) >> f.lsb; }

std::string hex(std::uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%08x", v);
  return buf;
}

// ---- the design ----

/// The chip with its pins as signals, and a method that samples the master's inputs at each
/// rising edge (the values before the edge, as the master latches them).
class BusHarness : public sc_core::sc_module {
 public:
  struct Pins {
    bool psel = false, penable = false, pwrite = false;
    std::uint32_t paddr = 0, pwdata = 0;
  };
  struct Sample {
    bool pready = false, pslverr = false, irq = false;
    std::uint32_t prdata = 0;
  };

  SC_HAS_PROCESS(BusHarness);
  explicit BusHarness(const sc_core::sc_module_name& name) : sc_core::sc_module(name) {
    pins_.bind(chip_, clk_);
    SC_METHOD(sample);
    sensitive << clk_.posedge_event();
    dont_initialize();
  }

  /// Drives `pins` (and PRESETn, the comparator) for one clock cycle and returns what was
  /// sampled at its closing rising edge. The pins change 1 ns after an edge.
  Sample cycle(const Pins& pins, bool reset_n, bool comp) {
    pins_.presetn.write(reset_n);
    pins_.comp[0].write(comp);
    pins_.psel.write(pins.psel);
    pins_.penable.write(pins.penable);
    pins_.pwrite.write(pins.pwrite);
    pins_.paddr.write(pins.paddr);
    pins_.pwdata.write(pins.pwdata);
    sc_core::sc_start(period_);
    ++cycles_;
    return last_;
  }
  /// Runs the design to 1 ns after the first edge (elaboration and time 0).
  void start() { sc_core::sc_start(sc_core::sc_time(1, sc_core::SC_NS)); }
  std::uint64_t cycles() const { return cycles_; }

 private:
  sc_core::sc_time period_{10, sc_core::SC_NS};
  sc_core::sc_clock clk_{"clk", period_};
  hfgrid::rtl::ChipPins<Chip::kWidth, Chip::kHeight, Chip::kAdcBits> pins_;
  Chip chip_{"chip"};
  Sample last_;
  std::uint64_t cycles_ = 0;

  void sample() {
    last_.pready = pins_.pready.read();
    last_.pslverr = pins_.pslverr.read();
    last_.prdata = static_cast<std::uint32_t>(pins_.prdata.read().to_uint());
    last_.irq = pins_.irq.read();
  }
};

BusHarness& harness() {
  // Built once per process and never destroyed: SystemC cannot elaborate a second design, and
  // tearing the kernel down at exit is not needed.
  static BusHarness* h = [] {
    ::setenv("SYSTEMC_DISABLE_COPYRIGHT_MESSAGE", "1", 0);
    sc_core::sc_report_handler::set_actions(sc_core::SC_INFO, sc_core::SC_DO_NOTHING);
    auto* made = new BusHarness("fuzz");
    made->start();
    return made;
  }();
  return *h;
}

// ---- the reference model ----

/// Reset values the table only describes (reset_note), learned at the first reset of the process.
std::array<std::optional<std::uint32_t>, rm::kRegisterCount>& learned_resets() {
  static std::array<std::optional<std::uint32_t>, rm::kRegisterCount> v;
  return v;
}

class Model {
 public:
  struct Transfer {
    bool write;
    std::uint32_t addr, wdata;
    bool err;
    std::uint32_t rdata;
  };

  Model() { reset(); }

  /// PRESETn: every register to its reset value, the cell memory to CELL_DATA's reset word.
  void reset() {
    for (unsigned i = 0; i < rm::kRegisterCount; ++i) {
      const rm::Register& r = rm::kRegisters[i];
      value_[i] = r.reset_note != nullptr ? learned_resets()[i] : std::optional<std::uint32_t>(r.reset);
    }
    error_must_ = error_may_ = value_[kErrorIdx].value_or(0);
    irq_must_ = value_[kIrqStatusIdx].value_or(0);
    const std::uint32_t word = rm::kRegisters[kCellDataIdx].reset;
    cells_.assign(cell_count(), 0);
    for (unsigned c = 0; c < cells_.size(); ++c)
      cells_[c] = static_cast<std::uint8_t>((word >> (rm::kCellFieldBits * (c % rm::kCellsPerWord))) & 0xFu);
    pending_ = false;
  }

  unsigned width() const { return Chip::kWidth; }
  unsigned height() const { return Chip::kHeight; }
  unsigned cell_count() const { return width() * height(); }
  std::uint32_t pointer() const { return value_[kCellAddrIdx].value_or(0); }

  /// The checks the sampled irq allows, before this edge's transfer changes the model.
  void check_irq(bool irq) const {
    const std::optional<std::uint32_t> enable = value_[kIrqEnableIdx];
    if (!enable) return;
    if (*enable == 0 && irq) hfgrid::fuzz::fail("irq is high with IRQ_ENABLE = 0");
    if ((irq_must_ & *enable) != 0 && !irq)
      hfgrid::fuzz::fail("irq is low with an enabled flag set: IRQ_STATUS >= " + hex(irq_must_) +
                         ", IRQ_ENABLE " + hex(*enable));
  }

  /// One completed transfer, as the slave saw it in its access phase.
  void apply(const Transfer& t) {
    const int ri = register_index(t.addr);
    std::optional<bool> expect_err;  // nullopt: the model cannot tell (busy, operations running)
    std::uint32_t flag = 0;          // the first cause when the model can name it
    if (ri < 0) {
      expect_err = true;
      flag = rm::error::kAddr;
    } else {
      predict(static_cast<unsigned>(ri), t, &expect_err, &flag);
    }
    if (expect_err && *expect_err != t.err)
      fail_transfer(t, *expect_err ? "completed, but the model expects PSLVERR"
                                   : "refused with PSLVERR, "
                                     "but the model expects it to complete");
    if (t.err) {  // nothing changes but the error reporting
      if (flag != 0) {
        error_must_ |= flag;
        error_may_ |= flag;
      } else {
        error_may_ |= rm::error::kMask;  // one flag of them, which the model cannot say
      }
      value_[kErrorAddrIdx] = t.addr;
      irq_must_ |= rm::irq::kError;
      return;
    }
    const unsigned i = static_cast<unsigned>(ri);
    if (t.write)
      write(i, t);
    else
      read(i, t);
    if (kRoles[i].role == Role::CellWindow) value_[kCellAddrIdx] = pointer() + rm::kCellsPerWord;
  }

 private:
  static inline const unsigned kErrorIdx = static_cast<unsigned>(index_of(rm::kError));
  static inline const unsigned kErrorAddrIdx = static_cast<unsigned>(index_of(rm::kErrorAddr));
  static inline const unsigned kIrqEnableIdx = static_cast<unsigned>(index_of(rm::kIrqEnable));
  static inline const unsigned kIrqStatusIdx = static_cast<unsigned>(index_of(rm::kIrqStatus));
  static inline const unsigned kCellAddrIdx = static_cast<unsigned>(index_of(rm::kCellAddr));
  static inline const unsigned kCellDataIdx = static_cast<unsigned>(index_of(rm::kCellData));
  static inline const unsigned kCapsAdcIdx = static_cast<unsigned>(index_of(rm::kCapsAdc));
  static inline const unsigned kBurstOriginIdx = static_cast<unsigned>(index_of(rm::kBurstOrigin));
  static inline const unsigned kBurstEndIdx = static_cast<unsigned>(index_of(rm::kBurstEnd));

  std::array<std::optional<std::uint32_t>, rm::kRegisterCount> value_;
  std::uint32_t error_must_ = 0, error_may_ = 0;  // ERROR has every bit of must and none outside may
  std::uint32_t irq_must_ = 0;                    // IRQ_STATUS has every bit of must
  std::vector<std::uint8_t> cells_;               // the shadow cell memory's codes
  bool pending_ = false;                          // shadow written since the last apply or clear

  [[noreturn]] static void fail_transfer(const Transfer& t, const std::string& what) {
    hfgrid::fuzz::fail(std::string(t.write ? "write " : "read ") + hex(t.addr) +
                       (t.write ? " data " + hex(t.wdata) : "") + (t.err ? " (PSLVERR)" : "") +
                       (t.write || t.err ? "" : " -> " + hex(t.rdata)) + ": " + what);
  }

  bool has_goal() const {
    for (std::uint8_t c : cells_)
      if (hfgrid::rtl::code_in(hfgrid::rtl::kGoalCodes, c)) return true;
    return false;
  }
  std::uint32_t cell_word(unsigned at) const {
    std::uint32_t w = 0;
    for (unsigned k = 0; k < rm::kCellsPerWord; ++k)
      if (at + k < cells_.size()) w |= std::uint32_t{cells_[at + k]} << (rm::kCellFieldBits * k);
    return w;
  }
  static bool cell_word_valid(std::uint32_t w) {
    for (unsigned k = 0; k < rm::kCellsPerWord; ++k)
      if (!hfgrid::rtl::code_in(hfgrid::rtl::kValidCodes, (w >> (rm::kCellFieldBits * k)) & 0xFu))
        return false;
    return true;
  }
  unsigned adc_bits() const {
    const std::optional<std::uint32_t> caps = value_[kCapsAdcIdx];
    return caps ? get(*caps, field(rm::kCapsAdc, "ADC_BITS")) : 16;
  }

  /// What the doc says of this transfer's PSLVERR, as far as the model knows the chip's state.
  void predict(unsigned i, const Transfer& t, std::optional<bool>* expect, std::uint32_t* flag) const {
    const rm::Register& r = rm::kRegisters[i];
    const RoleEntry& role = kRoles[i];
    const std::uint32_t fields = rm::all_fields(role.fields_of);
    const bool window_past_end = pointer() + rm::kCellsPerWord > cell_count();
    if (!t.write) {
      if (role.role == Role::Fifo) {
        *flag = rm::error::kFifoEmpty;  // the only cause of a refused read
      } else if (role.role == Role::CellWindow && window_past_end) {
        *expect = true;
        *flag = rm::error::kRange;
      } else {
        *expect = false;
      }
      return;
    }
    if (r.access == rm::Access::ReadOnly) {
      *expect = true;
      *flag = rm::error::kReadOnly;
      return;
    }
    const bool outside_fields = fields != 0 && (t.wdata & ~fields) != 0;
    switch (role.role) {
      case Role::Pointer:
        *expect = t.wdata >= cell_count();
        *flag = rm::error::kRange;
        return;
      case Role::CellWindow:  // never BUSY: a write reaches only the shadow memory
        *expect = window_past_end || !cell_word_valid(t.wdata);
        *flag = window_past_end ? rm::error::kRange : rm::error::kCode;
        return;
      case Role::Command:
        if (t.wdata == 0) {
          *expect = false;  // a no-op
        } else if (outside_fields || (t.wdata & (t.wdata - 1)) != 0) {
          *expect = true;  // a reserved bit or two commands
        } else if (t.wdata == rm::ctrl::kSettle && !has_goal()) {
          *expect = true;  // NO_GOAL (or BUSY first)
        } else if (t.wdata == rm::ctrl::kBurst && burst_inverted()) {
          *expect = true;  // RANGE: x0 > x1 or y0 > y1 (or BUSY first)
        }
        return;
      case Role::StartNode:
        if (t.wdata >= cell_count()) *expect = true;  // RANGE (or BUSY first)
        return;
      default: break;
    }
    const bool invalid_value =
        (role.value == V::NonZero && t.wdata == 0) ||
        (role.value == V::Corner && (x_of(t.wdata) >= width() || y_of(t.wdata) >= height()));
    if (outside_fields || invalid_value) {
      *expect = true;
      if (role.allowed_while_busy) *flag = rm::error::kCode;
    } else if (role.allowed_while_busy) {
      *expect = false;
    }
  }

  static std::uint32_t x_of(std::uint32_t corner) {
    return (corner >> rm::rect::kXLsb) & ((1u << rm::rect::kCoordBits) - 1);
  }
  static std::uint32_t y_of(std::uint32_t corner) {
    return (corner >> rm::rect::kYLsb) & ((1u << rm::rect::kCoordBits) - 1);
  }
  /// BURST_ORIGIN beyond BURST_END on an axis, as far as the model knows both.
  bool burst_inverted() const {
    const std::optional<std::uint32_t> o = value_[kBurstOriginIdx], e = value_[kBurstEndIdx];
    return o && e && (x_of(*o) > x_of(*e) || y_of(*o) > y_of(*e));
  }

  void write(unsigned i, const Transfer& t) {
    switch (kRoles[i].role) {
      case Role::Storage:
      case Role::Pointer:
      case Role::StartNode: value_[i] = t.wdata; break;
      case Role::ErrorFlags:
        error_must_ &= ~t.wdata;
        error_may_ &= ~t.wdata;
        break;
      case Role::IrqFlags: irq_must_ &= ~t.wdata; break;
      case Role::CellWindow:
        for (unsigned k = 0; k < rm::kCellsPerWord; ++k)
          cells_[pointer() + k] = static_cast<std::uint8_t>((t.wdata >> (rm::kCellFieldBits * k)) & 0xFu);
        pending_ = true;
        break;
      case Role::Command:
        if (t.wdata == rm::ctrl::kClear) cells_.assign(cells_.size(), hfgrid::rtl::kFreeCode);
        if (t.wdata == rm::ctrl::kClear || t.wdata == rm::ctrl::kApply || t.wdata == rm::ctrl::kSettle)
          pending_ = false;
        break;
      default: break;
    }
  }

  void read(unsigned i, const Transfer& t) {
    const rm::Register& r = rm::kRegisters[i];
    const std::uint32_t fields = rm::all_fields(kRoles[i].fields_of);
    const std::uint32_t rd = t.rdata;
    if (fields != 0 && (rd & ~fields) != 0)
      fail_transfer(t, std::string(r.name) + " sets bits outside its fields (" + hex(fields) + ")");
    switch (kRoles[i].role) {
      case Role::Constant:
      case Role::Storage:
      case Role::Pointer:
      case Role::StartNode:
      case Role::ErrorAddr:
        if (value_[i] && *value_[i] != rd)
          fail_transfer(t, std::string(r.name) + " should read " + hex(*value_[i]));
        if (!value_[i]) {
          // Unknown only when the table describes the reset value and nothing was written since
          // the reset: this read is the reset value, the same at every later reset.
          value_[i] = rd;
          learned_resets()[i] = rd;
        }
        if (r.offset == rm::kCapsArray &&
            (get(rd, field(r.offset, "WIDTH")) != width() || get(rd, field(r.offset, "HEIGHT")) != height()))
          fail_transfer(t, "CAPS_ARRAY is not the chip's array");
        if (r.offset == rm::kCapsAdc && (get(rd, field(r.offset, "ADC_BITS")) != Chip::kAdcBits ||
                                         get(rd, field(r.offset, "FIFO_DEPTH")) != rm::kFifoDepth ||
                                         get(rd, field(r.offset, "CELLS_PER_WORD")) != rm::kCellsPerWord))
          fail_transfer(t, "CAPS_ADC is not the chip's ADC, FIFO and CELL_DATA word");
        if (r.offset == rm::kCapsReadout && (get(rd, field(r.offset, "LANES")) != 1 ||
                                             get(rd, field(r.offset, "FIFO_DEPTH")) != rm::fifo_depth(1)))
          fail_transfer(t, "CAPS_READOUT is not the chip's one converter and FIFO");
        break;
      case Role::Command:
        if (rd != 0) fail_transfer(t, std::string(r.name) + " is write-only: reads return 0");
        break;
      case Role::ErrorFlags:
        if ((rd & error_must_) != error_must_ || (rd & ~error_may_) != 0)
          fail_transfer(t,
                        "ERROR should hold " + hex(error_must_) + " and nothing outside " + hex(error_may_));
        error_must_ = error_may_ = rd;
        break;
      case Role::IrqFlags:
        if ((rd & irq_must_) != irq_must_) fail_transfer(t, "IRQ_STATUS should hold " + hex(irq_must_));
        irq_must_ = rd;
        break;
      case Role::CellWindow:
        if (rd != cell_word(pointer()))
          fail_transfer(
              t, "CELL_DATA at " + std::to_string(pointer()) + " should read " + hex(cell_word(pointer())));
        break;
      case Role::Status: check_status(t); break;
      case Role::Result:
        if (r.offset == rm::kAdcData && get(rd, field(rm::kAdcData, "CODE")) >= (1u << adc_bits()))
          fail_transfer(t, "the ADC code does not fit the ADC's bits");
        break;
      case Role::Fifo:
        if (r.offset == rm::kFifoPacked) {
          namespace fp = rm::fifo_packed;
          // VALID0 always; VALID1 only with VALID0; the codes fit the ADC; nothing outside the fields.
          if ((rd & fp::kValid0) == 0) fail_transfer(t, "a FIFO_PACKED read without VALID0");
          if (get(rd, field(rm::kFifoPacked, "CODE0")) >= (1u << adc_bits()) ||
              get(rd, field(rm::kFifoPacked, "CODE1")) >= (1u << adc_bits()))
            fail_transfer(t, "a FIFO_PACKED code does not fit the ADC's bits");
          if ((rd & fp::kValid1) == 0 && (rd >> 16) != 0)
            fail_transfer(t, "FIFO_PACKED holds a second code without VALID1");
          if ((rd & ~rm::all_fields(rm::kFifoPacked)) != 0)
            fail_transfer(t, "FIFO_PACKED sets reserved bits");
          break;
        }
        if (get(rd, field(rm::kFifoData, "NODE")) >= cell_count())
          fail_transfer(t, "a FIFO entry's node is outside the array");
        if (get(rd, field(rm::kFifoData, "CODE")) >= (1u << adc_bits()))
          fail_transfer(t, "a FIFO entry's code does not fit the ADC's bits");
        break;
    }
  }

  void check_status(const Transfer& t) const {
    namespace st = rm::status;
    const std::uint32_t s = t.rdata;
    const bool causes = (s & (st::kSettling | st::kAdcBusy | st::kBurstActive | st::kDescentBusy)) != 0;
    if (((s & st::kBusy) != 0) != causes) fail_transfer(t, "STATUS.BUSY is not the OR of its causes");
    const unsigned level = (s >> st::kFifoLevelLsb) & ((1u << st::kFifoLevelBits) - 1);
    if (level > rm::kFifoDepth) fail_transfer(t, "STATUS.FIFO_LEVEL above the FIFO depth");
    if (((s & st::kFifoEmpty) != 0) != (level == 0))
      fail_transfer(t, "STATUS.FIFO_EMPTY disagrees with the level");
    if (((s & st::kFifoFull) != 0) != (level == rm::kFifoDepth))
      fail_transfer(t, "STATUS.FIFO_FULL disagrees with the level");
    if (error_must_ != 0 && (s & st::kError) == 0) fail_transfer(t, "STATUS.ERROR is clear with ERROR != 0");
    if (error_may_ == 0 && (s & st::kError) != 0) fail_transfer(t, "STATUS.ERROR is set with ERROR = 0");
    if (((s & st::kGoalPresent) != 0) != has_goal())
      fail_transfer(t, std::string("STATUS.GOAL_PRESENT is ") +
                           ((s & st::kGoalPresent) != 0 ? "set" : "clear") + " but the cell memory " +
                           (has_goal() ? "holds" : "holds no") + " goal cell");
    if (((s & st::kPending) != 0) != pending_)
      fail_transfer(t, std::string("STATUS.PENDING is ") + ((s & st::kPending) != 0 ? "set" : "clear") +
                           " but the shadow memory was " + (pending_ ? "" : "not ") +
                           "written since the last APPLY, SETTLE or CLEAR");
  }
};

// ---- the tracker: APB phases from the pins ----

class Tracker {
 public:
  explicit Tracker(Model& m) : model_(m) {}

  /// One cycle: the pins driven in it and what the master sampled at its closing edge.
  void observe(const BusHarness::Pins& p, const BusHarness::Sample& s) {
    model_.check_irq(s.irq);
    const bool access = p.psel && p.penable;
    const bool in_transfer = access && (phase_ == Phase::Setup || phase_ == Phase::Wait);
    if (access && !in_transfer && (!s.pready || s.pslverr || s.prdata != 0))
      hfgrid::fuzz::fail(
          "an access cycle without a setup phase did not complete at once with no effect (addr " +
          hex(p.paddr) + ")");
    if (!(in_transfer && s.pready) && (s.pslverr || s.prdata != 0))
      hfgrid::fuzz::fail("PSLVERR or PRDATA driven outside a completing cycle (addr " + hex(p.paddr) + ")");
    if (in_transfer && s.pready) {
      model_.apply({p.pwrite, p.paddr, p.pwdata, s.pslverr, s.prdata});
      waits_ = 0;
    } else if (in_transfer) {
      if (++waits_ > kMaxWaitCycles)
        hfgrid::fuzz::fail("more than " + std::to_string(kMaxWaitCycles) + " wait states at " + hex(p.paddr));
    } else {
      waits_ = 0;
    }
    if (p.psel && !p.penable)
      phase_ = Phase::Setup;
    else if (in_transfer && !s.pready)
      phase_ = Phase::Wait;
    else
      phase_ = Phase::Idle;
  }
  /// PRESETn returns the bus to IDLE.
  void reset() {
    phase_ = Phase::Idle;
    waits_ = 0;
  }

 private:
  enum class Phase { Idle, Setup, Wait };
  Model& model_;
  Phase phase_ = Phase::Idle;
  unsigned waits_ = 0;
};

// ---- the driver: input bytes -> pins ----

class Bytes {
 public:
  Bytes(const std::uint8_t* d, std::size_t n) : d_(d), n_(n) {}
  bool empty() const { return i_ >= n_; }
  std::uint8_t next() { return i_ < n_ ? d_[i_++] : 0; }
  std::uint32_t next32() {
    std::uint32_t v = 0;
    for (int k = 0; k < 4; ++k) v = v << 8 | next();
    return v;
  }

 private:
  const std::uint8_t* d_;
  std::size_t n_, i_ = 0;
};

/// The variations of a transfer an input may ask for.
struct Variant {
  unsigned idle_before = 0;
  bool flip_write = false;                   ///< PWRITE changed between setup and access
  std::optional<std::uint32_t> access_addr;  ///< PADDR changed between setup and access
  unsigned abandon_after = 0;                ///< PSEL dropped after this many wait states (0: never)
};

class Driver {
 public:
  Driver(BusHarness& h, const std::uint8_t* data, std::size_t size)
      : h_(h), in_(data, size), tracker_(model_) {}

  void run() {
    reset(kResetCycles, false);
    reset_sweep();
    for (unsigned op = 0; op < kMaxOps && !in_.empty() && used_ < kMaxCycles; ++op) step();
    final_sweep();
  }

 private:
  using Pins = BusHarness::Pins;
  BusHarness& h_;
  Bytes in_;
  Model model_;
  Tracker tracker_;
  bool comp_ = false;
  unsigned used_ = 0;

  BusHarness::Sample cycle(const Pins& p) {
    const BusHarness::Sample s = h_.cycle(p, true, comp_);
    ++used_;
    tracker_.observe(p, s);
    return s;
  }
  Pins idle_pins() {
    Pins p;  // PSEL low: the other lines carry noise the slave must ignore
    p.penable = false;
    p.pwrite = (in_.next() & 1) != 0;
    p.paddr = in_.next();
    p.pwdata = in_.next();
    return p;
  }

  /// PRESETn low for `cycles` cycles; `setup_during` holds a setup phase on the bus meanwhile and
  /// drives an access phase in the first cycle after: an access without a setup after the reset.
  void reset(unsigned cycles, bool setup_during) {
    Pins p;
    if (setup_during) {
      p.psel = true;
      p.paddr = rm::kCellAddr;
      p.pwrite = true;
      p.pwdata = 8;
    }
    for (unsigned k = 0; k < cycles; ++k) {
      (void)h_.cycle(p, false, comp_);
      ++used_;
    }
    model_.reset();
    tracker_.reset();
    if (setup_during) {
      p.penable = true;
      (void)cycle(p);
      (void)cycle(Pins{});
    }
  }

  /// A transfer as a master makes it, with the variations an input may ask for.
  void transfer(bool write, std::uint32_t addr, std::uint32_t data, const Variant& v = Variant{}) {
    for (unsigned k = 0; k < v.idle_before; ++k) (void)cycle(idle_pins());
    Pins p;
    p.psel = true;
    p.pwrite = write;
    p.paddr = addr;
    p.pwdata = write ? data : 0xDEADBEEFu;  // PWDATA is undefined in a read
    (void)cycle(p);
    p.penable = true;
    if (v.flip_write) p.pwrite = !p.pwrite;
    if (v.access_addr) p.paddr = *v.access_addr;
    for (unsigned waits = 0;; ++waits) {
      if (cycle(p).pready) return;
      if (v.abandon_after != 0 && waits + 1 >= v.abandon_after) {
        (void)cycle(Pins{});
        return;
      }
      if (waits > kMaxWaitCycles) return;  // the tracker has failed by now
    }
  }
  std::uint32_t read_ok(std::uint32_t addr) {
    Pins p;
    p.psel = true;
    p.paddr = addr;
    (void)cycle(p);
    p.penable = true;
    for (unsigned waits = 0; waits <= kMaxWaitCycles + 1; ++waits) {
      const BusHarness::Sample s = cycle(p);
      if (!s.pready) continue;
      if (s.pslverr) hfgrid::fuzz::fail("read " + hex(addr) + " refused at the end of an input");
      return s.prdata;
    }
    hfgrid::fuzz::fail("read " + hex(addr) + " never completed");
  }

  /// After a reset: every register that can be read without effects reads its reset value (the
  /// model's checks; reset_note values are learned the first time).
  void reset_sweep() {
    for (const rm::Register& r : rm::kRegisters)
      if (r.offset != rm::kFifoData && r.offset != rm::kFifoPacked && r.offset != rm::kCellData)
        (void)read_ok(r.offset);
  }
  /// The end of an input: the chip still answers, and every register and cell agrees with the model.
  void final_sweep() {
    (void)cycle(Pins{});
    (void)cycle(Pins{});
    if (read_ok(rm::kId) != rm::kIdValue)
      hfgrid::fuzz::fail("ID does not read back its constant after the input");
    reset_sweep();
    transfer(true, rm::kCellAddr, 0);
    for (unsigned c = 0; c + rm::kCellsPerWord <= model_.cell_count(); c += rm::kCellsPerWord)
      (void)read_ok(rm::kCellData);
  }

  /// Write data for register `offset`, by a mode the input chooses.
  std::uint32_t data_for(std::uint32_t addr, unsigned mode) {
    const int ri = register_index(addr);
    const std::uint32_t offset = ri < 0 ? addr : kRoles[ri].fields_of;
    std::uint32_t v = 0;
    switch (mode) {
      case 0:  // every field a random value of its width
      case 1:  // every field a small value
        for (const rm::Field& f : rm::kFields)
          if (f.offset == offset) {
            const std::uint32_t x = mode == 0 ? in_.next32() : in_.next() % 16u;
            v |= (x << f.lsb) & mask_of(f);
          }
        return v;
      case 2: return in_.next32();
      case 3: return 0;
      case 4: {  // one field at its largest value
        unsigned n = 0, pick = in_.next();
        for (const rm::Field& f : rm::kFields) n += f.offset == offset;
        for (const rm::Field& f : rm::kFields)
          if (f.offset == offset && pick-- % (n == 0 ? 1 : n) == 0) return mask_of(f);
        return in_.next32();
      }
      case 5:  // a CELL_DATA word of valid codes
        for (unsigned k = 0; k < rm::kCellsPerWord; ++k)
          v |= (in_.next() % std::uint32_t{hfgrid::kCellKindCount}) << (rm::kCellFieldBits * k);
        return v;
      case 6: return 1u << (in_.next() % 32);
      default: return (std::uint32_t{in_.next()} << 8 | in_.next()) % model_.cell_count();  // a node
    }
  }

  void step() {
    const std::uint8_t op = in_.next();
    switch (op % 16) {
      case 8: {  // idle cycles
        const unsigned n = in_.next() % 8 + 1;
        for (unsigned k = 0; k < n; ++k) (void)cycle(idle_pins());
        return;
      }
      case 9: {  // a long idle: conversions, bursts and descent steps finish
        const unsigned n = 4u * in_.next() + 1;
        for (unsigned k = 0; k < n && used_ < kMaxCycles; ++k) (void)cycle(Pins{});
        return;
      }
      case 10: {  // a setup phase, then PSEL dropped
        Pins p;
        p.psel = true;
        p.pwrite = (in_.next() & 1) != 0;
        p.paddr = rm::kRegisters[in_.next() % rm::kRegisterCount].offset;
        p.pwdata = in_.next32();
        (void)cycle(p);
        (void)cycle(idle_pins());
        return;
      }
      case 11: {  // PENABLE without PSEL
        Pins p = idle_pins();
        p.penable = true;
        const unsigned n = in_.next() % 4 + 1;
        for (unsigned k = 0; k < n; ++k) (void)cycle(p);
        return;
      }
      case 12: {  // an access phase with no setup phase
        (void)cycle(Pins{});
        Pins p;
        p.psel = p.penable = true;
        p.pwrite = (in_.next() & 1) != 0;
        p.paddr = rm::kRegisters[in_.next() % rm::kRegisterCount].offset;
        p.pwdata = data_for(p.paddr, in_.next() % 8);
        const unsigned n = in_.next() % 4 + 1;
        for (unsigned k = 0; k < n; ++k) (void)cycle(p);
        (void)cycle(Pins{});
        return;
      }
      case 13: comp_ = !comp_; return;
      case 14: {
        const std::uint8_t b = in_.next();
        reset(b % 4 + 1, (b & 4) != 0);
        return;
      }
      default: break;
    }
    // a transfer
    const std::uint8_t flags = in_.next();
    const bool write = (flags & 1) != 0;
    std::uint32_t addr = 0;
    switch ((flags >> 1) & 3) {
      case 0:
      case 1: addr = rm::kRegisters[in_.next() % rm::kRegisterCount].offset; break;
      case 2: {
        const std::uint8_t b = in_.next();
        addr = (b & 1) != 0 ? rm::kRegisters[in_.next() % rm::kRegisterCount].offset + 1 + b / 2 % 3
                            : std::uint32_t{in_.next()} << 2;  // unaligned, or any word of 1 KiB
        break;
      }
      default: addr = in_.next32(); break;
    }
    const std::uint32_t data = write ? data_for(addr, (flags >> 3) & 7) : 0;
    Variant v;
    if ((flags & 0x40) != 0) {
      const std::uint8_t b = in_.next();
      v.idle_before = b & 3;
      v.flip_write = (b & 4) != 0;
      if ((b & 8) != 0) v.access_addr = rm::kRegisters[in_.next() % rm::kRegisterCount].offset;
      v.abandon_after = b >> 4;
    }
    transfer(write, addr, data, v);
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Driver(harness(), data, size).run();
  return 0;
}

// LeakSanitizer's exit-time scan does not find what libFuzzer's own frames hold once SystemC's
// coroutines have switched stacks (the ASan limitation above): it reports libFuzzer's corpus
// vectors as leaked. The design is built once and never freed by intent, so leak checking says
// nothing about this target; ASan's other checks stay on.
extern "C" const char* __asan_default_options() { return "detect_leaks=0"; }

// libsystemc.so defines main() and references sc_main; this program has its own main (libFuzzer's
// or the replay driver's) and starts SystemC from LLVMFuzzerTestOneInput, so sc_main only
// satisfies the link.
extern "C" int sc_main(int, char**) {
  std::fputs("fuzz_apb_bus: no sc_main (SystemC is driven from LLVMFuzzerTestOneInput)\n", stderr);
  return 2;
}
