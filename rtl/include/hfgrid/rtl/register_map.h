// The chip's register map: the one table used by rtl/ (the register block decodes it), the host
// driver (it names offsets and fields from here) and docs/chip.md (its tables are generated from
// kRegisters and kFields and checked by the test rtl_regmap_doc).
//
// Plain constexpr C++ with no SystemC dependency, so host code may include it.
// All offsets are byte addresses of 32-bit registers on the APB bus (PADDR); accesses must be
// word-aligned.
#pragma once

#include <cstdint>

namespace hfgrid::rtl::regmap {

// ---- chip constants that fix field widths (the array size and ADC bits are template
//      parameters of the rtl and are reported in CAPS_ARRAY / CAPS_ADC) ----
inline constexpr unsigned kDims = 2;                            ///< the chip's array is 2-D
inline constexpr unsigned kCellFieldBits = 4;                   ///< one nibble per cell in CELL_DATA
inline constexpr unsigned kCellsPerWord = 32 / kCellFieldBits;  ///< 8 cells per 32-bit word
inline constexpr unsigned kGateDacBits = 8;       ///< gate DAC resolution (channel on-conductance)
inline constexpr unsigned kClampDacBits = 10;     ///< clamp DAC resolution (V_high = ADC full scale)
inline constexpr unsigned kSettleCycleBits = 24;  ///< width of SETTLE_CYCLES
inline constexpr unsigned kFifoDepth = 16;        ///< burst FIFO entries of a one-converter chip
inline constexpr unsigned kSampleCycles = 2;      ///< SAR sample (track) phase, clock cycles
inline constexpr unsigned kMinAdcBits = 6;
inline constexpr unsigned kMaxAdcBits = 14;
inline constexpr unsigned kMaxCells = 1u << 16;  ///< node indices travel in 16-bit fields
inline constexpr unsigned kMaxAdcLanes = 256;    ///< SAR converters working in parallel, at most

/// Entries of the burst FIFO of a chip with `lanes` converters: a whole number of rounds of
/// conversions, at least two (one being read while the next is converted) and at least kFifoDepth.
constexpr unsigned fifo_depth(unsigned lanes) {
  const unsigned rounds = lanes == 0 ? 0 : (kFifoDepth + lanes - 1) / lanes;
  return lanes * (rounds > 2 ? rounds : 2);
}
/// The converters one node belongs to: lane x mod K of a chip with K lanes (column-parallel:
/// converter j serves the columns x with x mod K == j, so K consecutive nodes of a row are
/// converted at once).
constexpr unsigned adc_lane(unsigned x, unsigned lanes) { return x % lanes; }
/// Whether a chip `width` cells wide can have `lanes` converters: 1..kMaxAdcLanes, dividing the
/// width (every converter serves the same number of columns).
constexpr bool adc_lanes_valid(unsigned width, unsigned lanes) {
  return lanes >= 1 && lanes <= kMaxAdcLanes && lanes <= width && width % lanes == 0;
}

/// Access type of a register.
enum class Access : std::uint8_t {
  ReadOnly,         ///< writes raise PSLVERR (ERROR.READ_ONLY)
  ReadWrite,        ///< writes with reserved bits set or invalid values raise PSLVERR (ERROR.CODE)
  WriteOnly,        ///< command register: reads return 0
  ReadWrite1Clear,  ///< reads the flags; writing 1 clears a flag
};

constexpr const char* to_string(Access a) {
  switch (a) {
    case Access::ReadOnly: return "RO";
    case Access::ReadWrite: return "RW";
    case Access::WriteOnly: return "WO";
    case Access::ReadWrite1Clear: return "W1C";
  }
  return "?";
}

// ---- register offsets ----
inline constexpr std::uint32_t kId = 0x000;
inline constexpr std::uint32_t kVersion = 0x004;
inline constexpr std::uint32_t kCapsArray = 0x008;
inline constexpr std::uint32_t kCapsAdc = 0x00C;
inline constexpr std::uint32_t kCapsFeatures = 0x010;
inline constexpr std::uint32_t kCapsReadout = 0x038;
inline constexpr std::uint32_t kCtrl = 0x014;
inline constexpr std::uint32_t kStatus = 0x018;
inline constexpr std::uint32_t kError = 0x01C;
inline constexpr std::uint32_t kErrorAddr = 0x020;
inline constexpr std::uint32_t kIrqEnable = 0x024;
inline constexpr std::uint32_t kIrqStatus = 0x028;
inline constexpr std::uint32_t kGateDac = 0x02C;
inline constexpr std::uint32_t kClampDac = 0x030;
inline constexpr std::uint32_t kSettleCycles = 0x034;
inline constexpr std::uint32_t kCellAddr = 0x040;
inline constexpr std::uint32_t kCellData = 0x044;
inline constexpr std::uint32_t kAdcNode = 0x050;
inline constexpr std::uint32_t kAdcData = 0x054;
inline constexpr std::uint32_t kBurstOrigin = 0x060;
inline constexpr std::uint32_t kBurstEnd = 0x064;
inline constexpr std::uint32_t kFifoData = 0x068;
inline constexpr std::uint32_t kFifoPacked = 0x06C;
inline constexpr std::uint32_t kDescNode = 0x070;
inline constexpr std::uint32_t kDescResult = 0x074;
inline constexpr std::uint32_t kDescCodes = 0x078;

// ---- fixed values ----
inline constexpr std::uint32_t kIdValue = 0x48464752;  ///< ASCII "HFGR"
/// Major 2: CELL_DATA writes the shadow cell memory, which reaches the array at CTRL.APPLY or
/// CTRL.SETTLE (in major 1 every write reconfigured the array at once). Minor 1: K converters
/// in parallel (CAPS_READOUT), FIFO_PACKED, STATUS.FIFO_LEVEL 16 bits wide.
inline constexpr std::uint32_t kVersionValue = 0x00020001;
inline constexpr std::uint32_t kGateDacReset = 0x80;
inline constexpr std::uint32_t kClampDacReset = 0x3FF;
inline constexpr std::uint32_t kSettleCyclesReset = 1024;

/// Mask of `width` bits starting at `lsb`.
constexpr std::uint32_t field_mask(unsigned lsb, unsigned width) {
  return (width >= 32 ? 0xFFFFFFFFu : ((1u << width) - 1u)) << lsb;
}
/// Mask of the one-bit field at `bit`.
constexpr std::uint32_t bit_mask(unsigned bit) { return 1u << bit; }

// ---- fields (bit positions) ----
// Every bit position is written once, as a k...Bit or k...Lsb constant: the masks below and the
// kFields table are built from it (and the checks at the end of this file tie the two together).
namespace caps {
inline constexpr unsigned kWidthLsb = 0, kWidthBits = 16, kHeightLsb = 16, kHeightBits = 16;
inline constexpr unsigned kAdcBitsLsb = 0, kSampleCyclesLsb = 8, kFifoDepthLsb = 16, kCellsPerWordLsb = 24;
inline constexpr unsigned kDimsLsb = 0;
inline constexpr unsigned kFeatNeumannBit = 8, kFeatBurstBit = 9, kFeatDescentBit = 10,
                          kFeatFixedRingBit = 11, kFeatShadowBit = 12, kFeatReadoutBit = 13;
/// Neumann obstacle cells supported
inline constexpr std::uint32_t kFeatNeumann = bit_mask(kFeatNeumannBit);
inline constexpr std::uint32_t kFeatBurst = bit_mask(kFeatBurstBit);      ///< burst readout through the FIFO
inline constexpr std::uint32_t kFeatDescent = bit_mask(kFeatDescentBit);  ///< descent step unit
/// Border ring hard-wired to V_high
inline constexpr std::uint32_t kFeatFixedRing = bit_mask(kFeatFixedRingBit);
/// Cell writes go to a shadow memory and reach the array at CTRL.APPLY / CTRL.SETTLE
inline constexpr std::uint32_t kFeatShadow = bit_mask(kFeatShadowBit);
/// CAPS_READOUT and FIFO_PACKED exist (parallel converters, two codes a bus read)
inline constexpr std::uint32_t kFeatReadout = bit_mask(kFeatReadoutBit);
inline constexpr unsigned kGateDacBitsLsb = 16, kClampDacBitsLsb = 24;
inline constexpr unsigned kLanesLsb = 0, kLanesBits = 16, kReadoutDepthLsb = 16, kReadoutDepthBits = 16;
inline constexpr std::uint32_t kFeaturesValue =
    (kDims << kDimsLsb) | kFeatNeumann | kFeatBurst | kFeatDescent | kFeatFixedRing | kFeatShadow |
    kFeatReadout | (kGateDacBits << kGateDacBitsLsb) | (kClampDacBits << kClampDacBitsLsb);
}  // namespace caps

namespace ctrl {
inline constexpr unsigned kClearBit = 0, kSettleBit = 1, kBurstBit = 2, kApplyBit = 3;
/// Every cell free, in the shadow memory and in the array
inline constexpr std::uint32_t kClear = bit_mask(kClearBit);
/// Apply the shadow cell memory, then start a settle (needs a goal cell)
inline constexpr std::uint32_t kSettle = bit_mask(kSettleBit);
inline constexpr std::uint32_t kBurst = bit_mask(kBurstBit);  ///< start a burst readout of the rectangle
/// The array takes the shadow cell memory's configuration (one reconfiguration)
inline constexpr std::uint32_t kApply = bit_mask(kApplyBit);
inline constexpr std::uint32_t kMask = kClear | kSettle | kBurst | kApply;
}  // namespace ctrl

namespace status {
inline constexpr unsigned kBusyBit = 0, kSettlingBit = 1, kSettledBit = 2, kAdcBusyBit = 3,
                          kBurstActiveBit = 4, kDescentBusyBit = 5, kGoalPresentBit = 6, kErrorBit = 7,
                          kFifoEmptyBit = 8, kFifoFullBit = 9, kPendingBit = 10;
inline constexpr std::uint32_t kBusy = bit_mask(kBusyBit);
inline constexpr std::uint32_t kSettling = bit_mask(kSettlingBit);
inline constexpr std::uint32_t kSettled = bit_mask(kSettledBit);
inline constexpr std::uint32_t kAdcBusy = bit_mask(kAdcBusyBit);
inline constexpr std::uint32_t kBurstActive = bit_mask(kBurstActiveBit);
inline constexpr std::uint32_t kDescentBusy = bit_mask(kDescentBusyBit);
inline constexpr std::uint32_t kGoalPresent = bit_mask(kGoalPresentBit);
inline constexpr std::uint32_t kError = bit_mask(kErrorBit);
inline constexpr std::uint32_t kFifoEmpty = bit_mask(kFifoEmptyBit);
inline constexpr std::uint32_t kFifoFull = bit_mask(kFifoFullBit);
/// The shadow cell memory differs from the array (written since the last apply)
inline constexpr std::uint32_t kPending = bit_mask(kPendingBit);
inline constexpr unsigned kFifoLevelLsb = 16, kFifoLevelBits = 16;
inline constexpr std::uint32_t kReset = kFifoEmpty;
}  // namespace status

/// Sticky error flags (ERROR register), one per PSLVERR cause.
namespace error {
inline constexpr unsigned kAddrBit = 0, kReadOnlyBit = 1, kCodeBit = 2, kRangeBit = 3, kBusyBit = 4,
                          kNoGoalBit = 5, kFifoEmptyBit = 6;
inline constexpr std::uint32_t kAddr = bit_mask(kAddrBit);          ///< unmapped or unaligned address
inline constexpr std::uint32_t kReadOnly = bit_mask(kReadOnlyBit);  ///< write to a read-only register
/// Invalid value: reserved bits, cell kind, DAC code, ...
inline constexpr std::uint32_t kCode = bit_mask(kCodeBit);
inline constexpr std::uint32_t kRange = bit_mask(kRangeBit);    ///< node, cell or rectangle outside the array
inline constexpr std::uint32_t kBusy = bit_mask(kBusyBit);      ///< array or ADC access while busy
inline constexpr std::uint32_t kNoGoal = bit_mask(kNoGoalBit);  ///< settle started with no goal cell
/// FIFO_DATA or FIFO_PACKED read with the FIFO empty and no burst
inline constexpr std::uint32_t kFifoEmpty = bit_mask(kFifoEmptyBit);
inline constexpr std::uint32_t kMask = kAddr | kReadOnly | kCode | kRange | kBusy | kNoGoal | kFifoEmpty;
}  // namespace error

namespace irq {
inline constexpr unsigned kSettledBit = 0, kAdcDoneBit = 1, kBurstDoneBit = 2, kDescentDoneBit = 3,
                          kErrorBit = 4;
inline constexpr std::uint32_t kSettled = bit_mask(kSettledBit);
inline constexpr std::uint32_t kAdcDone = bit_mask(kAdcDoneBit);
inline constexpr std::uint32_t kBurstDone = bit_mask(kBurstDoneBit);
inline constexpr std::uint32_t kDescentDone = bit_mask(kDescentDoneBit);
inline constexpr std::uint32_t kError = bit_mask(kErrorBit);
inline constexpr std::uint32_t kMask = kSettled | kAdcDone | kBurstDone | kDescentDone | kError;
}  // namespace irq

namespace node {  // ADC_NODE, DESC_NODE: a linear node index x + W * y
inline constexpr unsigned kLsb = 0, kBits = 16;
}
namespace cell_addr {  // CELL_ADDR: a cell index, or W * H (past the last cell) after the last word
inline constexpr unsigned kLsb = 0, kBits = 17;
static_assert((kMaxCells >> kBits) == 0, "CELL_ADDR must hold W * H");
}  // namespace cell_addr
namespace rect {  // BURST_ORIGIN, BURST_END: x in [15:0], y in [31:16]
inline constexpr unsigned kXLsb = 0, kYLsb = 16, kCoordBits = 16;
}
namespace adc_data {
inline constexpr unsigned kCodeLsb = 0, kCodeBits = 16, kValidBit = 31;
inline constexpr std::uint32_t kValid = bit_mask(kValidBit);
}  // namespace adc_data
namespace fifo_data {
inline constexpr unsigned kCodeLsb = 0, kNodeLsb = 16;
}
namespace fifo_packed {  // FIFO_PACKED: two codes, the older in [15:0]; bit 15 of a half: valid
inline constexpr unsigned kCode0Lsb = 0, kValid0Bit = 15, kCode1Lsb = 16, kValid1Bit = 31, kCodeBits = 14;
inline constexpr std::uint32_t kValid0 = bit_mask(kValid0Bit);
inline constexpr std::uint32_t kValid1 = bit_mask(kValid1Bit);
}  // namespace fifo_packed
namespace desc {
inline constexpr unsigned kNextLsb = 0, kNextBits = 16, kDirLsb = 16, kDirBits = 2;
inline constexpr unsigned kLowerBit = 24, kNoneBit = 25, kAtGoalBit = 26, kValidBit = 31;
/// The chosen neighbour is strictly below the centre
inline constexpr std::uint32_t kLower = bit_mask(kLowerBit);
inline constexpr std::uint32_t kNone = bit_mask(kNoneBit);      ///< no neighbour may be entered
inline constexpr std::uint32_t kAtGoal = bit_mask(kAtGoalBit);  ///< the centre is a goal cell
inline constexpr std::uint32_t kValid = bit_mask(kValidBit);
inline constexpr unsigned kCentreCodeLsb = 0, kBestCodeLsb = 16;
/// Neighbour numbers, in ascending linear index: ties go to the lowest number.
inline constexpr unsigned kNorth = 0, kWest = 1, kEast = 2, kSouth = 3;  // -y, -x, +x, +y
}  // namespace desc

// ---- the table ----
struct Register {
  std::uint32_t offset;
  const char* name;
  Access access;
  std::uint32_t reset;     ///< reset value (for config-dependent registers: see reset_note)
  const char* reset_note;  ///< nullptr, or how the reset value follows from the configuration
  const char* description;
};

struct Field {
  std::uint32_t offset;  ///< register the field belongs to
  const char* name;
  unsigned lsb;
  unsigned width;
  const char* description;
};

inline constexpr Register kRegisters[] = {
    {kId, "ID", Access::ReadOnly, kIdValue, nullptr, "chip identifier, ASCII \"HFGR\""},
    {kVersion, "VERSION", Access::ReadOnly, kVersionValue, nullptr, "register-map version, major in [31:16]"},
    {kCapsArray, "CAPS_ARRAY", Access::ReadOnly, 0, "W | H << 16", "array width and height in cells"},
    {kCapsAdc, "CAPS_ADC", Access::ReadOnly, 0, "B | 2 << 8 | min(D, 255) << 16 | 8 << 24",
     "ADC bits, sample cycles, FIFO depth, cells per CELL_DATA word"},
    {kCapsFeatures, "CAPS_FEATURES", Access::ReadOnly, caps::kFeaturesValue, nullptr,
     "dimensions, feature flags, DAC resolutions"},
    {kCtrl, "CTRL", Access::WriteOnly, 0, nullptr, "commands: at most one bit per write"},
    {kStatus, "STATUS", Access::ReadOnly, status::kReset, nullptr,
     "busy, settled, FIFO state, error summary"},
    {kError, "ERROR", Access::ReadWrite1Clear, 0, nullptr, "sticky PSLVERR causes"},
    {kErrorAddr, "ERROR_ADDR", Access::ReadOnly, 0, nullptr,
     "PADDR of the last transfer that raised PSLVERR"},
    {kIrqEnable, "IRQ_ENABLE", Access::ReadWrite, 0, nullptr, "interrupt enables (bits as IRQ_STATUS)"},
    {kIrqStatus, "IRQ_STATUS", Access::ReadWrite1Clear, 0, nullptr,
     "interrupt flags; irq = |(STATUS & ENABLE)"},
    {kGateDac, "GATE_DAC", Access::ReadWrite, kGateDacReset, nullptr,
     "gate DAC code (channel on-conductance), 1..255"},
    {kClampDac, "CLAMP_DAC", Access::ReadWrite, kClampDacReset, nullptr,
     "clamp DAC code (V_high, the ADC full scale), 1..1023"},
    {kSettleCycles, "SETTLE_CYCLES", Access::ReadWrite, kSettleCyclesReset, nullptr,
     "settle time in clock cycles, 1..2^24-1"},
    {kCapsReadout, "CAPS_READOUT", Access::ReadOnly, 0, "K | D << 16",
     "SAR converters working in parallel (K), burst FIFO depth (D)"},
    {kCellAddr, "CELL_ADDR", Access::ReadWrite, 0, nullptr,
     "linear index of the next cell accessed through CELL_DATA"},
    {kCellData, "CELL_DATA", Access::ReadWrite, 0, nullptr,
     "8 cells of the shadow memory, a kind code a nibble; CELL_ADDR += 8 after each access"},
    {kAdcNode, "ADC_NODE", Access::ReadWrite, 0, nullptr, "node of a single conversion; a write starts it"},
    {kAdcData, "ADC_DATA", Access::ReadOnly, 0, nullptr,
     "result of the last single conversion (waits while busy)"},
    {kBurstOrigin, "BURST_ORIGIN", Access::ReadWrite, 0, nullptr,
     "first corner (x0, y0) of the burst rectangle"},
    {kBurstEnd, "BURST_END", Access::ReadWrite, 0, "(W-1) | (H-1) << 16",
     "last corner (x1, y1) of the burst rectangle, inclusive"},
    {kFifoData, "FIFO_DATA", Access::ReadOnly, 0, nullptr,
     "pops one burst result (waits while a burst fills it)"},
    {kFifoPacked, "FIFO_PACKED", Access::ReadOnly, 0, nullptr,
     "pops two burst results, codes only (waits while a burst fills it)"},
    {kDescNode, "DESC_NODE", Access::ReadWrite, 0, nullptr,
     "centre node of a descent step; a write starts it"},
    {kDescResult, "DESC_RESULT", Access::ReadOnly, 0, nullptr,
     "steepest-descent neighbour (waits while busy)"},
    {kDescCodes, "DESC_CODES", Access::ReadOnly, 0, nullptr,
     "ADC codes of the centre and the chosen neighbour"},
};

inline constexpr Field kFields[] = {
    {kCapsArray, "WIDTH", caps::kWidthLsb, caps::kWidthBits, "array width W (cells along x)"},
    {kCapsArray, "HEIGHT", caps::kHeightLsb, caps::kHeightBits, "array height H (cells along y)"},
    {kCapsAdc, "ADC_BITS", caps::kAdcBitsLsb, 8, "SAR resolution B (6..14)"},
    {kCapsAdc, "SAMPLE_CYCLES", caps::kSampleCyclesLsb, 8, "sample phase of a conversion, cycles"},
    {kCapsAdc, "FIFO_DEPTH", caps::kFifoDepthLsb, 8, "burst FIFO entries, 255 if more (CAPS_READOUT)"},
    {kCapsAdc, "CELLS_PER_WORD", caps::kCellsPerWordLsb, 8, "cells per CELL_DATA word"},
    {kCapsFeatures, "DIMS", caps::kDimsLsb, 8, "array dimensions (2)"},
    {kCapsFeatures, "NEUMANN", caps::kFeatNeumannBit, 1, "Neumann obstacle cells"},
    {kCapsFeatures, "BURST", caps::kFeatBurstBit, 1, "burst readout"},
    {kCapsFeatures, "DESCENT", caps::kFeatDescentBit, 1, "descent step unit"},
    {kCapsFeatures, "FIXED_RING", caps::kFeatFixedRingBit, 1, "border ring hard-wired to V_high"},
    {kCapsFeatures, "SHADOW", caps::kFeatShadowBit, 1, "cell writes wait in a shadow memory for APPLY"},
    {kCapsFeatures, "READOUT", caps::kFeatReadoutBit, 1, "CAPS_READOUT and FIFO_PACKED"},
    {kCapsFeatures, "GATE_DAC_BITS", caps::kGateDacBitsLsb, 8, "gate DAC resolution"},
    {kCapsFeatures, "CLAMP_DAC_BITS", caps::kClampDacBitsLsb, 8, "clamp DAC resolution"},
    {kCtrl, "CLEAR", ctrl::kClearBit, 1, "every cell free, shadow memory and array (1 cycle)"},
    {kCtrl, "SETTLE", ctrl::kSettleBit, 1,
     "APPLY, then a settle of SETTLE_CYCLES cycles; needs a goal cell in the shadow memory"},
    {kCtrl, "BURST", ctrl::kBurstBit, 1, "flush the FIFO and start a burst over BURST_ORIGIN..BURST_END"},
    {kCtrl, "APPLY", ctrl::kApplyBit, 1, "the array takes the shadow memory's cells (1 cycle)"},
    {kStatus, "BUSY", status::kBusyBit, 1, "SETTLING | ADC_BUSY | BURST_ACTIVE | DESCENT_BUSY"},
    {kStatus, "SETTLING", status::kSettlingBit, 1, "settle timer running"},
    {kStatus, "SETTLED", status::kSettledBit, 1,
     "a settle completed and the configuration has not changed since"},
    {kStatus, "ADC_BUSY", status::kAdcBusyBit, 1, "single conversion running"},
    {kStatus, "BURST_ACTIVE", status::kBurstActiveBit, 1, "burst running (conversions left to push)"},
    {kStatus, "DESCENT_BUSY", status::kDescentBusyBit, 1, "descent step running"},
    {kStatus, "GOAL_PRESENT", status::kGoalPresentBit, 1, "the shadow memory holds a goal cell"},
    {kStatus, "ERROR", status::kErrorBit, 1, "ERROR != 0"},
    {kStatus, "FIFO_EMPTY", status::kFifoEmptyBit, 1, "burst FIFO empty"},
    {kStatus, "FIFO_FULL", status::kFifoFullBit, 1, "burst FIFO full (the burst waits)"},
    {kStatus, "PENDING", status::kPendingBit, 1, "cells written since the last APPLY (or CLEAR)"},
    {kStatus, "FIFO_LEVEL", status::kFifoLevelLsb, status::kFifoLevelBits, "entries in the burst FIFO"},
    {kError, "ADDR", error::kAddrBit, 1, "unmapped or unaligned address"},
    {kError, "READ_ONLY", error::kReadOnlyBit, 1, "write to a read-only register"},
    {kError, "CODE", error::kCodeBit, 1,
     "invalid value (reserved bits, kind code, DAC code 0, settle 0, two commands)"},
    {kError, "RANGE", error::kRangeBit, 1, "node, cell or rectangle outside the array"},
    {kError, "BUSY", error::kBusyBit, 1,
     "write to CTRL, a DAC, SETTLE_CYCLES, BURST_*, ADC_NODE or DESC_NODE while BUSY"},
    {kError, "NO_GOAL", error::kNoGoalBit, 1, "CTRL.SETTLE with no goal cell"},
    {kError, "FIFO_EMPTY", error::kFifoEmptyBit, 1,
     "FIFO_DATA or FIFO_PACKED read with the FIFO empty and no burst running"},
    {kIrqStatus, "SETTLED", irq::kSettledBit, 1, "settle completed"},
    {kIrqStatus, "ADC_DONE", irq::kAdcDoneBit, 1, "single conversion completed"},
    {kIrqStatus, "BURST_DONE", irq::kBurstDoneBit, 1, "last burst result pushed into the FIFO"},
    {kIrqStatus, "DESCENT_DONE", irq::kDescentDoneBit, 1, "descent step completed"},
    {kIrqStatus, "ERROR", irq::kErrorBit, 1, "a transfer raised PSLVERR"},
    {kGateDac, "CODE", 0, kGateDacBits, "gate DAC code; 0 is invalid (channels off)"},
    {kClampDac, "CODE", 0, kClampDacBits, "clamp DAC code; 0 is invalid (zero full scale)"},
    {kSettleCycles, "CYCLES", 0, kSettleCycleBits, "settle time; 0 is invalid"},
    {kCapsReadout, "LANES", caps::kLanesLsb, caps::kLanesBits,
     "K: SAR converters; converter x mod K converts the nodes of column x"},
    {kCapsReadout, "FIFO_DEPTH", caps::kReadoutDepthLsb, caps::kReadoutDepthBits, "D: burst FIFO entries"},
    {kCellAddr, "INDEX", cell_addr::kLsb, cell_addr::kBits,
     "x + W * y, < W * H when written; W * H after the last word's access"},
    {kCellData, "CELL0..CELL7", 0, 32, "nibble i: kind code of cell CELL_ADDR + i (bit 3 reserved)"},
    {kAdcNode, "NODE", node::kLsb, node::kBits, "x + W * y, < W * H"},
    {kAdcData, "CODE", adc_data::kCodeLsb, adc_data::kCodeBits, "ADC code, B bits"},
    {kAdcData, "VALID", adc_data::kValidBit, 1, "a single conversion has completed since reset"},
    {kBurstOrigin, "X0", rect::kXLsb, rect::kCoordBits, "< W"},
    {kBurstOrigin, "Y0", rect::kYLsb, rect::kCoordBits, "< H"},
    {kBurstEnd, "X1", rect::kXLsb, rect::kCoordBits, "< W, >= X0 at CTRL.BURST"},
    {kBurstEnd, "Y1", rect::kYLsb, rect::kCoordBits, "< H, >= Y0 at CTRL.BURST"},
    {kFifoData, "CODE", fifo_data::kCodeLsb, 16, "ADC code"},
    {kFifoData, "NODE", fifo_data::kNodeLsb, 16, "node the code belongs to"},
    {kFifoPacked, "CODE0", fifo_packed::kCode0Lsb, fifo_packed::kCodeBits, "ADC code of the older result"},
    {kFifoPacked, "VALID0", fifo_packed::kValid0Bit, 1, "CODE0 holds a result"},
    {kFifoPacked, "CODE1", fifo_packed::kCode1Lsb, fifo_packed::kCodeBits,
     "ADC code of the next result (raster order)"},
    {kFifoPacked, "VALID1", fifo_packed::kValid1Bit, 1,
     "CODE1 holds a result (0: the burst's last result was CODE0)"},
    {kDescNode, "NODE", node::kLsb, node::kBits, "x + W * y, < W * H"},
    {kDescResult, "NEXT", desc::kNextLsb, desc::kNextBits, "chosen neighbour (the centre if NONE)"},
    {kDescResult, "DIR", desc::kDirLsb, desc::kDirBits, "0 -y, 1 -x, 2 +x, 3 +y (ascending index)"},
    {kDescResult, "LOWER", desc::kLowerBit, 1, "chosen neighbour's code < centre's code"},
    {kDescResult, "NONE", desc::kNoneBit, 1, "every neighbour is outside the array or blocked"},
    {kDescResult, "AT_GOAL", desc::kAtGoalBit, 1, "the centre is a goal cell"},
    {kDescResult, "VALID", desc::kValidBit, 1, "a descent step has completed since reset"},
    {kDescCodes, "CENTRE", desc::kCentreCodeLsb, 16, "ADC code of the centre"},
    {kDescCodes, "BEST", desc::kBestCodeLsb, 16, "ADC code of the chosen neighbour"},
};

inline constexpr unsigned kRegisterCount = sizeof(kRegisters) / sizeof(kRegisters[0]);
inline constexpr unsigned kFieldCount = sizeof(kFields) / sizeof(kFields[0]);

/// The register at `offset`, or nullptr for an unmapped address.
constexpr const Register* find_register(std::uint32_t offset) {
  for (const Register& r : kRegisters)
    if (r.offset == offset) return &r;
  return nullptr;
}

// ---- compile-time consistency of the table ----
// (by value, not through find_register's pointer: GCC does not fold pointer comparisons in
// constant expressions under -fsanitize=undefined)
constexpr bool has_register(std::uint32_t offset) {
  for (unsigned i = 0; i < kRegisterCount; ++i)
    if (kRegisters[i].offset == offset) return true;
  return false;
}
constexpr bool offsets_ascending_and_aligned() {
  for (unsigned i = 0; i < kRegisterCount; ++i) {
    if (kRegisters[i].offset % 4 != 0) return false;
    if (i > 0 && kRegisters[i].offset <= kRegisters[i - 1].offset) return false;
  }
  return true;
}
constexpr bool fields_fit_and_do_not_overlap() {
  for (unsigned i = 0; i < kFieldCount; ++i) {
    const Field& f = kFields[i];
    if (f.width == 0 || f.lsb + f.width > 32 || !has_register(f.offset)) return false;
    for (unsigned j = 0; j < i; ++j)
      if (kFields[j].offset == f.offset &&
          (field_mask(kFields[j].lsb, kFields[j].width) & field_mask(f.lsb, f.width)) != 0)
        return false;
  }
  return true;
}
/// OR of the masks of the one-bit fields that kFields gives the register at `offset`.
constexpr std::uint32_t one_bit_fields(std::uint32_t offset) {
  std::uint32_t m = 0;
  for (unsigned i = 0; i < kFieldCount; ++i)
    if (kFields[i].offset == offset && kFields[i].width == 1) m |= bit_mask(kFields[i].lsb);
  return m;
}
/// OR of the masks of every field that kFields gives the register at `offset`.
constexpr std::uint32_t all_fields(std::uint32_t offset) {
  std::uint32_t m = 0;
  for (unsigned i = 0; i < kFieldCount; ++i)
    if (kFields[i].offset == offset) m |= field_mask(kFields[i].lsb, kFields[i].width);
  return m;
}
static_assert(offsets_ascending_and_aligned(), "register offsets must be word-aligned and ascending");
static_assert(fields_fit_and_do_not_overlap(), "register fields must fit their register and not overlap");
static_assert(kCellsPerWord * kCellFieldBits == 32);
// The flag masks and the table name the same bits: a flag added on one side only fails here.
static_assert(one_bit_fields(kCtrl) == ctrl::kMask, "CTRL: kFields and ctrl:: differ");
static_assert(one_bit_fields(kError) == error::kMask, "ERROR: kFields and error:: differ");
static_assert(one_bit_fields(kIrqStatus) == irq::kMask, "IRQ_STATUS: kFields and irq:: differ");
static_assert(one_bit_fields(kStatus) ==
                  (status::kBusy | status::kSettling | status::kSettled | status::kAdcBusy |
                   status::kBurstActive | status::kDescentBusy | status::kGoalPresent | status::kError |
                   status::kFifoEmpty | status::kFifoFull | status::kPending),
              "STATUS: kFields and status:: differ");
static_assert(one_bit_fields(kCapsFeatures) ==
                  (caps::kFeatNeumann | caps::kFeatBurst | caps::kFeatDescent | caps::kFeatFixedRing |
                   caps::kFeatShadow | caps::kFeatReadout),
              "CAPS_FEATURES: kFields and caps::kFeat* differ");
static_assert(one_bit_fields(kFifoPacked) == (fifo_packed::kValid0 | fifo_packed::kValid1),
              "FIFO_PACKED: kFields and fifo_packed:: differ");
static_assert(kMaxAdcBits <= fifo_packed::kCodeBits, "FIFO_PACKED holds every code");
static_assert(fifo_depth(kMaxAdcLanes) < (1u << status::kFifoLevelBits), "STATUS.FIFO_LEVEL holds D");
static_assert(one_bit_fields(kAdcData) == adc_data::kValid, "ADC_DATA: kFields and adc_data:: differ");
static_assert(one_bit_fields(kDescResult) == (desc::kLower | desc::kNone | desc::kAtGoal | desc::kValid),
              "DESC_RESULT: kFields and desc:: differ");
// Fixed values and reset values set only bits the table documents.
static_assert((caps::kFeaturesValue & ~all_fields(kCapsFeatures)) == 0,
              "CAPS_FEATURES sets an undocumented bit");
static_assert((status::kReset & ~all_fields(kStatus)) == 0, "STATUS resets an undocumented bit");

}  // namespace hfgrid::rtl::regmap
