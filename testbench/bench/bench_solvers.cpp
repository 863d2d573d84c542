// Google Benchmark cases of the digital Laplace solvers, with hypre's PFMG-preconditioned CG
// (struct interface) run side by side on the same problem. See docs/performance.md.
//
// Maps: "empty" (every cell free), "random" (each cell a Dirichlet obstacle with probability 0.2,
// generate_random with seed kSeed), "serpentine<W>" and "maze<W>" (generate_maze, corridors W
// wide, Neumann walls); the centre cell is the goal (forced free); the ghost ring holds phi = 1.
// Every solve goes to the relative residual 1e-10 (||b - A u|| / ||b||) from u = 0.
//
// What each timed region (wall-clock seconds a solve) contains:
//  - BM_MultigridChecked (the side-by-side cases) starts from the map's cell kinds, as hypre does:
//    the system's assembly in stencil form (counter assemble_s: the unknowns, the floating-component
//    analysis, the diagonal and b; no matrix), the hierarchy set-up (counter setup_s) and the FCG
//    iterations; its "fresh" cases also construct the solver object and allocate its workspace,
//    the others reuse it.
//  - hfgrid's other cases (BM_Cholmod, BM_Multigrid, BM_Relax, BM_Sweep) start from hfgrid's
//    assembled system with its matrix (assemble_laplace), built once per map, outside the timed
//    region. CHOLMOD: the copy of A to 64-bit indices, analyse + factor + solve and the residual
//    check. Multigrid: the hierarchy set-up from A and the FCG iterations. Relaxations (BM_Relax,
//    BM_Sweep): their sweeps and residual checks.
//  - hypre (BM_HyprePfmgPcg) starts from the map's cell kinds, as a native hypre user would, and
//    pays all of its own work: HYPRE_StructGrid and stencil creation, the 5-point stencil values
//    and right-hand side computed from the cell kinds, matrix and vector SetBoxValues + Assemble
//    (together counter build_s), PCG + PFMG set-up (counter setup_s), the PCG solve, reading the
//    solution back into a field over all cells, and destroying hypre's objects. It uses nothing
//    of hfgrid's system, not even its unknown mask (no mask is precomputed): it takes every free
//    cell as an unknown, which holds on the maps it runs on (Dirichlet obstacles only, so every
//    free component touches a clamped cell or the ring and none floats) and is checked before
//    timing (LaplaceSystem::floating_cells == 0). Mapping the solution onto hfgrid's numbering of
//    the unknowns, for the checks, is not timed.
// Before timing, BM_HyprePfmgPcg and BM_MultigridChecked check their solution against CHOLMOD's
// (max relative difference < 1e-8; hypre also a true residual < 1e-9 against hfgrid's system).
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

// ---- hypre: PFMG-preconditioned CG, set up from the map as a native hypre user would ----

/// PFMG options: relaxation (hypre: 1 weighted Jacobi, the default; 2 symmetric red-black
/// Gauss-Seidel) and coarse operator (0 Galerkin, the default; 1 non-Galerkin 5-point). With
/// red-black Gauss-Seidel PFMG always uses the non-Galerkin operator (hypre_PFMGSetup sets
/// rap_type 1 for relax_type 2 or 3), so kPfmgRbgs and kPfmgRbgsRap1 run the same solver.
struct PfmgConfig {
  int relax_type = 1;
  int rap_type = 0;
};

// The three configurations compared on random_1024. Red-black Gauss-Seidel was hypre's fastest
// there (docs/performance.md), so kPfmgRbgs runs the other side-by-side cases.
constexpr PfmgConfig kPfmgDefault{1, 0};   // weighted Jacobi, Galerkin: hypre's defaults
constexpr PfmgConfig kPfmgRbgs{2, 0};      // symmetric red-black Gauss-Seidel (non-Galerkin, see above)
constexpr PfmgConfig kPfmgRbgsRap1{2, 1};  // the same, non-Galerkin asked for explicitly

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct HypreRun {
  std::vector<double> x;  // u on every cell of the W x H box, in cell order (0 where not an unknown)
  HYPRE_Int iterations = 0;
  double build_s = 0.0;  // struct grid, stencil, stencil values, matrix and vectors (seconds)
  double setup_s = 0.0;  // PCG + PFMG set-up (seconds)
};

