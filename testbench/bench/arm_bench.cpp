// hfgrid_bench_arm: conservative C-space construction for arms (targets: a 2-link
// 256^2 C-space in under 1 s, a 3-link 128^3 one in under 20 s). docs/paper-figures.md.
#include <benchmark/benchmark.h>

#include "hfgrid/arm/cspace.h"

namespace {

using namespace hfgrid;

// A 2 m x 2 m workcell at 1 cm (200 x 200 cells) with four blocks, like the paper's Fig. 3.
Workspace2D workcell() {
  const Index n = 200;
  const double res = 0.01;
  Grid g(GridShape({n, n}));
  struct R {
    double x0, y0, x1, y1;
  };
  const R rects[] = {
      {0.35, 0.3, 0.6, 0.5}, {-0.7, -0.6, -0.45, 0.1}, {0.1, -0.65, 0.45, -0.4}, {-0.3, 0.55, 0.1, 0.75}};
  for (Index y = 0; y < n; ++y)
    for (Index x = 0; x < n; ++x) {
      const double cx = -1.0 + (static_cast<double>(x) + 0.5) * res,
                   cy = -1.0 + (static_cast<double>(n - 1 - y) + 0.5) * res;
      for (const auto& r : rects)
        if (cx > r.x0 && cx < r.x1 && cy > r.y0 && cy < r.y1) g[x + n * y] = CellKind::DirichletObstacle;
    }
  MapMetadata meta;
  meta.metric = true;
  meta.resolution_m = res;
  meta.origin = {-1.0, -1.0, 0.0};
  return Workspace2D(std::move(g), meta);
}

void BM_CSpace2Link(benchmark::State& state) {
  const auto ws = workcell();
  PlanarArm arm{{0.5, 0.4}, {0.05, 0.04}, {0.0, 0.0}, {JointRange{}, JointRange{}}};
  const Index n = state.range(0);
  for (auto _ : state) {
    auto cs = build_planar_cspace(arm, ws, {n});
    benchmark::DoNotOptimize(cs.grid.cells().data());
  }
  state.counters["cells"] = static_cast<double>(n * n);
}
BENCHMARK(BM_CSpace2Link)->Arg(128)->Arg(256)->Arg(512)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_CSpace3Link(benchmark::State& state) {
  const auto ws = workcell();
  PlanarArm arm{{0.4, 0.3, 0.2}, {0.05, 0.04, 0.03}, {0.0, 0.0}, {JointRange{}, JointRange{}, JointRange{}}};
  const Index n = state.range(0);
  for (auto _ : state) {
    auto cs = build_planar_cspace(arm, ws, {n});
    benchmark::DoNotOptimize(cs.grid.cells().data());
  }
  state.counters["cells"] = static_cast<double>(n * n * n);
}
BENCHMARK(BM_CSpace3Link)->Arg(64)->Arg(128)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

void BM_CSpaceSpatialBoxes(benchmark::State& state) {
  const auto ws = Workspace3D::from_boxes({{{-2, -2, -0.2}, {2, 2, -0.05}},
                                           {{0.35, -0.25, -0.05}, {0.6, 0.25, 0.7}},
                                           {{-0.6, 0.3, 0.2}, {-0.35, 0.6, 0.9}}});
  SpatialArm arm;
  arm.column_m = 0.3;
  arm.lengths_m = {0.45, 0.4};
  arm.widths_m = {0.08, 0.05, 0.04};
  const Index n = state.range(0);
  for (auto _ : state) {
    auto cs = build_spatial_cspace(arm, ws, {n});
    benchmark::DoNotOptimize(cs.grid.cells().data());
  }
  state.counters["cells"] = static_cast<double>(n * n * n);
}
BENCHMARK(BM_CSpaceSpatialBoxes)
    ->Arg(64)
    ->Arg(128)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
