// Bus-level scenarios: APB protocol compliance, reset values, interrupts, settle timing, and
// every PSLVERR / bad-input case.
#include <algorithm>

#include "tb_scenarios.h"

#include "tb_util.h"

namespace hfgrid::tb {

namespace rm = rtl::regmap;

namespace {

std::uint32_t expected_reset(TbContext& ctx, const rm::Register& r) {
  switch (r.offset) {  // the configuration-dependent ones, from the testbench's own knowledge
    case rm::kCapsArray: return ctx.width() | (ctx.height() << 16);
    case rm::kCapsAdc:
      return ctx.adc_bits() | (2u << 8) | (std::min(ctx.fifo_depth(), 255u) << 16) | (8u << 24);
    case rm::kCapsReadout: return ctx.adc_lanes() | (ctx.fifo_depth() << 16);
    case rm::kBurstEnd: return (ctx.width() - 1) | ((ctx.height() - 1) << 16);
    default: return r.reset;
  }
}

void check_reset_values(TbContext& ctx, const std::string& when) {
  for (const rm::Register& r : rm::kRegisters) {
    if (r.offset == rm::kFifoData || r.offset == rm::kFifoPacked) continue;  // reading pops; see below
    ctx.check(rd(ctx, r.offset) == expected_reset(ctx, r), when + ": reset value of " + r.name);
  }
  expect_slverr(ctx, false, rm::kFifoData, 0, rm::error::kFifoEmpty, when + ": FIFO_DATA empty after reset");
  expect_slverr(ctx, false, rm::kFifoPacked, 0, rm::error::kFifoEmpty,
                when + ": FIFO_PACKED empty after reset");
  const Cells cells = read_cells(ctx);
  ctx.check(std::all_of(cells.begin(), cells.end(), [](std::uint8_t c) { return c == 0; }),
            when + ": cells free");
  wr(ctx, rm::kCellAddr, 0);
  check_controls(ctx, cells, when);
  ctx.check(ctx.gate_dac() == rm::kGateDacReset && ctx.clamp_dac() == rm::kClampDacReset,
            when + ": DAC ports");
  ctx.check(!ctx.irq(), when + ": irq low");
}

void set_goal(TbContext& ctx, unsigned node) {
  Cells cells(ctx.cells(), 0);
  cells[node] = cell_kind_code(CellKind::Goal);
  write_cells(ctx, cells);
}

}  // namespace

void scenario_reset(TbContext& ctx) {
  check_reset_values(ctx, "power-on");
  // Change everything, start a settle, then reset asynchronously in the middle of it.
  write_cells(ctx, random_cells(ctx, 0.3));
  set_goal(ctx, 5);
  wr(ctx, rm::kGateDac, 0x11);
  wr(ctx, rm::kClampDac, 0x222);
  wr(ctx, rm::kSettleCycles, 5000);
  wr(ctx, rm::kIrqEnable, rm::irq::kMask);
  wr(ctx, rm::kBurstOrigin, 1 | (1u << 16));
  wr(ctx, rm::kCtrl, rm::ctrl::kSettle);
  ctx.check((rd(ctx, rm::kStatus) & rm::status::kSettling) != 0, "settling before reset");
  ctx.async_reset([&] {
    // PRESETn is asynchronous: the outputs are at their reset values before any clock edge.
    const Controls c = chip_controls(ctx);
    ctx.check(std::none_of(c.clamp_lo.begin(), c.clamp_lo.end(), [](bool b) { return b; }),
              "async reset clears clamp_lo without a clock edge");
    ctx.check(ctx.gate_dac() == rm::kGateDacReset, "async reset restores gate_dac without a clock edge");
  });
  check_reset_values(ctx, "after async reset");
}

void scenario_protocol(TbContext& ctx) {
  ApbMaster& apb = ctx.apb();
  const unsigned s = rm::kSampleCycles, b = ctx.adc_bits();
  // Back-to-back transfers: two cycles each, no wait states, every value right.
  rd(ctx, rm::kId);
  const std::uint64_t t0 = ctx.cycle();
  for (unsigned i = 1; i <= 32; ++i) {
    wr(ctx, rm::kGateDac, i);
    ctx.check(apb.last_wait_states() == 0, "write without wait states");
    ctx.check(rd(ctx, rm::kGateDac) == i, "back-to-back read-back");
    ctx.check(rd(ctx, rm::kId) == rm::kIdValue, "back-to-back ID");
  }
  ctx.check(ctx.cycle() - t0 == 2 * 96,
            "96 back-to-back transfers take 192 cycles, took " + std::to_string(ctx.cycle() - t0));
  // Idle cycles between transfers change nothing.
  apb.set_idle_between(3);
  for (unsigned i = 0; i < 8; ++i) {
    wr(ctx, rm::kSettleCycles, 100 + i);
    ctx.check(rd(ctx, rm::kSettleCycles) == 100 + i, "read-back with idle cycles");
  }
  apb.set_idle_between(0);
  // Wait states: ADC_DATA read right after ADC_NODE waits for the conversion (S + B cycles).
  ctx.analog().node_volt[3] = ctx.analog().boundary_volt(5, b);
  wr(ctx, rm::kAdcNode, 3);
  std::uint32_t d = rd(ctx, rm::kAdcData);
  ctx.check(apb.last_wait_states() == s + b, "ADC_DATA wait states " +
                                                 std::to_string(apb.last_wait_states()) +
                                                 ", expected S + B = " + std::to_string(s + b));
  ctx.check(d == (5u | rm::adc_data::kValid), "ADC_DATA after wait states: " + hex(d));
  for (unsigned idle : {1u, 4u, s + b}) {
    wr(ctx, rm::kAdcNode, 3);
    apb.idle(idle);
    d = rd(ctx, rm::kAdcData);
    ctx.check(apb.last_wait_states() == s + b - idle,
              "ADC_DATA wait states after " + std::to_string(idle) + " idle cycles");
    ctx.check(d == (5u | rm::adc_data::kValid), "ADC_DATA value after idle cycles");
  }
  // FIFO_DATA read right after CTRL.BURST waits for the first result (S + B + 1 cycles).
  wr(ctx, rm::kBurstOrigin, 3);
  wr(ctx, rm::kBurstEnd, 3);
  wr(ctx, rm::kCtrl, rm::ctrl::kBurst);
  d = rd(ctx, rm::kFifoData);
  ctx.check(apb.last_wait_states() == s + b + 1,
            "FIFO_DATA wait states " + std::to_string(apb.last_wait_states()));
  ctx.check(d == (5u | (3u << 16)), "FIFO_DATA after wait states: " + hex(d));
  // DESC_RESULT waits for the step: 5 conversions of S + B + 2 cycles (centre away from the edge).
  const unsigned centre = ctx.width() + 1;
  wr(ctx, rm::kDescNode, centre);
  rd(ctx, rm::kDescResult);
  ctx.check(apb.last_wait_states() == 5 * (s + b + 2) - 1,
            "DESC_RESULT wait states (inner node) " + std::to_string(apb.last_wait_states()));
  wr(ctx, rm::kDescNode, 0);  // corner: two neighbours outside, skipped in one cycle each
  rd(ctx, rm::kDescResult);
  ctx.check(apb.last_wait_states() == 3 * (s + b + 2) + 2 - 1,
            "DESC_RESULT wait states (corner) " + std::to_string(apb.last_wait_states()));
  // An access phase without a setup phase is not a transfer: it must have no effect.
  const std::uint32_t gate = rd(ctx, rm::kGateDac);
  apb.access_without_setup(true, rm::kGateDac, gate ^ 0x40);
  ctx.check(rd(ctx, rm::kGateDac) == gate, "access without setup phase ignored");
  ctx.check(rd(ctx, rm::kError) == 0, "access without setup raises no error");

  // Every PSLVERR cause, with ERROR, ERROR_ADDR and IRQ_STATUS.ERROR.
  namespace er = rm::error;
  const unsigned n = ctx.cells();
  expect_slverr(ctx, false, 0x03C, 0, er::kAddr, "read of an unmapped address");
  expect_slverr(ctx, true, 0x07C, 1, er::kAddr, "write to an unmapped address");
  expect_slverr(ctx, false, 0x1000, 0, er::kAddr, "read beyond the register window");
  expect_slverr(ctx, true, 0xFFFFFFFCu, 0, er::kAddr, "write at the top of the address space");
  expect_slverr(ctx, false, rm::kGateDac + 2, 0, er::kAddr, "unaligned read");
  expect_slverr(ctx, true, rm::kGateDac + 1, 5, er::kAddr, "unaligned write");
  for (const rm::Register& r : rm::kRegisters)
    if (r.access == rm::Access::ReadOnly)
      expect_slverr(ctx, true, r.offset, 0, er::kReadOnly, std::string("write to read-only ") + r.name);
  expect_slverr(ctx, true, rm::kCtrl, 1u << 4, er::kCode, "CTRL reserved bit");
  expect_slverr(ctx, true, rm::kCtrl, rm::ctrl::kClear | rm::ctrl::kBurst, er::kCode, "CTRL two commands");
  expect_slverr(ctx, true, rm::kCellData, 0x5u << 12, er::kCode, "cell kind code 5");
  expect_slverr(ctx, true, rm::kCellData, 0x8u, er::kCode, "cell nibble reserved bit");
  expect_slverr(ctx, true, rm::kGateDac, 0, er::kCode, "GATE_DAC 0");
  expect_slverr(ctx, true, rm::kGateDac, 256, er::kCode, "GATE_DAC 256");
  expect_slverr(ctx, true, rm::kClampDac, 0, er::kCode, "CLAMP_DAC 0");
  expect_slverr(ctx, true, rm::kClampDac, 1024, er::kCode, "CLAMP_DAC 1024");
  expect_slverr(ctx, true, rm::kSettleCycles, 0, er::kCode, "SETTLE_CYCLES 0");
  expect_slverr(ctx, true, rm::kSettleCycles, 1u << 24, er::kCode, "SETTLE_CYCLES 2^24");
  expect_slverr(ctx, true, rm::kIrqEnable, 1u << 5, er::kCode, "IRQ_ENABLE reserved bit");
  expect_slverr(ctx, true, rm::kIrqStatus, 1u << 7, er::kCode, "IRQ_STATUS reserved bit");
  expect_slverr(ctx, true, rm::kError, 1u << 7, er::kCode, "ERROR reserved bit");
  expect_slverr(ctx, true, rm::kCellAddr, n, er::kRange, "CELL_ADDR = W * H");
  wr(ctx, rm::kCellAddr, n - 4);
  expect_slverr(ctx, false, rm::kCellData, 0, er::kRange, "CELL_DATA read past the last cell");
  expect_slverr(ctx, true, rm::kCellData, 0, er::kRange, "CELL_DATA write past the last cell");
  expect_slverr(ctx, true, rm::kAdcNode, n, er::kRange, "ADC_NODE = W * H");
  expect_slverr(ctx, true, rm::kDescNode, n, er::kRange, "DESC_NODE = W * H");
  expect_slverr(ctx, true, rm::kBurstOrigin, ctx.width(), er::kRange, "BURST_ORIGIN x = W");
  expect_slverr(ctx, true, rm::kBurstEnd, ctx.height() << 16, er::kRange, "BURST_END y = H");
  wr(ctx, rm::kBurstOrigin, 4);
  wr(ctx, rm::kBurstEnd, 3 | (5u << 16));
  expect_slverr(ctx, true, rm::kCtrl, rm::ctrl::kBurst, er::kRange, "CTRL.BURST with x0 > x1");
  wr(ctx, rm::kCellAddr, 0);
  write_cells(ctx, Cells(n, 0));
  expect_slverr(ctx, true, rm::kCtrl, rm::ctrl::kSettle, er::kNoGoal, "CTRL.SETTLE without a goal");
  expect_slverr(ctx, false, rm::kFifoData, 0, er::kFifoEmpty, "FIFO_DATA read with the FIFO empty");
  set_goal(ctx, 0);
  wr(ctx, rm::kSettleCycles, 400);
  wr(ctx, rm::kCtrl, rm::ctrl::kSettle);
  expect_slverr(ctx, true, rm::kCtrl, rm::ctrl::kApply, er::kBusy, "CTRL.APPLY while settling");
  expect_slverr(ctx, true, rm::kAdcNode, 0, er::kBusy, "ADC_NODE while settling");
  wait_idle(ctx);
}

void scenario_irq(TbContext& ctx) {
  namespace ir = rm::irq;
  set_goal(ctx, ctx.cells() / 2);
  // Settle timing: busy for exactly SETTLE_CYCLES cycles; SETTLED (and irq) one cycle later.
  for (unsigned cycles : {1u, 2u, 37u, 300u}) {
    wr(ctx, rm::kIrqEnable, ir::kSettled);
    wr(ctx, rm::kSettleCycles, cycles);
    wr(ctx, rm::kCtrl, rm::ctrl::kSettle);
    const std::uint64_t t0 = ctx.cycle();  // the edge that completed the write
    ctx.check(!ctx.irq(), "irq low at settle start");
    unsigned rise = 0;
    for (unsigned i = 1; i <= cycles + 5; ++i) {
      ctx.wait_cycles(1);
      if (ctx.irq()) {
        rise = static_cast<unsigned>(ctx.cycle() - t0);
        break;
      }
    }
    ctx.check(rise == cycles + 1, "irq rises SETTLE_CYCLES + 1 edges after the start (" +
                                      std::to_string(cycles) + "): " + std::to_string(rise));
    const std::uint32_t st = rd(ctx, rm::kStatus);
    ctx.check((st & rm::status::kSettled) != 0 && (st & rm::status::kBusy) == 0, "SETTLED after settle");
    ctx.check(rd(ctx, rm::kIrqStatus) == ir::kSettled, "IRQ_STATUS.SETTLED");
    wr(ctx, rm::kIrqStatus, ir::kSettled);
    ctx.check(!ctx.irq() && rd(ctx, rm::kIrqStatus) == 0, "irq cleared by W1C");
  }
  // A configuration change ends SETTLED.
  wr(ctx, rm::kGateDac, 0x90);
  ctx.check((rd(ctx, rm::kStatus) & rm::status::kSettled) == 0, "gate DAC write clears SETTLED");
  // Each source; with its enable off the flag sets but the line stays low; enabling raises it.
  wr(ctx, rm::kIrqEnable, 0);
  wr(ctx, rm::kAdcNode, 1);
  wait_idle(ctx);
  ctx.check(rd(ctx, rm::kIrqStatus) == ir::kAdcDone && !ctx.irq(), "ADC_DONE flag, line masked");
  wr(ctx, rm::kIrqEnable, ir::kAdcDone);
  ctx.check(ctx.irq(), "enabling ADC_DONE raises irq");
  wr(ctx, rm::kBurstOrigin, 0);
  wr(ctx, rm::kBurstEnd, 1);
  wr(ctx, rm::kCtrl, rm::ctrl::kBurst);
  wait_idle(ctx);
  ctx.check(rd(ctx, rm::kIrqStatus) == (ir::kAdcDone | ir::kBurstDone), "BURST_DONE flag");
  wr(ctx, rm::kIrqStatus, ir::kAdcDone);
  ctx.check(!ctx.irq() && rd(ctx, rm::kIrqStatus) == ir::kBurstDone, "clearing one flag keeps the other");
  wr(ctx, rm::kIrqEnable, ir::kBurstDone | ir::kDescentDone);
  ctx.check(ctx.irq(), "BURST_DONE enabled");
  wr(ctx, rm::kIrqStatus, ir::kBurstDone);
  ctx.check(!ctx.irq(), "BURST_DONE cleared");
  rd(ctx, rm::kFifoData), rd(ctx, rm::kFifoData);
  wr(ctx, rm::kDescNode, 0);
  rd(ctx, rm::kDescResult);
  ctx.check(rd(ctx, rm::kIrqStatus) == ir::kDescentDone && ctx.irq(), "DESCENT_DONE");
  wr(ctx, rm::kIrqStatus, ir::kDescentDone);
  wr(ctx, rm::kIrqEnable, ir::kError);
  ctx.check(ctx.bus().read(0x03C).status == rtl::BusStatus::SlaveError, "error transfer");
  ctx.check(rd(ctx, rm::kIrqStatus) == ir::kError && ctx.irq(), "ERROR interrupt");
  wr(ctx, rm::kIrqStatus, ir::kError);
  wr(ctx, rm::kError, rm::error::kAddr);
  ctx.check(!ctx.irq() && rd(ctx, rm::kIrqStatus) == 0 && rd(ctx, rm::kError) == 0, "all cleared");
}

void scenario_bad_input(TbContext& ctx) {
  namespace er = rm::error;
  const unsigned n = ctx.cells(), w = ctx.width(), h = ctx.height();
  Cells cells = random_cells(ctx, 0.6);
  cells[n / 3] = cell_kind_code(CellKind::Goal);
  write_cells(ctx, cells);
  wr(ctx, rm::kCellAddr, 16);
  wr(ctx, rm::kBurstOrigin, 1 | (2u << 16));
  wr(ctx, rm::kBurstEnd, 3 | (4u << 16));
  wr(ctx, rm::kIrqEnable, rm::irq::kSettled);
  const Snapshot before = snapshot(ctx);

  struct Case {
    bool write;
    std::uint32_t addr, data, error;
    const char* what;
  };
  const Case cases[] = {
      {true, 0x03C, 1, er::kAddr, "illegal address"},
      {false, 0x2000, 0, er::kAddr, "illegal address (read)"},
      {true, rm::kCellData + 2, 0, er::kAddr, "unaligned cell write"},
      {true, rm::kStatus, 0xFFFFFFFFu, er::kReadOnly, "write to STATUS"},
      {true, rm::kCellAddr, n, er::kRange, "cell index out of range"},
      {true, rm::kCellAddr, 0x20000u, er::kRange, "cell index beyond the 17-bit field"},
      {true, rm::kAdcNode, n + 7, er::kRange, "node index out of range"},
      {true, rm::kDescNode, n + 1, er::kRange, "descent node out of range"},
      {true, rm::kBurstOrigin, w | ((h - 1) << 16), er::kRange, "rectangle x outside"},
      {true, rm::kBurstEnd, (w - 1) | (h << 16), er::kRange, "rectangle y outside"},
      {true, rm::kCellData, 0x11111117u, er::kCode, "invalid kind code 7 in nibble 0"},
      {true, rm::kCellData, 0x61111111u, er::kCode, "invalid kind code 6 in nibble 7"},
      {true, rm::kCellData, 0x00090000u, er::kCode, "reserved nibble bit"},
      {true, rm::kGateDac, 0, er::kCode, "gate DAC code 0"},
      {true, rm::kClampDac, 0x400, er::kCode, "clamp DAC code too wide"},
      {true, rm::kSettleCycles, 0, er::kCode, "settle time 0"},
      {true, rm::kCtrl, 0x6, er::kCode, "two commands at once"},
      {true, rm::kCtrl, 0x80000000u, er::kCode, "reserved command bit"},
  };
  for (const Case& c : cases) {
    expect_slverr(ctx, c.write, c.addr, c.data, c.error, c.what);
    ctx.check(snapshot(ctx) == before, std::string(c.what) + ": configuration unchanged");
    ctx.check(rd(ctx, rm::kId) == rm::kIdValue, std::string(c.what) + ": chip still answers");
  }
  // A start with no goal programmed.
  Cells no_goal = cells;
  for (auto& c : no_goal)
    if (c == cell_kind_code(CellKind::Goal)) c = 0;
  write_cells(ctx, no_goal);
  wr(ctx, rm::kCellAddr, 16);
  const Snapshot no_goal_state = snapshot(ctx);
  expect_slverr(ctx, true, rm::kCtrl, rm::ctrl::kSettle, er::kNoGoal, "settle with no goal");
  ctx.check(snapshot(ctx) == no_goal_state, "no goal: configuration unchanged");
  ctx.check((rd(ctx, rm::kStatus) & rm::status::kSettling) == 0, "no goal: no settle started");
  write_cells(ctx, cells);
  wr(ctx, rm::kCellAddr, 16);

  // Writes while busy: during a settle, a burst and a descent step.
  auto busy_cases = [&](const char* phase) {
    const Case busy[] = {
        {true, rm::kCtrl, rm::ctrl::kClear, er::kBusy, "CTRL.CLEAR"},
        {true, rm::kCtrl, rm::ctrl::kApply, er::kBusy, "CTRL.APPLY"},
        {true, rm::kCtrl, rm::ctrl::kSettle, er::kBusy, "CTRL.SETTLE"},
        {true, rm::kCtrl, rm::ctrl::kBurst, er::kBusy, "CTRL.BURST"},
        {true, rm::kGateDac, 7, er::kBusy, "GATE_DAC"},
        {true, rm::kClampDac, 7, er::kBusy, "CLAMP_DAC"},
        {true, rm::kSettleCycles, 7, er::kBusy, "SETTLE_CYCLES"},
        {true, rm::kAdcNode, 1, er::kBusy, "ADC_NODE"},
        {true, rm::kDescNode, 1, er::kBusy, "DESC_NODE"},
        {true, rm::kBurstOrigin, 0, er::kBusy, "BURST_ORIGIN"},
        {true, rm::kBurstEnd, 0, er::kBusy, "BURST_END"},
    };
    for (const Case& c : busy) {
      const std::string what = std::string(c.what) + " while " + phase;
      ctx.check((rd(ctx, rm::kStatus) & rm::status::kBusy) != 0, what + ": chip busy");
      expect_slverr(ctx, c.write, c.addr, c.data, c.error, what);
    }
  };
  wr(ctx, rm::kSettleCycles, 100000);
  const Snapshot settle_state = snapshot(ctx);
  wr(ctx, rm::kCtrl, rm::ctrl::kSettle);
  busy_cases("settling");
  Snapshot during = snapshot(ctx);
  ctx.check(during.cells == settle_state.cells && during.controls == settle_state.controls &&
                during.gate == settle_state.gate && during.clamp == settle_state.clamp,
            "busy (settle): configuration unchanged");
  wait_idle(ctx, 1000000);
  ctx.check((rd(ctx, rm::kStatus) & rm::status::kSettled) != 0, "settle completed after the rejected writes");
  wr(ctx, rm::kBurstOrigin, 0);
  wr(ctx, rm::kBurstEnd, (w - 1) | ((h - 1) << 16));
  wr(ctx, rm::kCtrl, rm::ctrl::kBurst);
  ctx.wait_cycles(3 * (rm::kFifoDepth + 2) *
                  (rm::kSampleCycles + ctx.adc_bits() + 1));  // FIFO full, burst stalled
  busy_cases("a burst is stalled on a full FIFO");
  for (unsigned i = 0; i < n; ++i) rd(ctx, rm::kFifoData);
  ctx.check((rd(ctx, rm::kStatus) & rm::status::kBusy) == 0, "burst drained");
  wr(ctx, rm::kDescNode, w + 1);
  ctx.check((rd(ctx, rm::kStatus) & rm::status::kDescentBusy) != 0, "descent running");
  expect_slverr(ctx, true, rm::kCtrl, rm::ctrl::kApply, er::kBusy, "CTRL.APPLY while descending");
  rd(ctx, rm::kDescResult);
  during = snapshot(ctx);
  ctx.check(during.cells == cells && during.controls == settle_state.controls,
            "busy cases: configuration unchanged");
  // Still answers normally: a full write/read-back works.
  wr(ctx, rm::kGateDac, 0x33);
  ctx.check(rd(ctx, rm::kGateDac) == 0x33 && ctx.gate_dac() == 0x33, "normal write after the bad inputs");
  const Cells fresh = random_cells(ctx, 0.5);
  write_cells(ctx, fresh);
  ctx.check(read_cells(ctx) == fresh, "cell memory works after the bad inputs");
}

}  // namespace hfgrid::tb
