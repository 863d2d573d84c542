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
  // Nothing outside the written windows changed, and the array outputs follow.
  ctx.check(read_cells(ctx) == model, "whole array matches the model");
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

}  // namespace hfgrid::tb
