// Google Benchmark cases of the digital Laplace solvers, with hypre's PFMG-preconditioned CG
// (struct interface) run side by side on the same matrix. See docs/performance.md.
//
// Maps: "empty" (every cell free), "random" (each cell a Dirichlet obstacle with probability 0.2,
// generate_random with seed kSeed), "serpentine<W>" and "maze<W>" (generate_maze, corridors W
// wide, Neumann walls); the centre cell is the goal (forced free); the ghost ring holds phi = 1. Every solve
// goes to the relative residual 1e-10 (||b - A u|| / ||b||). Times are wall-clock seconds of the whole solve:
// for CHOLMOD analyse + factor + solve, for multigrid the hierarchy set-up + FCG, for hypre building its
// struct matrix and vectors + PFMG set-up + PCG solve. The assembly of the hfgrid system itself is not timed
// for any solver.
#include <HYPRE_struct_ls.h>
#include <HYPRE_utilities.h>
#include <benchmark/benchmark.h>
#include <mpi.h>

#include <Eigen/CholmodSupport>
#include <chrono>
#include <map>
#include <memory>
#include <string>

#include "hfgrid/core/laplace_system.h"
#include "hfgrid/core/map_generator.h"
#include "hfgrid/core/multigrid_solver.h"
#include "hfgrid/core/solver.h"

