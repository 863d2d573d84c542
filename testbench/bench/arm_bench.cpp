// hfgrid_bench_arm: conservative C-space construction for arms (targets: a 2-link
// 256^2 C-space in under 1 s, a 3-link 128^3 one in under 20 s). docs/paper-figures.md.
#include <benchmark/benchmark.h>

#include "hfgrid/arm/cspace.h"
#include "hfgrid/planner/planning_field.h"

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

// The complete field of the spatial arm of Fig. 4 (docs/paper-figures.md: the table, the box,
// the joint limits) in its 3-D C-space of n^3 cells, by the layered multigrid (solver 0, the
// default) and by the banded wide Cholesky factorisation (solver 1, the method before it, up to
// 64^3). The goal is the free cell nearest (0.6, 0.8, 0.4) n in index order; the C-space is built
// once, outside the timed region.
void BM_Field_Fig4(benchmark::State& state) {
  const Index n = state.range(0);
  const auto ws =
      Workspace3D::from_boxes({{{-2, -2, -0.2}, {2, 2, -0.05}}, {{0.35, -0.25, -0.05}, {0.6, 0.25, 0.7}}});
  SpatialArm arm;
  arm.column_m = 0.3;
  arm.lengths_m = {0.45, 0.4};
  arm.widths_m = {0.08, 0.05, 0.04};
  arm.joints = {JointRange::limited(-2.5, 2.5), JointRange::limited(-0.5, 2.5),
                JointRange::limited(-2.8, 2.8)};
  Grid g = build_spatial_cspace(arm, ws, {n}).grid;
  Index goal = g.shape().index(std::vector<Index>{6 * n / 10, 8 * n / 10, 4 * n / 10});
  while (g[goal] != CellKind::Free) goal = (goal + 1) % g.size();
  g[goal] = CellKind::Goal;
  const WideSolver solver = state.range(1) == 0 ? WideSolver::Multigrid : WideSolver::Cholesky;
  PlanningFieldStats st;
  for (auto _ : state) {
    PlanningField f = PlanningField::compute(g, BoundaryMix::Dirichlet, 1.0, &st, solver);
    benchmark::DoNotOptimize(f);
  }
  state.counters["cells"] = static_cast<double>(g.size());
  state.counters["free_cells"] = static_cast<double>(g.count(CellKind::Free));
  state.counters["layers"] = static_cast<double>(st.layers);
  state.counters["nnz_L"] = st.nnz_l;
}
BENCHMARK(BM_Field_Fig4)
    ->ArgNames({"n", "solver(0=mg,1=chol)"})
    ->ArgsProduct({{32, 64}, {0, 1}})
    ->ArgsProduct({{96, 128}, {0}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
