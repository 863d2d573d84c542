// The cell-kind codes as the chip's logic sees them, derived from the one table of cell codes
// (hfgrid/core/cell_kind.h). Nothing here restates a code: every set of codes below is computed
// from CellKind and its predicates, so the chip follows that table if it changes.
// No SystemC in this header.
#pragma once

#include <cstdint>

#include "hfgrid/core/cell_kind.h"
#include "hfgrid/rtl/register_map.h"

namespace hfgrid::rtl {

/// Bits needed to hold every value in [0, max_value] (at least 1).
constexpr unsigned bits_for(std::uint32_t max_value) {
  unsigned bits = 1;
  while (bits < 32 && (max_value >> bits) != 0) ++bits;
  return bits;
}

/// Width of a stored cell code (3 for the five kinds).
inline constexpr unsigned kCellCodeBits = bits_for(kCellKindCount - 1u);
static_assert(kCellCodeBits < regmap::kCellFieldBits, "a cell code plus its reserved bit must fit a nibble");

/// The set of codes whose kind satisfies `pred`, as a bit mask indexed by code.
template <typename Pred>
constexpr std::uint32_t code_set(Pred pred) {
  std::uint32_t mask = 0;
  for (unsigned code = 0; code < kCellKindCount; ++code)
    if (pred(static_cast<CellKind>(code))) mask |= 1u << code;
  return mask;
}

/// Codes accepted in CELL_DATA.
inline constexpr std::uint32_t kValidCodes = code_set([](CellKind) { return true; });
/// Cells clamped to V_high: Dirichlet obstacles and sources (the clamped kinds other than goals;
/// Connolly & Grupen 1993 §3.2 hold obstacles at 1, §3.1.2 sources at 1).
inline constexpr std::uint32_t kClampHighCodes =
    code_set([](CellKind k) { return is_clamped(k) && k != CellKind::Goal; });
/// Cells clamped to ground: goals (potential 0).
inline constexpr std::uint32_t kClampLowCodes = code_set([](CellKind k) { return k == CellKind::Goal; });
/// Cells whose every channel is off (no flux across their faces).
inline constexpr std::uint32_t kNeumannCodes =
    code_set([](CellKind k) { return k == CellKind::NeumannObstacle; });
/// Cells a path may not enter; the descent unit never chooses them.
inline constexpr std::uint32_t kBlockedCodes = code_set([](CellKind k) { return is_blocked(k); });
inline constexpr std::uint32_t kGoalCodes = kClampLowCodes;
inline constexpr std::uint32_t kFreeCode = cell_kind_code(CellKind::Free);
static_assert(kFreeCode == 0, "the cleared cell memory (all zeros) must read as free cells");
static_assert((kClampHighCodes & kClampLowCodes) == 0);

constexpr bool code_in(std::uint32_t set, std::uint32_t code) {
  return code < 32 && ((set >> code) & 1u) != 0;
}

}  // namespace hfgrid::rtl
