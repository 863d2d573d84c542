// Co-simulation speed: PCLK cycles per second while the host burst-reads a settled 64x64 array
// (12-bit ADC, time-stepped analog core) through the emulated chip's APB transport; the idle
// chip for comparison; and programming a whole 64x64 map through the host driver, once with the
// shadow memory applied once per map (what the driver does) and once applied after every
// CELL_DATA word (a chip without a shadow memory: the array reconfigures 512 times), side by side;
// and the driver's read-out through FIFO_DATA against FIFO_PACKED.
// One EmulatedChip per process, so every case shares one chip, programmed and settled once; the
// programming cases run last. Rates are per wall second (UseRealTime) and per CPU second.
//
//   build/testbench/bench/hfgrid_bench_cosim [--benchmark_filter=Program]
#include <benchmark/benchmark.h>

#include <memory>

#include "chip_ops.h"
#include "hfgrid/chip/driver.h"
#include "hfgrid/core/map_generator.h"
#include "hfgrid/cosim/emulated_chip.h"
#include "hfgrid/rtl/register_map.h"

namespace {

using namespace hfgrid;
namespace rm = rtl::regmap;

/// The shared chip: 64x64, 12 bits, time-stepped, linear model; an L-shaped wall, 2% random
/// obstacles and three goals (the testbench's scenario map), settled.
cosim::EmulatedChip& settled_chip() {
  static std::unique_ptr<cosim::EmulatedChip> chip = [] {
    cosim::CosimConfig cfg;
    cfg.array = 64;
    cfg.adc_bits = 12;
    cfg.mode = cosim::StepMode::Time;
    auto c = std::make_unique<cosim::EmulatedChip>(cfg);
    const Index n = 64;
    Grid g = generate_random({n, n}, 0.02, 1);
    for (Index x = 0; x < 2 * n / 3; ++x) g[x + n * (n / 3)] = CellKind::DirichletObstacle;
    for (Index y = n / 3; y < n - n / 8; ++y) g[2 * n / 3 + n * y] = CellKind::DirichletObstacle;
    for (Index cell : {Index{16 + 16 * 64}, Index{48 + 32 * 64}, Index{25 + 51 * 64}})
      g[cell] = CellKind::Goal;
    tb::reg_write(*c, rm::kGateDac, 255, "GATE_DAC");
    tb::reg_write(*c, rm::kIrqEnable, rm::irq::kSettled, "IRQ_ENABLE");
    c->run_cycles(2000);
    tb::program_grid(*c, g);
    tb::settle(*c, 4000);
    tb::burst_readout(*c);  // after one full readout the array is quiescent
    return c;
  }();
  return *chip;
}

void BM_CosimBurstReadout(benchmark::State& state) {
  cosim::EmulatedChip& chip = settled_chip();
  std::uint64_t cycles = 0, integrations = 0;
  for (auto _ : state) {
    const std::uint64_t i0 = chip.engine().stats().integrations;
    const tb::BurstResult r = tb::burst_readout(chip);
    benchmark::DoNotOptimize(r.code.data());
    cycles += r.cycles;
    integrations += chip.engine().stats().integrations - i0;
  }
  state.counters["cycles_per_s"] =
      benchmark::Counter(static_cast<double>(cycles), benchmark::Counter::kIsRate);
  state.counters["nodes_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * 4096.0, benchmark::Counter::kIsRate);
  state.counters["cvode_runs"] = static_cast<double>(integrations);
}
BENCHMARK(BM_CosimBurstReadout)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Name("BM_CosimBurstReadout/wall");
BENCHMARK(BM_CosimBurstReadout)->Unit(benchmark::kMillisecond)->Name("BM_CosimBurstReadout/cpu");

void BM_CosimIdle(benchmark::State& state) {
  cosim::EmulatedChip& chip = settled_chip();
  const std::uint64_t n = 100000;
  for (auto _ : state) chip.run_cycles(n);
  state.counters["cycles_per_s"] =
      benchmark::Counter(static_cast<double>(n * state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_CosimIdle)->Unit(benchmark::kMillisecond)->UseRealTime()->Name("BM_CosimIdle/wall");

// The whole settled array read through the host driver (ChipDriver::read_all): arg 0 one
// FIFO_DATA read per node (code and node, every node checked), arg 1 one FIFO_PACKED read per two
// nodes (what the driver does on a chip of register map 2.1). chip_cycles: PCLK cycles of one
// read-out (chip time), transfers: APB transfers of one read-out.
void BM_CosimDriverReadout(benchmark::State& state) {
  cosim::EmulatedChip& chip = settled_chip();
  ChipDriverParams params;
  params.packed_readout = state.range(0) != 0;
  ChipDriver drv(chip, &chip, params);
  std::uint64_t cycles = 0, transfers = 0;
  for (auto _ : state) {
    const std::uint64_t c0 = chip.cycles(), t0 = drv.transfers();
    const std::vector<std::uint32_t> codes = drv.read_all();
    benchmark::DoNotOptimize(codes.data());
    cycles += chip.cycles() - c0;
    transfers += drv.transfers() - t0;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["chip_cycles"] = static_cast<double>(cycles) / n;
  state.counters["transfers"] = static_cast<double>(transfers) / n;
  state.counters["cycles_per_s"] =
      benchmark::Counter(static_cast<double>(cycles), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_CosimDriverReadout)
    ->Arg(0)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Name("BM_CosimDriverReadout/fifo_data/wall");
BENCHMARK(BM_CosimDriverReadout)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Name("BM_CosimDriverReadout/fifo_packed/wall");

// One whole map per iteration, programmed into an array at rest: two 30% random maps with a goal
// take turns (about 500 of the 512 words differ between them), each written, read back and
// applied by the driver; between iterations (not timed) the array settles to its DC point, as
// it would between the maps of a sweep or a scenario set. Arg 0: one APPLY per map (what the
// driver does); arg 1: an APPLY after every word (a chip without the shadow memory).
void BM_CosimProgramMap(benchmark::State& state) {
  cosim::EmulatedChip& chip = settled_chip();
  ChipDriverParams params;
  params.apply_every_word = state.range(0) != 0;
  ChipDriver drv(chip, &chip, params);
  std::vector<std::vector<CellKind>> maps;
  for (std::uint64_t seed : {7u, 8u}) {
    Grid g = generate_random({64, 64}, 0.3, seed);
    g[10 + 64 * 10] = CellKind::Goal;
    maps.push_back(g.cells());
  }
  std::uint64_t reconfigurations = 0, words = 0, k = 0;
  for (auto _ : state) {
    state.PauseTiming();
    chip.run_cycles(20000);             // 200 us: the 64 x 64 2um array settles in a few us
    (void)chip.max_error_to_dc_volt();  // integrate to now: the array is quiescent
    const std::uint64_t r0 = chip.engine().stats().reconfigurations;
    state.ResumeTiming();
    words += drv.program(maps[k++ % 2]);
    reconfigurations += chip.engine().stats().reconfigurations - r0;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["reconfigurations"] = static_cast<double>(reconfigurations) / n;
  state.counters["words"] = static_cast<double>(words) / n;
}
BENCHMARK(BM_CosimProgramMap)
    ->Arg(0)
    ->Iterations(6)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Name("BM_CosimProgramMap/apply_once/wall");
BENCHMARK(BM_CosimProgramMap)
    ->Arg(1)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Name("BM_CosimProgramMap/apply_every_word/wall");

}  // namespace

BENCHMARK_MAIN();
