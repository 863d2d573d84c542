// Cell-configuration memory and array-control scenarios.
#include <algorithm>

#include "tb_scenarios.h"
#include "tb_util.h"

namespace hfgrid::tb {

namespace rm = rtl::regmap;

void scenario_cells(TbContext& ctx) {
  const unsigned n = ctx.cells();
  for (unsigned round = 0; round < 3; ++round) {
    const Cells cells = random_cells(ctx, round == 0 ? 0.0 : 0.5);
    write_cells(ctx, cells);
    ctx.check(rd(ctx, rm::kCellAddr) == n, "CELL_ADDR after a full write");
    const Cells back = read_cells(ctx);
    unsigned wrong = 0;
    for (unsigned i = 0; i < n; ++i) wrong += back[i] != cells[i];
    ctx.check(wrong == 0,
              "round " + std::to_string(round) + ": " + std::to_string(wrong) + " cells read back wrong");
    check_controls(ctx, cells, "round " + std::to_string(round));
    const bool goal = std::any_of(cells.begin(), cells.end(),
                                  [](std::uint8_t c) { return c == cell_kind_code(CellKind::Goal); });
    ctx.check(((rd(ctx, rm::kStatus) & rm::status::kGoalPresent) != 0) == goal, "GOAL_PRESENT");
  }
  // Every kind in every nibble position, and all-Neumann / all-goal arrays.
  for (unsigned k = 0; k < kCellKindCount; ++k) {
    const Cells cells(n, static_cast<std::uint8_t>(k));
    write_cells(ctx, cells);
    ctx.check(read_cells(ctx) == cells, "uniform kind " + std::to_string(k));
    check_controls(ctx, cells, "uniform kind " + std::to_string(k));
  }
  // CTRL.CLEAR resets the array in one transfer.
  write_cells(ctx, random_cells(ctx, 0.2));
  wr(ctx, rm::kCtrl, rm::ctrl::kClear);
  const Cells cleared = read_cells(ctx);
  ctx.check(std::all_of(cleared.begin(), cleared.end(), [](std::uint8_t c) { return c == 0; }),
            "CLEAR: all free");
  check_controls(ctx, cleared, "after CLEAR");
  ctx.check((rd(ctx, rm::kStatus) & rm::status::kGoalPresent) == 0, "CLEAR removes goals");
  // DAC codes reach the analog interface.
  wr(ctx, rm::kGateDac, 0xA5);
  wr(ctx, rm::kClampDac, 0x155);
  ctx.check(ctx.gate_dac() == 0xA5 && ctx.clamp_dac() == 0x155, "DAC codes on the analog interface");
  ctx.check(rd(ctx, rm::kGateDac) == 0xA5 && rd(ctx, rm::kClampDac) == 0x155, "DAC codes read back");
}

void scenario_autoinc(TbContext& ctx) {
  const unsigned n = ctx.cells(), w = ctx.width();
  Cells model(n, 0);
  std::uniform_int_distribution<int> kind(0, kCellKindCount - 1);
  auto random_word = [&] {
    std::uint32_t word = 0;
    for (unsigned i = 0; i < rm::kCellsPerWord; ++i)
      word |= static_cast<std::uint32_t>(kind(ctx.rng)) << (4 * i);
    return word;
  };
  // Unaligned starts: inside a word, 3 cells before a row end, exactly at a row end, the last word.
  const unsigned starts[] = {1, 5, w - 3, w - 1, 2 * w - 4, w * (ctx.height() / 2) - 7, n - 8 - 3, n - 8};
  for (unsigned start : starts) {
    wr(ctx, rm::kCellAddr, start);
    const unsigned words = std::min(3u, (n - start) / rm::kCellsPerWord);
    for (unsigned k = 0; k < words; ++k) {
      const std::uint32_t word = random_word();
      wr(ctx, rm::kCellData, word);
      for (unsigned i = 0; i < rm::kCellsPerWord; ++i)
        model[start + k * rm::kCellsPerWord + i] = static_cast<std::uint8_t>((word >> (4 * i)) & 0xF);
      ctx.check(rd(ctx, rm::kCellAddr) == start + (k + 1) * rm::kCellsPerWord,
                "auto-increment after a write");
    }
    // Read back through the same unaligned window (reads increment too).
    wr(ctx, rm::kCellAddr, start);
    for (unsigned k = 0; k < words; ++k) {
      const std::uint32_t got = rd(ctx, rm::kCellData);
      ctx.check(got == pack_cells(model, start + k * rm::kCellsPerWord),
                "unaligned read-back at " + std::to_string(start + k * rm::kCellsPerWord));
    }
    ctx.check(rd(ctx, rm::kCellAddr) == start + words * rm::kCellsPerWord, "auto-increment after reads");
  }
  // Nothing outside the written windows changed, and the array outputs follow after APPLY.
  ctx.check(read_cells(ctx) == model, "whole array matches the model");
  wr(ctx, rm::kCtrl, rm::ctrl::kApply);
  check_controls(ctx, model, "after unaligned writes");
  // The pointer reaches W * H after the last word; one more access is out of range.
  wr(ctx, rm::kCellAddr, n - 8);
  rd(ctx, rm::kCellData);
  ctx.check(rd(ctx, rm::kCellAddr) == n, "pointer at the end of the array");
  expect_slverr(ctx, false, rm::kCellData, 0, rm::error::kRange, "read past the end");
  ctx.check(rd(ctx, rm::kCellAddr) == n, "a rejected access does not move the pointer");
  wr(ctx, rm::kCellAddr, n - 7);
  expect_slverr(ctx, true, rm::kCellData, 0, rm::error::kRange, "write of a word that would pass the end");
  ctx.check(rd(ctx, rm::kCellAddr) == n - 7, "pointer kept after the rejected write");
  // A rejected word (invalid code) leaves the pointer and the cells alone.
  wr(ctx, rm::kCellAddr, w - 2);
  expect_slverr(ctx, true, rm::kCellData, 0x50000000u, rm::error::kCode, "invalid code in the last nibble");
  ctx.check(rd(ctx, rm::kCellAddr) == w - 2, "pointer kept after an invalid word");
  ctx.check(read_cells(ctx) == model, "cells unchanged after an invalid word");
}

void scenario_shadow(TbContext& ctx) {
  namespace st = rm::status;
  const unsigned n = ctx.cells(), w = ctx.width();
  const auto goal = static_cast<std::uint8_t>(cell_kind_code(CellKind::Goal));
  auto status = [&] { return rd(ctx, rm::kStatus); };
  // A written map waits in the shadow memory: the array keeps the applied one until APPLY.
  Cells a = random_cells(ctx, 0.5);
  a[3] = goal;
  write_cells(ctx, a);
  check_controls(ctx, a, "map A applied");
  ctx.check((status() & st::kPending) == 0, "nothing pending after APPLY");
  Cells b = random_cells(ctx, 0.5);
  for (auto& c : b)
    if (c == goal) c = 0;
  write_cells(ctx, b, false);
  ctx.check(read_cells(ctx) == b, "CELL_DATA reads the shadow memory");
  check_controls(ctx, a, "map B written, not applied: the array still holds A");
  ctx.check((status() & (st::kPending | st::kGoalPresent)) == st::kPending,
            "PENDING set; GOAL_PRESENT follows the shadow (B has no goal)");
  wr(ctx, rm::kCtrl, rm::ctrl::kApply);
  check_controls(ctx, b, "map B applied");
  ctx.check((status() & st::kPending) == 0, "APPLY clears PENDING");
  // The goal flag is a count kept per write: overwrite a goal, half of a word at a time.
  wr(ctx, rm::kCellAddr, w + 5);
  wr(ctx, rm::kCellData, 0x00110000u | goal | (goal << 4));  // goals at w + 5 and w + 6
  ctx.check((status() & st::kGoalPresent) != 0, "two goals written");
  wr(ctx, rm::kCellAddr, w + 6);
  wr(ctx, rm::kCellData, 0);  // the second goal gone, the first still there
  ctx.check((status() & st::kGoalPresent) != 0, "one goal left");
  wr(ctx, rm::kCellAddr, w + 1);
  wr(ctx, rm::kCellData, 0);  // cells w + 1 .. w + 8: the first goal gone too
  ctx.check((status() & st::kGoalPresent) == 0, "no goal left");
  // CTRL.SETTLE applies first: the settle starts with the array holding the shadow's map.
  Cells c = random_cells(ctx, 0.7);
  c[n / 2] = goal;
  write_cells(ctx, c, false);
  check_controls(ctx, b, "map C written (the array still holds B)");
  wr(ctx, rm::kSettleCycles, n + 2000);  // longer than writing the next map (n / 4 cycles)
  wr(ctx, rm::kCtrl, rm::ctrl::kSettle);
  check_controls(ctx, c, "CTRL.SETTLE applied map C");
  ctx.check((status() & (st::kSettling | st::kPending)) == st::kSettling, "settling, nothing pending");
  // While the array settles the next map may be written; it does not reach the array, and APPLY
  // waits for the chip to be idle.
  Cells d = random_cells(ctx, 0.7);
  d[1] = goal;
  write_cells(ctx, d, false);
  ctx.check((status() & (st::kSettling | st::kPending)) == (st::kSettling | st::kPending),
            "map D written while settling");
  expect_slverr(ctx, true, rm::kCtrl, rm::ctrl::kApply, rm::error::kBusy, "CTRL.APPLY while settling");
  check_controls(ctx, c, "the array still holds C while settling");
  wait_idle(ctx, 100000);
  ctx.check((status() & (st::kSettled | st::kPending)) == (st::kSettled | st::kPending),
            "settle of C completed; D pending; shadow writes leave SETTLED set");
  // APPLY with nothing pending changes nothing, SETTLED included; a real change ends SETTLED.
  wr(ctx, rm::kCtrl, rm::ctrl::kApply);
  check_controls(ctx, d, "map D applied");
  ctx.check((status() & st::kSettled) == 0, "applying a new map clears SETTLED");
  wr(ctx, rm::kCtrl, rm::ctrl::kSettle);
  wait_idle(ctx, 100000);
  wr(ctx, rm::kCtrl, rm::ctrl::kApply);
  ctx.check((status() & st::kSettled) != 0, "APPLY with nothing pending keeps SETTLED");
  // CTRL.CLEAR empties both memories at once.
  write_cells(ctx, random_cells(ctx, 0.3), false);
  wr(ctx, rm::kCtrl, rm::ctrl::kClear);
  const Cells cleared = read_cells(ctx);
  ctx.check(std::all_of(cleared.begin(), cleared.end(), [](std::uint8_t k) { return k == 0; }),
            "CLEAR: the shadow memory is free");
  check_controls(ctx, cleared, "CLEAR: the array is free");
  ctx.check((status() & (st::kPending | st::kGoalPresent | st::kSettled)) == 0,
            "CLEAR: nothing pending, no goal, not settled");
}

}  // namespace hfgrid::tb
