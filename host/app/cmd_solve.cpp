// hfgrid solve: the harmonic field of a map by one of the digital solvers.
#include <cmath>
#include <iostream>
#include <limits>

#include "cli_common.h"
#include "hfgrid/core/error.h"
#include "hfgrid/core/field.h"
#include "hfgrid/core/npy.h"
#include "hfgrid/core/png_image.h"
#if HFGRID_HAVE_MPI
#include "hfgrid/distributed/consensus.h"
#include "hfgrid/distributed/distributed_field.h"
#include "hfgrid/distributed/mpi_session.h"
#include "hfgrid/distributed/parallel_npy.h"
#endif
#include "hfgrid/planner/planning_field.h"

namespace hfgrid::cli {

namespace {

// The JSON object of `hfgrid solve --json` (its keys are part of the CLI's contract; the MPI path adds its
// own).
nlohmann::json solve_json(const SolveReport& rep, BoundaryMix mix, Index cells, Index free_cells) {
  return {{"method", rep.method},
          {"bc", to_string(mix)},
          {"converged", static_cast<bool>(rep)},
          {"status", to_string(rep.status)},
          {"reason", rep.reason},
          {"iterations", rep.iterations},
          {"residual", rep.residual},
          {"solve_s", rep.seconds},
          {"cells", cells},
          {"free_cells", free_cells}};
}

struct SolveOptions {
  MapOptions map;
  std::vector<std::string> goals;
  std::string bc = "dirichlet";
  double k = 0.5;
  std::string method = "cholmod";
  SolverParams params;
  std::string out, out_log, png;
  bool json = false;
  bool mpi = false;                 ///< solve across MPI ranks with hypre (under mpirun)
  std::string mpi_solver = "auto";  ///< auto|struct|boomeramg
  double mpi_memory_mib = 0.0;      ///< memory per rank, MiB; 0: the node's available memory / ranks
};

#if HFGRID_HAVE_MPI
int run_solve_mpi(const SolveOptions& o, const CLI::App& cmd);
#endif

int run_solve(const SolveOptions& o, const CLI::App& cmd) {
#if HFGRID_HAVE_MPI
  if (o.mpi) return run_solve_mpi(o, cmd);
#else
  if (o.mpi) throw_unbuilt("--mpi (distributed solves with hypre)", "HFGRID_WITH_MPI");
#endif
  const BoundaryMix mix = parse_boundary_mix(o.bc);
  if (cmd.count("--k") && mix != BoundaryMix::Mixed) throw InputError("--k: applies to --bc mixed only");
  const Method method = parse_method(o.method);
  Grid grid = load_grid(o.map);
  std::vector<Coord> goals;
  for (const auto& g : o.goals) goals.push_back(parse_coord(g, "--goal"));
  std::vector<std::string> warnings;
  place_goals(grid, goals, warnings);
  for (const auto& w : warnings) note("warning: " + w);

  const FieldResult res = compute_field(grid, mix, o.k, method, o.params);
  const auto& rep = res.report;
  note(std::string(to_string(method)) + ": " + rep.reason + ", relative residual " +
       std::to_string(rep.residual) + ", " + std::to_string(rep.seconds) + " s");
  if (!o.out.empty()) write_npy_field(o.out, res.field.shape, res.field.phi_values());
  if (!o.out_log.empty()) {
    // log(1 - phi) from the planner's wide-exponent solve (host/, docs/planner.md): finite in
    // every free cell that reaches a goal however small 1 - phi gets; -inf at obstacles and in
    // regions without flow. (The double field above underflows to u = 0 far from the goal.)
    const PlanningField wide = PlanningField::compute(grid, mix, o.k);
    write_npy_field(o.out_log, res.field.shape, wide.log_values());
  }
  if (!o.png.empty()) {
    FieldPngOptions po;
    po.scale = FieldScale::LogOneMinus;  // resolves phi near 1, where a Dirichlet field spends its corridors
    write_field_png(o.png, grid, res.field.phi_values(), po);
  }
  if (o.json) {
    print_json(solve_json(rep, mix, grid.size(), res.free_cells));
  }
  return rep ? kOk : kFailed;
}

#if HFGRID_HAVE_MPI
// The same problem solved across the ranks of MPI_COMM_WORLD by hypre (docs/scale-out.md). Every
// rank loads and checks the map; every failure is agreed by all ranks (consensus.h), so one bad
// rank stops them all with one error, printed by rank 0 (the others exit with the same code).
int run_solve_mpi(const SolveOptions& o, const CLI::App& cmd) {
  distributed::MpiSession mpi;
  const MPI_Comm comm = mpi.comm();
  const bool root = mpi.rank() == 0;
  try {
    BoundaryMix mix = BoundaryMix::Dirichlet;
    std::vector<std::string> warnings;
    const Grid grid = distributed::load_grid_everywhere(comm, [&] {
      mix = parse_boundary_mix(o.bc);
      if (cmd.count("--k") && mix != BoundaryMix::Mixed) throw InputError("--k: applies to --bc mixed only");
      if (cmd.count("--method")) throw InputError("--method: not used with --mpi (choose --mpi-solver)");
      if (cmd.count("--omega")) throw InputError("--omega: applies to the SOR methods, not to --mpi");
      Grid g = load_grid(o.map);
      std::vector<Coord> goals;
      for (const auto& text : o.goals) goals.push_back(parse_coord(text, "--goal"));
      place_goals(g, goals, warnings);
      distributed::parse_hypre_method(o.mpi_solver, g.dims());  // fails here, on every rank
      return g;
    });
    if (root)
      for (const auto& w : warnings) note("warning: " + w);
    const auto method = distributed::parse_hypre_method(o.mpi_solver, grid.dims());
    distributed::DistributedOptions dopt;
    dopt.memory_per_rank_bytes = o.mpi_memory_mib * 1048576.0;
    auto res = distributed::compute_field(comm, grid, mix, o.k, method, o.params, dopt);
    const auto& rep = res.report;
    if (root)
      note(rep.method + " on " + std::to_string(mpi.size()) + " ranks: " + rep.reason +
           ", relative residual " + std::to_string(rep.residual) + ", " + std::to_string(rep.seconds) + " s");

    const double t_write = distributed::wall_seconds();
    std::vector<double> phi(res.u.size());
    for (std::size_t i = 0; i < phi.size(); ++i) phi[i] = 1.0 - res.u[i];
    if (!o.out.empty()) distributed::write_npy_field_parallel(comm, o.out, res.partition, phi);
    if (!o.out_log.empty()) {
      // log(1 - phi) of the double field hypre computed: -inf where u <= 0. Unlike the
      // single-process wide-exponent path, an iterative solve resolves u only to about
      // tol * max(u) (docs/scale-out.md, "How deep the distributed field reaches").
      std::vector<double> lg(res.u.size());
      for (std::size_t i = 0; i < lg.size(); ++i)
        lg[i] = res.u[i] > 0.0 ? std::log(res.u[i]) : -std::numeric_limits<double>::infinity();
      distributed::write_npy_field_parallel(comm, o.out_log, res.partition, lg);
    }
    if (!o.png.empty()) {
      const auto whole = distributed::gather_field(comm, res.partition, phi);
      distributed::collectively(comm, [&] {
        if (!root) return;
        FieldPngOptions po;
        po.scale = FieldScale::LogOneMinus;
        write_field_png(o.png, grid, whole, po);
      });
    }
    res.rank_report.write_s = distributed::wall_seconds() - t_write;
    const auto ranks = distributed::gather_rank_reports(comm, res.rank_report);
    if (root && o.json) {
      nlohmann::json per_rank = nlohmann::json::array();
      for (const auto& r : ranks)
        per_rank.push_back({{"rank", r.rank},
                            {"cells", r.cells},
                            {"unknowns", r.unknowns},
                            {"assemble_s", r.times.assemble_s},
                            {"setup_s", r.times.setup_s},
                            {"solve_s", r.times.solve_s},
                            {"write_s", r.write_s}});
      nlohmann::json j = solve_json(rep, mix, grid.size(), res.free_cells);
      j.update({{"unknowns", res.unknowns},
                {"floating_cells", res.floating_cells},
                {"ranks", mpi.size()},
                {"process_grid", res.partition.procs()},
                {"per_rank", per_rank}});
      print_json(j);
    }
    return rep ? kOk : kFailed;
  } catch (const InputError& e) {
    // Every rank holds the same agreed error; rank 0 reports it here, before MpiSession's
    // MPI_Finalize (a fence across the ranks): mpirun aborts the whole job as soon as any rank
    // exits non-zero, so a message printed after the fence could be cut off with rank 0.
    if (root) std::cerr << "hfgrid: error: " << e.what() << std::endl;
    return kBadInput;
  } catch (const std::exception& e) {
    if (root) std::cerr << "hfgrid: failed: " << e.what() << std::endl;
    return kFailed;
  }
}

#endif

}  // namespace

void add_solve_command(CLI::App& app, std::function<int()>& run) {
  auto o = std::make_shared<SolveOptions>();
  auto* cmd =
      app.add_subcommand("solve", "Solve Laplace's equation on a map's free cells (the harmonic field)");
  add_map_options(*cmd, o->map);
  cmd->add_option("--goal", o->goals, "Goal cell X,Y[,Z...] (repeatable)")->required();
  cmd->add_option("--bc", o->bc,
                  "Obstacle boundary condition: dirichlet|neumann|mixed|given (given: as the .npy codes say)")
      ->capture_default_str();
  cmd->add_option("--k", o->k, "Mixing weight of eq. (9), phi = k phi_D + (1-k) phi_N (with --bc mixed)")
      ->capture_default_str();
  cmd->add_option("--method", o->method, "Solver: cholmod|jacobi|gs|sor|rbsor|mg")->capture_default_str();
  cmd->add_option("--omega", o->params.omega, "SOR relaxation factor (0 < omega < 2)")->capture_default_str();
  cmd->add_option("--tol", o->params.tol, "Relative residual to stop at (iterative methods)")
      ->capture_default_str();
  cmd->add_option("--max-iter", o->params.max_iter, "Iteration limit (0: the method's default)")
      ->capture_default_str();
  cmd->add_option("--out", o->out, "Write phi as a float64 .npy");
  cmd->add_option("--out-log", o->out_log, "Write log(1 - phi) as a float64 .npy");
  cmd->add_option("--png", o->png, "Write a picture of the field");
  cmd->add_flag("--json", o->json, "Print one JSON object on stdout");
  auto* mpi =
      cmd->add_flag("--mpi", o->mpi,
                    "Solve across MPI ranks with hypre (mpirun -np K hfgrid solve --mpi ...); the JSON "
                    "adds ranks and per-rank timings");
  cmd->add_option(
         "--mpi-solver", o->mpi_solver,
         "With --mpi: auto|struct|boomeramg (struct: PFMG-PCG, SMG-PCG with Neumann obstacles, 1-D to "
         "3-D; boomeramg: BoomerAMG-PCG, any dimension; auto: PFMG up to 3-D without Neumann obstacles, "
         "else BoomerAMG)")
      ->capture_default_str()
      ->needs(mpi);
  cmd->add_option(
         "--mpi-memory-per-rank", o->mpi_memory_mib,
         "With --mpi: memory a rank may use, MiB (0: the node's available memory shared by its ranks)")
      ->capture_default_str()
      ->needs(mpi);
  cmd->callback([o, cmd, &run] { run = [o, cmd] { return run_solve(*o, *cmd); }; });
}

}  // namespace hfgrid::cli
