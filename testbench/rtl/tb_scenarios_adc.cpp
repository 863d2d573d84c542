// ADC, burst readout and descent-unit scenarios, against the ideal comparator model
// (analog_model.h) and the testbench's software references (tb_util.h).
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <iostream>

#include "tb_scenarios.h"
#include "tb_util.h"

namespace hfgrid::tb {

namespace rm = rtl::regmap;

namespace {

unsigned convert(TbContext& ctx, unsigned node) {
  wr(ctx, rm::kAdcNode, node);
  const std::uint32_t d = rd(ctx, rm::kAdcData);
  ctx.check((d & rm::adc_data::kValid) != 0, "ADC_DATA.VALID");
  return d & 0xFFFFu;
}

void set_random_voltages(TbContext& ctx, double lo_volt, double hi_volt) {
  std::uniform_real_distribution<double> u(lo_volt, hi_volt);
  for (double& v : ctx.analog().node_volt) v = u(ctx.rng);
}

std::vector<unsigned> reference_codes(TbContext& ctx) {
  std::vector<unsigned> codes;
  for (double v : ctx.analog().node_volt)
    codes.push_back(ideal_code(v, ctx.analog().v_high_volt(), ctx.adc_bits()));
  return codes;
}

}  // namespace

void scenario_adc(TbContext& ctx) {
  AnalogState& an = ctx.analog();
  const unsigned b = ctx.adc_bits(), full = 1u << b, n = ctx.cells();
  std::uniform_int_distribution<unsigned> pick(0, n - 1);
  unsigned wrong = 0, first_wrong = 0;
  // Ramp: the middle of every code.
  for (unsigned k = 0; k < full; ++k) {
    const unsigned node = pick(ctx.rng);
    an.node_volt[node] = (an.boundary_volt(k, b) + an.boundary_volt(k + 1, b)) / 2;
    const std::size_t before = an.samples.size();
    const unsigned code = convert(ctx, node);
    if (code != k && wrong++ == 0) first_wrong = k;
    ctx.check(an.samples.size() == before + 1 && an.samples.back().node == node,
              "one sample of the right node");
    ctx.check(an.samples.back().cycles == rm::kSampleCycles, "sample phase of kSampleCycles cycles");
  }
  ctx.check(wrong == 0,
            "ramp: " + std::to_string(wrong) + " codes wrong, first at " + std::to_string(first_wrong));
  // Code boundaries: exactly on the boundary of code k gives k, one ulp below gives k - 1.
  wrong = 0;
  for (unsigned k = 1; k < full; ++k) {
    const unsigned node = pick(ctx.rng);
    const double v = an.boundary_volt(k, b);
    an.node_volt[node] = v;
    if (convert(ctx, node) != k) ++wrong;
    an.node_volt[node] = std::nextafter(v, -1.0);
    if (convert(ctx, node) != k - 1) ++wrong;
  }
  ctx.check(wrong == 0, "code boundaries: " + std::to_string(wrong) + " wrong");
  // Out of range: clipped to 0 and 2^B - 1.
  an.node_volt[0] = -0.2;
  ctx.check(convert(ctx, 0) == 0, "negative input -> 0");
  an.node_volt[0] = an.v_high_volt();
  ctx.check(convert(ctx, 0) == full - 1, "V_high -> full code");
  an.node_volt[0] = 3 * an.v_high_volt();
  ctx.check(convert(ctx, 0) == full - 1, "above V_high -> full code");
  // The clamp DAC sets the full scale: half the clamp code, twice the code.
  an.node_volt[n - 1] = 0.3 * kVrefVolt;
  const unsigned c_full = convert(ctx, n - 1);
  ctx.check(c_full == ideal_code(0.3, an.v_high_volt(), b), "code at the reset clamp DAC");
  wr(ctx, rm::kClampDac, 512);
  ctx.wait_cycles(1);  // the clamp DAC output (and the model's V_high) follows on this edge
  const unsigned c_half = convert(ctx, n - 1);
  ctx.check(c_half == ideal_code(0.3, an.v_high_volt(), b), "code at clamp DAC 512");
  ctx.check(c_half + 2 >= 2 * c_full && c_half <= 2 * c_full + 2, "halving V_high doubles the code");
  wr(ctx, rm::kClampDac, rm::kClampDacReset);
  ctx.wait_cycles(1);
  // Random voltages at random nodes.
  set_random_voltages(ctx, -0.05, 1.05 * an.v_high_volt());
  const std::vector<unsigned> ref = reference_codes(ctx);
  wrong = 0;
  for (unsigned i = 0; i < 200; ++i) {
    const unsigned node = pick(ctx.rng);
    if (convert(ctx, node) != ref[node]) ++wrong;
  }
  ctx.check(wrong == 0, "random voltages: " + std::to_string(wrong) + " wrong");
  ctx.check((rd(ctx, rm::kIrqStatus) & rm::irq::kAdcDone) != 0, "ADC_DONE raised");
}

void scenario_burst(TbContext& ctx) {
  AnalogState& an = ctx.analog();
  const unsigned w = ctx.width(), h = ctx.height(), b = ctx.adc_bits();
  set_random_voltages(ctx, 0.0, an.v_high_volt());
  const std::vector<unsigned> ref = reference_codes(ctx);
  struct Rect {
    unsigned x0, y0, x1, y1;
  };
  std::vector<Rect> rects = {
      {0, 0, w - 1, h - 1}, {3, 2, 3, 2}, {0, 5, w - 1, 5}, {7, 0, 7, h - 1}, {w - 2, h - 3, w - 1, h - 1}};
  std::uniform_int_distribution<unsigned> ux(0, w - 1), uy(0, h - 1);
  for (int i = 0; i < 5; ++i) {
    unsigned x0 = ux(ctx.rng), x1 = ux(ctx.rng), y0 = uy(ctx.rng), y1 = uy(ctx.rng);
    rects.push_back({std::min(x0, x1), std::min(y0, y1), std::max(x0, x1), std::max(y0, y1)});
  }
  for (const Rect& r : rects) {
    const std::string what = "rect (" + std::to_string(r.x0) + "," + std::to_string(r.y0) + ")-(" +
                             std::to_string(r.x1) + "," + std::to_string(r.y1) + ")";
    wr(ctx, rm::kIrqStatus, rm::irq::kMask);
    wr(ctx, rm::kBurstOrigin, r.x0 | (r.y0 << 16));
    wr(ctx, rm::kBurstEnd, r.x1 | (r.y1 << 16));
    const std::size_t first_sample = an.samples.size();
    wr(ctx, rm::kCtrl, rm::ctrl::kBurst);
    unsigned wrong_order = 0, wrong_code = 0;
    std::vector<unsigned> order;
    for (unsigned y = r.y0; y <= r.y1; ++y)
      for (unsigned x = r.x0; x <= r.x1; ++x) order.push_back(x + w * y);
    for (unsigned node : order) {
      const std::uint32_t d = rd(ctx, rm::kFifoData);
      if ((d >> 16) != node) ++wrong_order;
      if ((d & 0xFFFFu) != ref[node]) ++wrong_code;
    }
    ctx.check(wrong_order == 0, what + ": " + std::to_string(wrong_order) + " results out of raster order");
    ctx.check(wrong_code == 0, what + ": " + std::to_string(wrong_code) + " codes wrong");
    // The analog side saw the same order in rounds of up to K consecutive nodes of a row, all of
    // a round sampled together; one converter: one conversion every S + B + 1 cycles, K
    // converters: rounds at least that far apart (the FIFO may hold the next one back).
    ctx.check(an.samples.size() - first_sample == order.size(), what + ": one sample per node");
    std::vector<SampleRecord> seen(an.samples.begin() + static_cast<std::ptrdiff_t>(first_sample),
                                   an.samples.end());
    std::stable_sort(seen.begin(), seen.end(), [](const SampleRecord& a, const SampleRecord& c) {
      return a.start != c.start ? a.start < c.start : a.node < c.node;
    });
    const unsigned k = ctx.adc_lanes(), period = rm::kSampleCycles + b + 1;
    unsigned bad_spacing = 0, bad_node = 0, bad_round = 0;
    std::size_t i = 0;
    std::uint64_t prev_start = 0;
    for (unsigned y = r.y0; y <= r.y1; ++y)
      for (unsigned x = r.x0; x <= r.x1; x += k) {
        const unsigned n = std::min(k, r.x1 - x + 1);
        for (unsigned j = 0; j < n && i + j < seen.size(); ++j) {
          if (seen[i + j].node != order[i + j]) ++bad_node;
          if (seen[i + j].start != seen[i].start) ++bad_round;
        }
        if (i > 0 && i < seen.size()) {
          const std::uint64_t gap = seen[i].start - prev_start;
          if (k == 1 ? gap != period : gap < period) ++bad_spacing;
        }
        if (i < seen.size()) prev_start = seen[i].start;
        i += n;
      }
    ctx.check(bad_node == 0, what + ": mux order");
    ctx.check(bad_round == 0, what + ": " + std::to_string(bad_round) + " conversions not with their round");
    ctx.check(bad_spacing == 0, what + ": " + std::to_string(bad_spacing) + " rounds not S + B + 1 apart" +
                                    (k == 1 ? "" : " or more"));
    const std::uint32_t st = rd(ctx, rm::kStatus);
    ctx.check((st & rm::status::kBurstActive) == 0 && (st & rm::status::kFifoEmpty) != 0,
              what + ": done, FIFO empty");
    ctx.check((rd(ctx, rm::kIrqStatus) & rm::irq::kBurstDone) != 0, what + ": BURST_DONE");
    expect_slverr(ctx, false, rm::kFifoData, 0, rm::error::kFifoEmpty, what + ": read past the end");
  }
  // Back-pressure: a host that does not read stalls the burst when the FIFO is full.
  wr(ctx, rm::kBurstOrigin, 0);
  wr(ctx, rm::kBurstEnd, (w - 1) | ((h - 1) << 16));
  const std::size_t first_sample = an.samples.size();
  wr(ctx, rm::kCtrl, rm::ctrl::kBurst);
  const unsigned depth = ctx.fifo_depth();
  ctx.wait_cycles(4 * (depth / ctx.adc_lanes() + 1) * (rm::kSampleCycles + b + 1));
  std::uint32_t st = rd(ctx, rm::kStatus);
  ctx.check((st & rm::status::kFifoFull) != 0 && ((st >> 16) & 0xFFFFu) == depth,
            "FIFO full, level " + std::to_string(depth));
  ctx.check((st & rm::status::kBurstActive) != 0, "burst still active while stalled");
  ctx.check(an.samples.size() - first_sample == depth, "no conversion without room in the FIFO");
  unsigned wrong = 0;
  ctx.apb().set_idle_between(5);  // a slow reader: the burst alternates between full and not
  for (unsigned node = 0; node < w * h; ++node) {
    const std::uint32_t d = rd(ctx, rm::kFifoData);
    if ((d >> 16) != node || (d & 0xFFFFu) != ref[node]) ++wrong;
    if (node % 97 == 0) ctx.wait_cycles(200);
  }
  ctx.apb().set_idle_between(0);
  ctx.check(wrong == 0, "slow reader: " + std::to_string(wrong) + " results lost or wrong");
  ctx.check(an.samples.size() - first_sample == w * h, "each node converted once");
  // A new burst flushes what an earlier one left in the FIFO.
  wr(ctx, rm::kBurstOrigin, 0);
  wr(ctx, rm::kBurstEnd, 3);
  wr(ctx, rm::kCtrl, rm::ctrl::kBurst);
  wait_idle(ctx);
  wr(ctx, rm::kBurstOrigin, 5 | (1u << 16));
  wr(ctx, rm::kBurstEnd, 5 | (1u << 16));
  wr(ctx, rm::kCtrl, rm::ctrl::kBurst);
  const std::uint32_t d = rd(ctx, rm::kFifoData);
  ctx.check((d >> 16) == 5 + w && (d & 0xFFFFu) == ref[5 + w], "new burst flushed the FIFO");
  expect_slverr(ctx, false, rm::kFifoData, 0, rm::error::kFifoEmpty, "flushed FIFO holds one entry");
}

void scenario_packed(TbContext& ctx) {
  AnalogState& an = ctx.analog();
  namespace fp = rm::fifo_packed;
  const unsigned w = ctx.width(), h = ctx.height(), b = ctx.adc_bits(), k = ctx.adc_lanes();
  // What the chip says it has.
  const std::uint32_t caps = rd(ctx, rm::kCapsReadout);
  ctx.check((caps & 0xFFFFu) == k && (caps >> 16) == ctx.fifo_depth(),
            "CAPS_READOUT = K | D << 16: " + hex(caps));
  ctx.check((rd(ctx, rm::kCapsFeatures) & rm::caps::kFeatReadout) != 0, "CAPS_FEATURES.READOUT");
  ctx.check(((rd(ctx, rm::kCapsAdc) >> 16) & 0xFFu) == std::min(ctx.fifo_depth(), 255u),
            "CAPS_ADC.FIFO_DEPTH = min(D, 255)");
  set_random_voltages(ctx, 0.0, an.v_high_volt());
  const std::vector<unsigned> ref = reference_codes(ctx);
  struct Rect {
    unsigned x0, y0, x1, y1;
  };
  // Whole array, one row, an odd count (the last word holds one code), a single node, a
  // rectangle that starts mid-round.
  std::vector<Rect> rects = {
      {0, 0, w - 1, h - 1}, {0, 3, w - 1, 3}, {1, 1, 3, 1}, {5, 2, 5, 2}, {w / 2 - 1, 1, w - 1, h / 2}};
  std::uniform_int_distribution<unsigned> ux(0, w - 1), uy(0, h - 1);
  for (int i = 0; i < 4; ++i) {
    const unsigned x0 = ux(ctx.rng), x1 = ux(ctx.rng), y0 = uy(ctx.rng), y1 = uy(ctx.rng);
    rects.push_back({std::min(x0, x1), std::min(y0, y1), std::max(x0, x1), std::max(y0, y1)});
  }
  for (const Rect& r : rects) {
    const std::string what = "packed rect (" + std::to_string(r.x0) + "," + std::to_string(r.y0) + ")-(" +
                             std::to_string(r.x1) + "," + std::to_string(r.y1) + ")";
    std::vector<unsigned> order;
    for (unsigned y = r.y0; y <= r.y1; ++y)
      for (unsigned x = r.x0; x <= r.x1; ++x) order.push_back(x + w * y);
    wr(ctx, rm::kIrqStatus, rm::irq::kMask);
    wr(ctx, rm::kBurstOrigin, r.x0 | (r.y0 << 16));
    wr(ctx, rm::kBurstEnd, r.x1 | (r.y1 << 16));
    const std::uint64_t c0 = ctx.cycle();
    wr(ctx, rm::kCtrl, rm::ctrl::kBurst);
    unsigned wrong = 0, bad_valid = 0;
    for (std::size_t i = 0; i < order.size(); i += 2) {
      const std::uint32_t d = rd(ctx, rm::kFifoPacked);
      const bool two = i + 1 < order.size();
      if ((d & fp::kValid0) == 0 || ((d & fp::kValid1) != 0) != two) ++bad_valid;
      if ((d & 0x3FFFu) != ref[order[i]]) ++wrong;
      if (two && ((d >> 16) & 0x3FFFu) != ref[order[i + 1]]) ++wrong;
      if (!two && (d >> 16) != 0) ++bad_valid;
    }
    const std::uint64_t cycles = ctx.cycle() - c0;
    ctx.check(wrong == 0, what + ": " + std::to_string(wrong) + " codes wrong");
    ctx.check(bad_valid == 0, what + ": " + std::to_string(bad_valid) + " words with wrong VALID flags");
    const std::uint32_t st = rd(ctx, rm::kStatus);
    ctx.check((st & rm::status::kBurstActive) == 0 && (st & rm::status::kFifoEmpty) != 0,
              what + ": done, FIFO empty");
    ctx.check((rd(ctx, rm::kIrqStatus) & rm::irq::kBurstDone) != 0, what + ": BURST_DONE");
    expect_slverr(ctx, false, rm::kFifoPacked, 0, rm::error::kFifoEmpty, what + ": read past the end");
    if (r.x0 == 0 && r.y0 == 0 && r.x1 == w - 1 && r.y1 == h - 1) {
      // The read-out time of the whole array: K conversions every S + B + 1 cycles at best, and
      // the bus at two codes a transfer of at least 2 cycles.
      const double conv = static_cast<double>(w) * h / k * (rm::kSampleCycles + b + 1);
      const double bus = static_cast<double>(w) * h;
      ctx.check(static_cast<double>(cycles) >= std::max(conv, bus) * 0.99,
                what + ": " + std::to_string(cycles) + " cycles, faster than conversions and bus allow");
      std::cout << "packed: " << w << "x" << h << ", " << k << " converters: whole array in " << cycles
                << " cycles (" << static_cast<double>(cycles) / (static_cast<double>(w) * h) << " a node)\n";
    }
  }
  // FIFO_DATA and FIFO_PACKED pop the same FIFO: mixing them keeps raster order.
  wr(ctx, rm::kBurstOrigin, 0);
  wr(ctx, rm::kBurstEnd, (w - 1) | (1u << 16));
  wr(ctx, rm::kCtrl, rm::ctrl::kBurst);
  unsigned wrong = 0;
  for (unsigned i = 0; i < 2 * w;) {
    if ((i / 2) % 3 == 0) {
      const std::uint32_t d = rd(ctx, rm::kFifoData);
      wrong += (d >> 16) != i || (d & 0xFFFFu) != ref[i];
      i += 1;
    } else {
      const std::uint32_t d = rd(ctx, rm::kFifoPacked);
      wrong += (d & 0x3FFFu) != ref[i];
      if (i + 1 < 2 * w) wrong += ((d >> 16) & 0x3FFFu) != ref[i + 1] || (d & fp::kValid1) == 0;
      i += 2;
    }
  }
  ctx.check(wrong == 0, "FIFO_DATA and FIFO_PACKED mixed: " + std::to_string(wrong) + " wrong");
  expect_slverr(ctx, true, rm::kFifoPacked, 0, rm::error::kReadOnly, "FIFO_PACKED is read-only");
  expect_slverr(ctx, true, rm::kCapsReadout, 0, rm::error::kReadOnly, "CAPS_READOUT is read-only");
}

void scenario_descent(TbContext& ctx) {
  AnalogState& an = ctx.analog();
  const unsigned w = ctx.width(), h = ctx.height(), n = ctx.cells(), b = ctx.adc_bits();
  std::uniform_int_distribution<unsigned> pick(0, n - 1), level(0, 5);
  unsigned ties = 0, nones = 0, lowers = 0, goals = 0;
  auto check_step = [&](const Cells& cells, const std::vector<unsigned>& codes, unsigned centre) {
    wr(ctx, rm::kDescNode, centre);
    const std::uint32_t res = rd(ctx, rm::kDescResult);
    const std::uint32_t cds = rd(ctx, rm::kDescCodes);
    const DescentRef r = reference_descent(w, h, cells, codes, centre);
    std::uint32_t want = r.next | (r.dir << 16) | rm::desc::kValid;
    want |= (r.lower ? rm::desc::kLower : 0u) | (r.none ? rm::desc::kNone : 0u) |
            (r.at_goal ? rm::desc::kAtGoal : 0u);
    const std::uint32_t want_codes = r.centre_code | (r.none ? 0u : r.best_code << 16);
    const bool ok = ctx.check(res == want && cds == want_codes,
                              "descent at " + std::to_string(centre) + ": got " + hex(res) + "/" + hex(cds) +
                                  ", want " + hex(want) + "/" + hex(want_codes));
    (void)ok;
    nones += r.none, lowers += r.lower, goals += r.at_goal;
    return res;
  };
  const unsigned rounds = n <= 256 ? 6 : 3, steps = n <= 256 ? 40 : 25;
  for (unsigned round = 0; round < rounds; ++round) {
    const Cells cells = random_cells(ctx, 0.7);
    write_cells(ctx, cells);
    // Few distinct levels, so that equal neighbours (ties) are common.
    for (double& v : an.node_volt)
      v = an.boundary_volt(level(ctx.rng) * (1u << (b - 3)), b) + an.boundary_volt(1, b) / 2;
    const std::vector<unsigned> codes = reference_codes(ctx);
    std::vector<unsigned> centres = {0,     w - 1,     n - w,       n - 1,
                                     w / 2, n - w / 2, (h / 2) * w, (h / 2) * w + w - 1};
    for (unsigned i = 0; i < steps; ++i) centres.push_back(pick(ctx.rng));
    for (unsigned c : centres) {
      // Count ties among the eligible neighbours at the minimum (the reference resolves them).
      const DescentRef r = reference_descent(w, h, cells, codes, c);
      const int cx = static_cast<int>(c % w), cy = static_cast<int>(c / w);
      unsigned at_min = 0;
      const int dx[4] = {0, -1, 1, 0}, dy[4] = {-1, 0, 0, 1};
      for (int d = 0; d < 4; ++d) {
        const int x = cx + dx[d], y = cy + dy[d];
        if (x < 0 || y < 0 || x >= static_cast<int>(w) || y >= static_cast<int>(h)) continue;
        const unsigned nb = static_cast<unsigned>(x) + w * static_cast<unsigned>(y);
        if (!is_blocked(static_cast<CellKind>(cells[nb])) && codes[nb] == r.best_code) ++at_min;
      }
      ties += at_min > 1;
      check_step(cells, codes, c);
    }
  }
  // A centre walled in by obstacles: NONE.
  Cells walled(n, 0);
  const unsigned c = 2 * w + 2;
  for (unsigned nb : {c - w, c - 1, c + 1, c + w}) walled[nb] = cell_kind_code(CellKind::DirichletObstacle);
  walled[c + 1] = cell_kind_code(CellKind::NeumannObstacle);
  walled[c - w] = cell_kind_code(CellKind::Source);
  write_cells(ctx, walled);
  check_step(walled, reference_codes(ctx), c);
  ctx.check(ties > 0 && nones > 0 && lowers > 0,
            "the random fields exercised ties (" + std::to_string(ties) + "), NONE and LOWER");
  // Path following on a field that falls towards a goal: the chip's steps reach it.
  Cells open(n, 0);
  const unsigned goal = (h / 3) * w + (2 * w) / 3;
  open[goal] = cell_kind_code(CellKind::Goal);
  write_cells(ctx, open);
  const unsigned max_d = (w - 1) + (h - 1);
  for (unsigned i = 0; i < n; ++i) {
    const unsigned d = static_cast<unsigned>(std::abs(static_cast<int>(i % w) - static_cast<int>(goal % w)) +
                                             std::abs(static_cast<int>(i / w) - static_cast<int>(goal / w)));
    an.node_volt[i] = an.v_high_volt() * (d + 0.5) / (max_d + 1);
  }
  const std::vector<unsigned> codes = reference_codes(ctx);
  for (unsigned start : {0u, n - 1, w - 1, n - w}) {
    unsigned node = start, steps_taken = 0;
    const unsigned d0 =
        static_cast<unsigned>(std::abs(static_cast<int>(start % w) - static_cast<int>(goal % w)) +
                              std::abs(static_cast<int>(start / w) - static_cast<int>(goal / w)));
    while (steps_taken <= d0) {
      const std::uint32_t res = check_step(open, codes, node);
      if ((res & rm::desc::kLower) == 0) break;
      node = res & 0xFFFFu;
      ++steps_taken;
    }
    ctx.check(node == goal && steps_taken == d0, "path from " + std::to_string(start) +
                                                     " reaches the goal in " + std::to_string(d0) +
                                                     " steps (took " + std::to_string(steps_taken) + ")");
    ctx.check((rd(ctx, rm::kDescResult) & rm::desc::kAtGoal) != 0, "AT_GOAL at the goal");
  }
  ctx.check(goals > 0, "AT_GOAL seen");
}

}  // namespace hfgrid::tb

