// hfgrid solve: the harmonic field of a map by one of the digital solvers.
#include <cmath>
#include <limits>

#include "cli_common.h"
#include "hfgrid/core/error.h"
#include "hfgrid/core/field.h"
#include "hfgrid/core/npy.h"
#include "hfgrid/core/png_image.h"

namespace hfgrid::cli {

namespace {

struct SolveOptions {
  MapOptions map;
  std::vector<std::string> goals;
  std::string bc = "dirichlet";
  double k = 0.5;
  std::string method = "cholmod";
  SolverParams params;
  std::string out, out_log, png;
  bool json = false;
};

int run_solve(const SolveOptions& o, const CLI::App& cmd) {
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
  note(std::string(method_name(method)) + ": " + rep.reason + ", relative residual " + std::to_string(rep.residual) +
       ", " + std::to_string(rep.seconds) + " s");
  if (!o.out.empty()) write_npy_field(o.out, res.field.shape, res.field.phi_values());
  if (!o.out_log.empty()) {
    // log(1 - phi) = log(u): -inf where u is 0 (obstacles, or where u underflows in double).
    std::vector<double> lg(res.field.u.size());
    for (std::size_t i = 0; i < lg.size(); ++i)
      lg[i] = res.field.u[i] > 0.0 ? std::log(res.field.u[i]) : -std::numeric_limits<double>::infinity();
    write_npy_field(o.out_log, res.field.shape, lg);
  }
  if (!o.png.empty()) {
    FieldPngOptions po;
    po.scale = FieldScale::LogOneMinus;  // resolves phi near 1, where a Dirichlet field spends its corridors
    write_field_png(o.png, grid, res.field.phi_values(), po);
  }
  if (o.json) {
    print_json({{"method", method_name(method)},
                {"bc", boundary_mix_name(mix)},
                {"converged", static_cast<bool>(rep)},
                {"status", to_string(rep.status)},
                {"reason", rep.reason},
                {"iterations", rep.iterations},
                {"residual", rep.residual},
                {"solve_s", rep.seconds},
                {"cells", grid.size()},
                {"free_cells", res.free_cells}});
  }
  return rep ? kOk : kFailed;
}

}  // namespace

void add_solve_command(CLI::App& app, std::function<int()>& run) {
  auto o = std::make_shared<SolveOptions>();
  auto* cmd = app.add_subcommand("solve", "Solve Laplace's equation on a map's free cells (the harmonic field)");
  add_map_options(*cmd, o->map);
  cmd->add_option("--goal", o->goals, "Goal cell X,Y[,Z...] (repeatable)")->required();
  cmd->add_option("--bc", o->bc, "Obstacle boundary condition: dirichlet|neumann|mixed|given (given: as the .npy codes say)")->capture_default_str();
  cmd->add_option("--k", o->k, "Mixing weight of eq. (9), phi = k phi_D + (1-k) phi_N (with --bc mixed)")
      ->capture_default_str();
  cmd->add_option("--method", o->method, "Solver: cholmod|jacobi|gs|sor|rbsor|mg")->capture_default_str();
  cmd->add_option("--omega", o->params.omega, "SOR relaxation factor (0 < omega < 2)")->capture_default_str();
  cmd->add_option("--tol", o->params.tol, "Relative residual to stop at (iterative methods)")->capture_default_str();
  cmd->add_option("--max-iter", o->params.max_iter, "Iteration limit (0: the method's default)")
      ->capture_default_str();
  cmd->add_option("--out", o->out, "Write phi as a float64 .npy");
  cmd->add_option("--out-log", o->out_log, "Write log(1 - phi) as a float64 .npy");
  cmd->add_option("--png", o->png, "Write a picture of the field");
  cmd->add_flag("--json", o->json, "Print one JSON object on stdout");
  cmd->callback([o, cmd, &run] { run = [o, cmd] { return run_solve(*o, *cmd); }; });
}

}  // namespace hfgrid::cli