namespace hfgrid {
namespace {

constexpr std::uint64_t kSeed = 20240601;
constexpr double kTol = 1e-10;

struct Problem {
  Grid grid;
  LaplaceSystem system;
  Eigen::VectorXd reference;  // CHOLMOD solution, computed on first use
};

/// The grid `map` ("empty" or "random") of the given extents, its system, cached across cases.
Problem& problem(const std::string& map, const std::vector<Index>& extents) {
  static std::map<std::string, std::unique_ptr<Problem>> cache;
  std::string key = map;
  for (Index e : extents) {
    key.push_back(',');
    key.append(std::to_string(e));
  }
  auto& slot = cache[key];
  if (!slot) {
    slot = std::make_unique<Problem>();
    if (map == "random") {
      slot->grid = generate_random(extents, 0.2, kSeed);
    } else if (map.rfind("serpentine", 0) == 0 || map.rfind("maze", 0) == 0) {
      // "serpentine<W>" / "maze<W>": corridors W cells wide between Neumann walls (no flux).
      const bool serp = map[0] == 's';
      const Index width = std::stoi(map.substr(serp ? 10 : 4));
      slot->grid = generate_maze(extents, width, kSeed, serp ? MazeStyle::Serpentine : MazeStyle::Random);
      slot->grid.set_obstacle_kind(CellKind::NeumannObstacle);
    } else {
      slot->grid = generate_empty(extents);
    }
    std::vector<Index> centre;
    for (Index e : extents) centre.push_back(e / 2);
    slot->grid.set(centre, CellKind::Goal);
    slot->system = assemble_laplace(slot->grid);
  }
  return *slot;
}

const Eigen::VectorXd& reference(Problem& p) {
  if (p.reference.size() == 0) {
    Eigen::CholmodSupernodalLLT<SparseMatrix, Eigen::Lower> llt(p.system.a);
    p.reference = llt.solve(p.system.b);
  }
  return p.reference;
}

double max_rel_diff(const Eigen::VectorXd& a, const Eigen::VectorXd& ref) {
  return (a - ref).cwiseAbs().maxCoeff() / ref.cwiseAbs().maxCoeff();
}

std::string size_label(const std::string& map, const std::vector<Index>& extents) {
  std::string s = map;
  for (std::size_t a = 0; a < extents.size(); ++a) {
    s.push_back(a ? 'x' : ' ');
    s.append(std::to_string(extents[a]));
  }
  return s;
}

void report(benchmark::State& state, const Problem& p, const SolveReport& r) {
  state.counters["its"] = static_cast<double>(r.iterations);
  state.counters["residual"] = r.residual;
  state.counters["unknowns"] = static_cast<double>(p.system.unknowns());
  if (!r) state.SkipWithError(("not converged: " + r.reason).c_str());
}

// ---- hfgrid solvers to convergence ----

void run_solver(benchmark::State& state, Method method, const std::string& map, std::vector<Index> extents,
                int threads = 0) {
  Problem& p = problem(map, extents);
  SolverParams params;
  params.tol = kTol;
  params.threads = threads;
  auto solver = make_solver(method, params);
  SolveReport r;
  Eigen::VectorXd u;
  for (auto _ : state) {
    u.resize(0);  // cold start every time
    r = solver->solve(p.system, u);
    benchmark::DoNotOptimize(u.data());
  }
  report(state, p, r);
  state.SetLabel(size_label(map, extents) + (threads ? " threads=" + std::to_string(threads) : ""));
}

// Time per sweep of a relaxation: a fixed number of sweeps (SolverParams::max_iter).
void run_sweeps(benchmark::State& state, Method method, std::vector<Index> extents, long sweeps) {
  Problem& p = problem("empty", extents);
  SolverParams params;
  params.tol = kTol;
  params.max_iter = sweeps;
  auto solver = make_solver(method, params);
  double seconds = 0.0;
  long done = 0;
  Eigen::VectorXd u;
  for (auto _ : state) {
    u.resize(0);
    const SolveReport r = solver->solve(p.system, u);
    seconds += r.seconds;
    done += r.iterations;
    benchmark::DoNotOptimize(u.data());
  }
  state.counters["sweep_s"] = done > 0 ? seconds / static_cast<double>(done) : 0.0;
  state.counters["unknowns"] = static_cast<double>(p.system.unknowns());
  state.SetLabel(size_label("empty", extents) + ", " + std::to_string(sweeps) + " sweeps");
}

// ---- hypre: PFMG-preconditioned CG on the same matrix ----

/// hypre's struct matrix of the same system on the full W x H box: the rows of the unknowns are
/// the rows of A (links to clamped cells and to the ring removed, as in A); every other cell
/// (obstacle, goal, floating free cell) gets an identity row with right-hand side 0, hypre's usual
/// treatment of cells outside the domain. Solves to kTol with PCG (two-norm residual criterion)
/// preconditioned by one PFMG V-cycle; returns the unknowns' values.
struct HypreRun {
  Eigen::VectorXd u;
  HYPRE_Int iterations = 0;
  double residual = 0.0;
};

/// PFMG options: relaxation (hypre: 1 weighted Jacobi, the default; 2 symmetric red-black
/// Gauss-Seidel) and coarse operator (0 Galerkin, the default; 1 non-Galerkin 5-point).
struct PfmgConfig {
  int relax_type = 1;
  int rap_type = 0;
};

HypreRun hypre_pfmg_pcg(const Problem& p, const PfmgConfig& cfg) {
  const GridShape& shape = p.grid.shape();
  const LaplaceSystem& s = p.system;
  const auto w = static_cast<HYPRE_Int>(shape.extent(0)), h = static_cast<HYPRE_Int>(shape.extent(1));
  HYPRE_Int lo[2] = {0, 0}, hi[2] = {w - 1, h - 1};

  HYPRE_StructGrid grid;
  HYPRE_StructGridCreate(MPI_COMM_WORLD, 2, &grid);
  HYPRE_StructGridSetExtents(grid, lo, hi);
  HYPRE_StructGridAssemble(grid);
  HYPRE_StructStencil stencil;
  HYPRE_StructStencilCreate(2, 5, &stencil);
  HYPRE_Int offsets[5][2] = {{0, 0}, {-1, 0}, {1, 0}, {0, -1}, {0, 1}};
  for (HYPRE_Int k = 0; k < 5; ++k) HYPRE_StructStencilSetElement(stencil, k, offsets[k]);

  const Index cells = shape.size();
  std::vector<double> values(static_cast<std::size_t>(5 * cells), 0.0),
      rhs(static_cast<std::size_t>(cells), 0.0), x(static_cast<std::size_t>(cells), 0.0);
  const int dir_axis[5] = {0, 0, 0, 1, 1}, dir_step[5] = {0, -1, 1, -1, 1};
  for (Index c = 0; c < cells; ++c) {
    double* v = &values[static_cast<std::size_t>(5 * c)];
    const Index j = s.unknown_of_cell[static_cast<std::size_t>(c)];
    if (j < 0) {
      v[0] = 1.0;
      continue;
    }
    v[0] = s.a.coeff(static_cast<int>(j), static_cast<int>(j));
    for (int k = 1; k < 5; ++k) {
      const Index nb = shape.neighbor(c, dir_axis[k], dir_step[k]);
      const Index jn = nb < 0 ? -1 : s.unknown_of_cell[static_cast<std::size_t>(nb)];
      if (jn >= 0) v[k] = s.a.coeff(static_cast<int>(jn), static_cast<int>(j));
    }
    rhs[static_cast<std::size_t>(c)] = s.b[j];
  }
  HYPRE_StructMatrix a;
  HYPRE_StructMatrixCreate(MPI_COMM_WORLD, grid, stencil, &a);
  HYPRE_StructMatrixInitialize(a);
  HYPRE_Int entries[5] = {0, 1, 2, 3, 4};
  HYPRE_StructMatrixSetBoxValues(a, lo, hi, 5, entries, values.data());
  HYPRE_StructMatrixAssemble(a);
  HYPRE_StructVector b, xv;
  HYPRE_StructVectorCreate(MPI_COMM_WORLD, grid, &b);
  HYPRE_StructVectorCreate(MPI_COMM_WORLD, grid, &xv);
  HYPRE_StructVectorInitialize(b);
  HYPRE_StructVectorInitialize(xv);
  HYPRE_StructVectorSetBoxValues(b, lo, hi, rhs.data());
  HYPRE_StructVectorSetBoxValues(xv, lo, hi, x.data());
  HYPRE_StructVectorAssemble(b);
  HYPRE_StructVectorAssemble(xv);

  HYPRE_StructSolver pcg, pfmg;
  HYPRE_StructPCGCreate(MPI_COMM_WORLD, &pcg);
  HYPRE_StructPCGSetMaxIter(pcg, 500);
  HYPRE_StructPCGSetTol(pcg, kTol);
  HYPRE_StructPCGSetTwoNorm(pcg, 1);  // stop on ||r||_2 / ||b||_2, the criterion of hfgrid
  HYPRE_StructPCGSetRelChange(pcg, 0);
  HYPRE_StructPCGSetLogging(pcg, 1);
  HYPRE_StructPFMGCreate(MPI_COMM_WORLD, &pfmg);
  HYPRE_StructPFMGSetMaxIter(pfmg, 1);
  HYPRE_StructPFMGSetTol(pfmg, 0.0);
  HYPRE_StructPFMGSetZeroGuess(pfmg);
  HYPRE_StructPFMGSetRelaxType(pfmg, cfg.relax_type);
  HYPRE_StructPFMGSetRAPType(pfmg, cfg.rap_type);
  HYPRE_StructPFMGSetNumPreRelax(pfmg, 1);
  HYPRE_StructPFMGSetNumPostRelax(pfmg, 1);
  HYPRE_StructPCGSetPrecond(pcg, HYPRE_StructPFMGSolve, HYPRE_StructPFMGSetup, pfmg);
  HYPRE_StructPCGSetup(pcg, a, b, xv);
  HYPRE_StructPCGSolve(pcg, a, b, xv);
  HypreRun run;
  HYPRE_StructPCGGetNumIterations(pcg, &run.iterations);
  HYPRE_StructPCGGetFinalRelativeResidualNorm(pcg, &run.residual);
  HYPRE_StructVectorGetBoxValues(xv, lo, hi, x.data());
  run.u.resize(s.unknowns());
  for (Index j = 0; j < s.unknowns(); ++j)
    run.u[j] = x[static_cast<std::size_t>(s.cell_of_unknown[static_cast<std::size_t>(j)])];

  HYPRE_StructPFMGDestroy(pfmg);
  HYPRE_StructPCGDestroy(pcg);
  HYPRE_StructVectorDestroy(xv);
  HYPRE_StructVectorDestroy(b);
  HYPRE_StructMatrixDestroy(a);
  HYPRE_StructStencilDestroy(stencil);
  HYPRE_StructGridDestroy(grid);
  return run;
}

void BM_HyprePfmgPcg(benchmark::State& state, std::string map, std::vector<Index> extents, PfmgConfig cfg) {
  Problem& p = problem(map, extents);
  // Same matrix, same answer: without this check the comparison would be meaningless.
  const HypreRun check = hypre_pfmg_pcg(p, cfg);
  const double err = max_rel_diff(check.u, reference(p));
  const double true_res = relative_residual(p.system, check.u);
  if (!(err < 1e-8) || !(true_res < 1e-9)) {
    state.SkipWithError(("hypre disagrees with CHOLMOD: max rel diff " + std::to_string(err) + ", residual " +
                         std::to_string(true_res))
                            .c_str());
    return;
  }
  HypreRun run;
  for (auto _ : state) {
    run = hypre_pfmg_pcg(p, cfg);
    benchmark::DoNotOptimize(run.u.data());
  }
  state.counters["its"] = static_cast<double>(run.iterations);
  state.counters["residual"] = relative_residual(p.system, run.u);
  state.counters["err_vs_cholmod"] = err;
  state.counters["unknowns"] = static_cast<double>(p.system.unknowns());
  state.SetLabel(size_label(map, extents) + " relax=" + std::to_string(cfg.relax_type) +
                 " rap=" + std::to_string(cfg.rap_type) + " (1 MPI process)");
}

// Multigrid with its answer checked against CHOLMOD (for the side-by-side cases).
// `fresh`: a new solver object every solve (it allocates and page-faults all its memory); otherwise
// one object whose buffers the next solve reuses (the hierarchy is rebuilt every time).
void BM_MultigridChecked(benchmark::State& state, std::string map, std::vector<Index> extents, int threads,
                         bool fresh) {
  Problem& p = problem(map, extents);
  MultigridParams params;
  params.tol = kTol;
  params.threads = threads;
  MultigridSolver mg(params);
  Eigen::VectorXd u;
  SolveReport r = mg.solve(p.system, u);
  const double err = max_rel_diff(u, reference(p));
  if (!(err < 1e-8)) {
    state.SkipWithError(("multigrid disagrees with CHOLMOD: " + std::to_string(err)).c_str());
    return;
  }
  double setup_s = 0.0;
  for (auto _ : state) {
    u.resize(0);
    if (fresh) {
      MultigridSolver once(params);
      r = once.solve(p.system, u);
      setup_s += once.setup_seconds();
    } else {
      r = mg.solve(p.system, u);
      setup_s += mg.setup_seconds();
    }
    benchmark::DoNotOptimize(u.data());
  }
  report(state, p, r);
  state.counters["err_vs_cholmod"] = err;
  state.counters["setup_s"] = setup_s / static_cast<double>(state.iterations());
  state.counters["levels"] = mg.levels();
  state.SetLabel(size_label(map, extents) +
                 (threads ? " threads=" + std::to_string(threads) : " threads=default"));
}

void BM_Cholmod(benchmark::State& state, std::string map, std::vector<Index> extents) {
  run_solver(state, Method::Cholmod, map, std::move(extents));
}
void BM_Multigrid(benchmark::State& state, std::string map, std::vector<Index> extents) {
  run_solver(state, Method::Multigrid, map, std::move(extents));
}
void BM_Relax(benchmark::State& state, Method method, std::string map, std::vector<Index> extents) {
  run_solver(state, method, map, std::move(extents));
}
void BM_Sweep(benchmark::State& state, Method method, std::vector<Index> extents) {
  run_sweeps(state, method, std::move(extents), 20);
}

using V = std::vector<Index>;

// The side-by-side comparison of the performance target (docs/performance.md).
BENCHMARK_CAPTURE(BM_HyprePfmgPcg, random_1024_default, std::string("random"), V{1024, 1024},
                  PfmgConfig{1, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(2.0);
BENCHMARK_CAPTURE(BM_HyprePfmgPcg, random_1024_rbgs, std::string("random"), V{1024, 1024}, PfmgConfig{2, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(2.0);
BENCHMARK_CAPTURE(BM_HyprePfmgPcg, random_1024_rbgs_rap1, std::string("random"), V{1024, 1024},
                  PfmgConfig{2, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(2.0);
BENCHMARK_CAPTURE(BM_MultigridChecked, random_1024_2threads, std::string("random"), V{1024, 1024}, 2, false)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(2.0);
BENCHMARK_CAPTURE(BM_MultigridChecked, random_1024_2threads_fresh, std::string("random"), V{1024, 1024}, 2,
                  true)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(2.0);
BENCHMARK_CAPTURE(BM_MultigridChecked, random_1024_1thread, std::string("random"), V{1024, 1024}, 1, false)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(2.0);
BENCHMARK_CAPTURE(BM_MultigridChecked, random_1024_1thread_fresh, std::string("random"), V{1024, 1024}, 1,
                  true)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(2.0);
BENCHMARK_CAPTURE(BM_Cholmod, random_1024, std::string("random"), V{1024, 1024})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(2);

// Multigrid and CHOLMOD on the size ladder.
#define HFGRID_DIRECT_AND_MG(map, name, ...)                                       \
  BENCHMARK_CAPTURE(BM_Multigrid, map##_##name, std::string(#map), V{__VA_ARGS__}) \
      ->Unit(benchmark::kMillisecond)                                              \
      ->UseRealTime();                                                             \
  BENCHMARK_CAPTURE(BM_Cholmod, map##_##name, std::string(#map), V{__VA_ARGS__})   \
      ->Unit(benchmark::kMillisecond)                                              \
      ->UseRealTime()                                                              \
      ->Iterations(1)
HFGRID_DIRECT_AND_MG(empty, 256, 256, 256);
HFGRID_DIRECT_AND_MG(random, 256, 256, 256);
HFGRID_DIRECT_AND_MG(empty, 1024, 1024, 1024);
HFGRID_DIRECT_AND_MG(random, 1024, 1024, 1024);
HFGRID_DIRECT_AND_MG(empty, 2048, 2048, 2048);
HFGRID_DIRECT_AND_MG(random, 2048, 2048, 2048);
HFGRID_DIRECT_AND_MG(empty, 64cubed, 64, 64, 64);
HFGRID_DIRECT_AND_MG(random, 64cubed, 64, 64, 64);
// CHOLMOD (32-bit indices, as Eigen calls it) stops at 128^3 with "problem too large": multigrid only.
BENCHMARK_CAPTURE(BM_Multigrid, empty_128cubed, std::string("empty"), V{128, 128, 128})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Multigrid, random_128cubed, std::string("random"), V{128, 128, 128})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Robustness: long corridors between Neumann walls (the hard case of box aggregation).
HFGRID_DIRECT_AND_MG(serpentine1, 1024, 1024, 1024);
HFGRID_DIRECT_AND_MG(serpentine4, 1024, 1024, 1024);
HFGRID_DIRECT_AND_MG(maze1, 1024, 1024, 1024);
HFGRID_DIRECT_AND_MG(maze4, 1024, 1024, 1024);

// The paper's relaxations to convergence (eqs. 4-6), and their time per sweep on large grids.
#define HFGRID_RELAX(method, name, map, ...)                                                   \
  BENCHMARK_CAPTURE(BM_Relax, name##_##map##_##__VA_ARGS__, Method::method, std::string(#map), \
                    V{__VA_ARGS__, __VA_ARGS__})                                               \
      ->Unit(benchmark::kMillisecond)                                                          \
      ->UseRealTime()                                                                          \
      ->Iterations(1)
HFGRID_RELAX(Jacobi, jacobi, random, 64);
HFGRID_RELAX(Jacobi, jacobi, random, 128);
HFGRID_RELAX(Jacobi, jacobi, random, 256);
HFGRID_RELAX(Jacobi, jacobi, empty, 64);
HFGRID_RELAX(Jacobi, jacobi, empty, 128);
HFGRID_RELAX(GaussSeidel, gs, random, 64);
HFGRID_RELAX(GaussSeidel, gs, random, 128);
HFGRID_RELAX(GaussSeidel, gs, random, 256);
HFGRID_RELAX(GaussSeidel, gs, empty, 64);
HFGRID_RELAX(GaussSeidel, gs, empty, 128);
HFGRID_RELAX(Sor, sor, random, 64);
HFGRID_RELAX(Sor, sor, random, 128);
HFGRID_RELAX(Sor, sor, random, 256);
HFGRID_RELAX(Sor, sor, empty, 64);
HFGRID_RELAX(Sor, sor, empty, 128);
HFGRID_RELAX(Sor, sor, empty, 256);
HFGRID_RELAX(RedBlackSor, rbsor, random, 64);
HFGRID_RELAX(RedBlackSor, rbsor, random, 128);
HFGRID_RELAX(RedBlackSor, rbsor, random, 256);
HFGRID_RELAX(RedBlackSor, rbsor, empty, 64);
HFGRID_RELAX(RedBlackSor, rbsor, empty, 128);
HFGRID_RELAX(RedBlackSor, rbsor, empty, 256);

#define HFGRID_SWEEP(method, name, n)                              \
  BENCHMARK_CAPTURE(BM_Sweep, name##_##n, Method::method, V{n, n}) \
      ->Unit(benchmark::kMillisecond)                              \
      ->UseRealTime()
HFGRID_SWEEP(Jacobi, jacobi, 1024);
HFGRID_SWEEP(Jacobi, jacobi, 2048);
HFGRID_SWEEP(GaussSeidel, gs, 1024);
HFGRID_SWEEP(GaussSeidel, gs, 2048);
HFGRID_SWEEP(Sor, sor, 1024);
HFGRID_SWEEP(Sor, sor, 2048);
HFGRID_SWEEP(RedBlackSor, rbsor, 1024);
HFGRID_SWEEP(RedBlackSor, rbsor, 2048);

}  // namespace
}  // namespace hfgrid

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  HYPRE_Init();
  benchmark::Initialize(&argc, argv);
  if (!benchmark::ReportUnrecognizedArguments(argc, argv)) benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  HYPRE_Finalize();
  MPI_Finalize();
  return 0;
}