namespace hfgrid::tb {

// Simulation speed of the rtl (not a ctest test; docs/chip.md quotes it): clock cycles per wall
// second with the chip idle, and during burst readouts of the whole array through the APB
// bus-functional master and the analog model. The data is still checked.
void scenario_speed(TbContext& ctx) {
  namespace rm = rtl::regmap;
  // Process CPU time, so that other jobs on the machine do not distort the rate.
  auto cpu_s = [] { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; };
  set_random_voltages(ctx, 0.0, ctx.analog().v_high_volt());
  const std::vector<unsigned> ref = reference_codes(ctx);
  std::uint64_t c0 = ctx.cycle();
  double t0 = cpu_s();
  ctx.wait_cycles(1000000);
  const double idle = static_cast<double>(ctx.cycle() - c0) / (cpu_s() - t0);
  c0 = ctx.cycle();
  t0 = cpu_s();
  unsigned wrong = 0;
  for (int r = 0; r < 8; ++r) {
    wr(ctx, rm::kCtrl, rm::ctrl::kBurst);
    for (unsigned i = 0; i < ctx.cells(); ++i) wrong += (rd(ctx, rm::kFifoData) & 0xFFFFu) != ref[i];
  }
  const double burst = static_cast<double>(ctx.cycle() - c0) / (cpu_s() - t0);
  ctx.check(wrong == 0, "burst data");
  std::cout << "speed: idle " << idle << " cycles per CPU second, burst readout " << burst
            << " cycles per CPU second\n";
}

}  // namespace hfgrid::tb