/// hypre's struct system built from the cell kinds alone, not from hfgrid's assembled matrix.
/// Every free cell is an unknown (true without floating free cells; the caller checks), with the
/// 5-point row of eq. (3) in laplace_system.h: each side whose neighbour is not a Neumann obstacle
/// adds 1 to the diagonal (a side on the ghost ring too: u = 0 there), a free neighbour gives -1,
/// a goal neighbour 1 on the right-hand side. Every other cell gets an identity row with
/// right-hand side 0, hypre's usual treatment of cells outside the domain. Solves to kTol with PCG
/// (two-norm residual criterion) preconditioned by one PFMG V-cycle and reads the solution back.
HypreRun hypre_pfmg_pcg(const Grid& map, const PfmgConfig& cfg) {
  const auto t0 = Clock::now();
  const auto w = static_cast<HYPRE_Int>(map.shape().extent(0)),
             h = static_cast<HYPRE_Int>(map.shape().extent(1));
  HYPRE_Int lo[2] = {0, 0}, hi[2] = {w - 1, h - 1};

  HYPRE_StructGrid grid;
  HYPRE_StructGridCreate(MPI_COMM_WORLD, 2, &grid);
  HYPRE_StructGridSetExtents(grid, lo, hi);
  HYPRE_StructGridAssemble(grid);
  HYPRE_StructStencil stencil;
  HYPRE_StructStencilCreate(2, 5, &stencil);
  HYPRE_Int offsets[5][2] = {{0, 0}, {-1, 0}, {1, 0}, {0, -1}, {0, 1}};
  for (HYPRE_Int k = 0; k < 5; ++k) HYPRE_StructStencilSetElement(stencil, k, offsets[k]);

  const std::vector<CellKind>& kind = map.cells();
  const std::size_t cells = kind.size();
  std::vector<double> values(5 * cells, 0.0), rhs(cells, 0.0);
  HypreRun run;
  run.x.assign(cells, 0.0);
  // Stencil entry k of cell c: the side towards `nb`, or the ghost ring when !inside.
  auto side = [&kind](double* v, double& b, int k, bool inside, std::size_t nb) {
    if (inside && kind[nb] == CellKind::NeumannObstacle) return;  // no flux across this face
    v[0] += 1.0;
    if (!inside) return;
    if (kind[nb] == CellKind::Free) v[k] = -1.0;
    if (kind[nb] == CellKind::Goal) b += 1.0;  // u = 1 at a goal
  };
  const auto row = static_cast<std::size_t>(w);
  for (HYPRE_Int y = 0; y < h; ++y)
    for (HYPRE_Int x = 0; x < w; ++x) {
      const std::size_t c = static_cast<std::size_t>(x) + row * static_cast<std::size_t>(y);
      double* v = &values[5 * c];
      if (kind[c] != CellKind::Free) {
        v[0] = 1.0;
        continue;
      }
      side(v, rhs[c], 1, x > 0, c - 1);
      side(v, rhs[c], 2, x + 1 < w, c + 1);
      side(v, rhs[c], 3, y > 0, c - row);
      side(v, rhs[c], 4, y + 1 < h, c + row);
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
  HYPRE_StructVectorSetBoxValues(xv, lo, hi, run.x.data());
  HYPRE_StructVectorAssemble(b);
  HYPRE_StructVectorAssemble(xv);
  run.build_s = seconds_since(t0);

  const auto t1 = Clock::now();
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
  run.setup_s = seconds_since(t1);
  HYPRE_StructPCGSolve(pcg, a, b, xv);
  HYPRE_StructPCGGetNumIterations(pcg, &run.iterations);
  HYPRE_StructVectorGetBoxValues(xv, lo, hi, run.x.data());

  HYPRE_StructPFMGDestroy(pfmg);
  HYPRE_StructPCGDestroy(pcg);
  HYPRE_StructVectorDestroy(xv);
  HYPRE_StructVectorDestroy(b);
  HYPRE_StructMatrixDestroy(a);
  HYPRE_StructStencilDestroy(stencil);
  HYPRE_StructGridDestroy(grid);
  return run;
}

/// The unknowns' values of a field over all cells (hfgrid's numbering, for the checks).
Eigen::VectorXd unknowns_of(const LaplaceSystem& s, const std::vector<double>& x) {
  Eigen::VectorXd u(s.unknowns());
  for (Index j = 0; j < s.unknowns(); ++j)
    u[j] = x[static_cast<std::size_t>(s.cell_of_unknown[static_cast<std::size_t>(j)])];
  return u;
}

void BM_HyprePfmgPcg(benchmark::State& state, std::string map, std::vector<Index> extents, PfmgConfig cfg) {
  Problem& p = problem(map, extents);
  // hypre_pfmg_pcg takes every free cell as an unknown, which only a floating free component
  // (one enclosed by Neumann obstacles alone) would contradict; with Dirichlet obstacles every
  // free component touches a clamped cell or the ring.
  if (p.grid.dims() != 2 || p.grid.shape().periodic(0) || p.grid.shape().periodic(1) ||
      p.system.floating_cells != 0) {
    state.SkipWithError("hypre_pfmg_pcg needs a non-periodic 2-D grid without floating free cells");
    return;
  }
  // Same system, same answer: without this check the comparison would be meaningless.
  const HypreRun check = hypre_pfmg_pcg(p.grid, cfg);
  const Eigen::VectorXd u_check = unknowns_of(p.system, check.x);
  const double err = max_rel_diff(u_check, reference(p));
  const double true_res = relative_residual(p.system, u_check);
  if (!(err < 1e-8) || !(true_res < 1e-9)) {
    state.SkipWithError(("hypre disagrees with CHOLMOD: max rel diff " + std::to_string(err) + ", residual " +
                         std::to_string(true_res))
                            .c_str());
    return;
  }
  HypreRun run;
  double build_s = 0.0, setup_s = 0.0;
  for (auto _ : state) {
    run = hypre_pfmg_pcg(p.grid, cfg);
    build_s += run.build_s;
    setup_s += run.setup_s;
    benchmark::DoNotOptimize(run.x.data());
  }
  const auto n = static_cast<double>(state.iterations());
  state.counters["its"] = static_cast<double>(run.iterations);
  state.counters["residual"] = relative_residual(p.system, unknowns_of(p.system, run.x));
  state.counters["err_vs_cholmod"] = err;
  state.counters["unknowns"] = static_cast<double>(p.system.unknowns());
  state.counters["build_s"] = build_s / n;
  state.counters["setup_s"] = setup_s / n;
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
  // Like hypre, multigrid starts from the cell kinds: its timed region includes the system's
  // assembly in stencil form (the unknowns, the floating-component analysis, the diagonal and b).
  SolveReport r = mg.solve(assemble_laplace(p.grid, LaplaceForm::Stencil), u);
  const double err = max_rel_diff(u, reference(p));
  if (!(err < 1e-8)) {
    state.SkipWithError(("multigrid disagrees with CHOLMOD: " + std::to_string(err)).c_str());
    return;
  }
  double setup_s = 0.0, assemble_s = 0.0;
  for (auto _ : state) {
    u.resize(0);
    const auto t0 = std::chrono::steady_clock::now();
    const LaplaceSystem system = assemble_laplace(p.grid, LaplaceForm::Stencil);
    assemble_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (fresh) {
      MultigridSolver once(params);
      r = once.solve(system, u);
      setup_s += once.setup_seconds();
    } else {
      r = mg.solve(system, u);
      setup_s += mg.setup_seconds();
    }
    benchmark::DoNotOptimize(u.data());
  }
  report(state, p, r);
  state.counters["err_vs_cholmod"] = err;
  state.counters["assemble_s"] = assemble_s / static_cast<double>(state.iterations());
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

// The floor of a multigrid solve: one tight 5-point Jacobi sweep over an N x N grid in single
// precision on one thread, y = (x_W + x_E + x_N + x_S) / 4 on the interior, no masks, no
// weights, no residual (the least memory traffic a fine-level pass can have: one read and one
// write stream). A solve needs some passes of this kind per iteration (docs/performance.md).
void BM_FloorSweep(benchmark::State& state) {
  const Index n = state.range(0);
  std::vector<float> x(static_cast<std::size_t>(n * n), 1.0f), y(x.size(), 0.0f);
  for (auto _ : state) {
    for (Index r = 1; r + 1 < n; ++r) {
      const float* up = x.data() + (r - 1) * n;
      const float* mid = x.data() + r * n;
      const float* dn = x.data() + (r + 1) * n;
      float* out = y.data() + r * n;
      for (Index i = 1; i + 1 < n; ++i) out[i] = 0.25f * (mid[i - 1] + mid[i + 1] + up[i] + dn[i]);
    }
    std::swap(x, y);
    benchmark::DoNotOptimize(x.data());
    benchmark::ClobberMemory();
  }
  state.counters["cells"] = static_cast<double>(n * n);
}
BENCHMARK(BM_FloorSweep)->Arg(1024)->Arg(2048)->Unit(benchmark::kMicrosecond)->UseRealTime();

using V = std::vector<Index>;

// hypre with the PFMG configuration `config` on the n x n grid `map`, named map_n_name.
#define HFGRID_HYPRE(map, n, name, config, min_time)                                         \
  BENCHMARK_CAPTURE(BM_HyprePfmgPcg, map##_##n##_##name, std::string(#map), V{n, n}, config) \
      ->Unit(benchmark::kMillisecond)                                                        \
      ->UseRealTime()                                                                        \
      ->MinTime(min_time)
// Checked multigrid on `threads` threads (`fresh`: see BM_MultigridChecked), named map_n_name.
#define HFGRID_MG_CHECKED(map, n, name, threads, fresh, min_time)                                        \
  BENCHMARK_CAPTURE(BM_MultigridChecked, map##_##n##_##name, std::string(#map), V{n, n}, threads, fresh) \
      ->Unit(benchmark::kMillisecond)                                                                    \
      ->UseRealTime()                                                                                    \
      ->MinTime(min_time)

// The side-by-side comparison of the performance target (docs/performance.md): every PFMG
// configuration, multigrid on 2 and 1 threads with a reused and a fresh solver object, CHOLMOD.
HFGRID_HYPRE(random, 1024, default, kPfmgDefault, 2.0);
HFGRID_HYPRE(random, 1024, rbgs, kPfmgRbgs, 2.0);
HFGRID_HYPRE(random, 1024, rbgs_rap1, kPfmgRbgsRap1, 2.0);
HFGRID_MG_CHECKED(random, 1024, 2threads, 2, false, 2.0);
HFGRID_MG_CHECKED(random, 1024, 2threads_fresh, 2, true, 2.0);
HFGRID_MG_CHECKED(random, 1024, 1thread, 1, false, 2.0);
HFGRID_MG_CHECKED(random, 1024, 1thread_fresh, 1, true, 2.0);
BENCHMARK_CAPTURE(BM_Cholmod, random_1024, std::string("random"), V{1024, 1024})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(2);

// The same comparison on the empty map and at 2048^2: hypre's fastest configuration on random_1024
// (kPfmgRbgs; an HFGRID_HYPRE line with another name and configuration runs the others) against
// multigrid on 1 and 2 threads.
#define HFGRID_SIDE_BY_SIDE(map, n, min_time)             \
  HFGRID_HYPRE(map, n, rbgs, kPfmgRbgs, min_time);        \
  HFGRID_MG_CHECKED(map, n, 1thread, 1, false, min_time); \
  HFGRID_MG_CHECKED(map, n, 2threads, 2, false, min_time)
HFGRID_SIDE_BY_SIDE(random, 2048, 1.0);
HFGRID_SIDE_BY_SIDE(empty, 1024, 2.0);
HFGRID_SIDE_BY_SIDE(empty, 2048, 1.0);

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
