// hfgrid arm: harmonic-function planning for planar and spatial arms in their configuration
// spaces (Connolly & Grupen 1993, §2, Figs. 1-5). docs/paper-figures.md.
#include <chrono>
#include <cmath>
#include <optional>

#include "cli_common.h"
#include "hfgrid/arm/problem.h"
#include "hfgrid/core/error.h"
#include "hfgrid/core/map_io.h"
#include "hfgrid/core/npy.h"

namespace hfgrid::cli {

namespace {

struct ArmOptions {
  std::string workspace, boxes, voxels;
  double resolution_m = 1.0;
  std::string origin;
  bool invert = false;
  double threshold = 0.5;
  std::string links, widths, base, limits;
  std::string start_joints, goal_joints, goal_xy, goal_xyz;
  double goal_size_m = 0.0;
  std::string cspace_res;
  std::string bc = "dirichlet";
  double k = 0.5;
  std::string cspace_out, png;
  int frames = 8;
  int scale = 0;
  bool json = false;
};

std::vector<Index> parse_res(const std::string& text, Index fallback) {
  if (text.empty()) return {fallback};
  std::vector<Index> out;
  for (double v : parse_number_list(text, "--cspace-res")) {
    if (v != std::floor(v) || v < 2 || v > 4096)
      throw InputError("--cspace-res: " + std::to_string(v) + " is not a cell count in [2, 4096]");
    out.push_back(static_cast<Index>(v));
  }
  return out;
}

std::vector<double> fixed_list(const std::string& text, std::size_t n, const std::string& what) {
  auto v = parse_number_list(text, what);
  if (v.size() != n)
    throw InputError(what + ": needs " + std::to_string(n) + " values, got " + std::to_string(v.size()) +
                     " ('" + text + "')");
  return v;
}

int run_arm(const ArmOptions& o, const CLI::App& cmd) {
  BoundaryMix mix = parse_boundary_mix(o.bc);
  if (cmd.count("--k")) {
    if (!cmd.count("--bc")) mix = BoundaryMix::Mixed;  // --k alone selects eq. (9)
    if (mix != BoundaryMix::Mixed) throw InputError("--k: applies to --bc mixed only");
  }
  if (mix == BoundaryMix::Given)
    throw InputError("--bc given: an arm's C-space has Dirichlet obstacles only");
  const bool spatial = !o.boxes.empty() || !o.voxels.empty();
  if (spatial == !o.workspace.empty())
    throw InputError("give exactly one of --workspace (planar arm), --boxes or --voxels (spatial arm)");
  if (!o.boxes.empty() && !o.voxels.empty()) throw InputError("--boxes and --voxels: give one");
  const int goals = !o.goal_joints.empty() + !o.goal_xy.empty() + !o.goal_xyz.empty();
  if (goals != 1)
    throw InputError("give exactly one goal: --goal-joints, --goal-xy (planar) or --goal-xyz (spatial)");
  if (spatial && !o.goal_xy.empty())
    throw InputError("--goal-xy: for a planar arm; a spatial arm takes --goal-xyz");
  if (!spatial && !o.goal_xyz.empty())
    throw InputError("--goal-xyz: for the spatial arm; a planar arm takes --goal-xy");
  const auto links = parse_number_list(o.links, "--links");
  const int dof = spatial ? 3 : static_cast<int>(links.size());
  if (spatial && links.size() != 3)
    throw InputError("--links: the spatial arm takes H,L2,L3 (column height, upper arm, forearm; metres)");
  const auto start = fixed_list(o.start_joints, static_cast<std::size_t>(dof), "--start-joints");
  std::optional<std::vector<double>> goal_q;
  if (!o.goal_joints.empty())
    goal_q = fixed_list(o.goal_joints, static_cast<std::size_t>(dof), "--goal-joints");
  std::vector<JointRange> ranges(static_cast<std::size_t>(dof), JointRange::full_rotation());
  if (!o.limits.empty()) ranges = parse_joint_ranges(o.limits, dof, "--limits");
  std::vector<double> widths(static_cast<std::size_t>(dof), 0.0);
  if (!o.widths.empty()) widths = fixed_list(o.widths, static_cast<std::size_t>(dof), "--widths");

  ArmProblem pb;
  pb.start_rad = start;
  pb.goal_joints_rad = goal_q;
  pb.plan.mix = mix;
  pb.plan.k = o.k;
  if (!spatial) {
    PlanarArm& parm = pb.planar.emplace();
    parm.lengths_m = links;
    parm.widths_m = widths;
    parm.joints = ranges;
    if (!o.base.empty()) {
      const auto b = fixed_list(o.base, 2, "--base");
      parm.base_m = {b[0], b[1]};
    }
    parm.validate();
    MapLoadOptions lo;
    lo.invert = o.invert;
    lo.threshold = o.threshold;
    MapMetadata meta;
    Grid g = load_map(o.workspace, lo, &meta);
    if (g.dims() != 2) throw InputError(where(o.workspace, 0, "a planar arm's workspace must be a 2-D map"));
    if (meta.metric) {
      if (cmd.count("--resolution") || cmd.count("--origin"))
        throw InputError("--resolution/--origin: " + o.workspace + " gives its own resolution and origin");
    } else {
      meta.resolution_m = o.resolution_m;
      meta.origin = {0, 0, 0};
      if (!o.origin.empty()) {
        const auto v = fixed_list(o.origin, 2, "--origin");
        meta.origin = {v[0], v[1], 0};
      }
    }
    pb.workspace_2d = Workspace2D(std::move(g), meta);
    pb.cspace_cells = parse_res(o.cspace_res, dof == 2 ? 128 : 64);
    if (!goal_q) {
      const auto v = fixed_list(o.goal_xy, 2, "--goal-xy");
      pb.goal_xy_m = std::array<double, 2>{v[0], v[1]};
    }
  } else {
    SpatialArm& sarm = pb.spatial.emplace();
    sarm.column_m = links[0];
    sarm.lengths_m = {links[1], links[2]};
    sarm.widths_m = {widths[0], widths[1], widths[2]};
    sarm.joints = {ranges[0], ranges[1], ranges[2]};
    if (!o.base.empty()) {
      const auto b = fixed_list(o.base, 3, "--base");
      sarm.base_m = {b[0], b[1], b[2]};
    }
    sarm.validate();
    if (!o.boxes.empty()) {
      if (cmd.count("--resolution") || cmd.count("--origin"))
        throw InputError("--resolution/--origin: apply to --voxels (and plain-image workspaces) only");
      pb.workspace_3d = Workspace3D::read_boxes_json(o.boxes);
    } else {
      std::array<double, 3> org{0, 0, 0};
      if (!o.origin.empty()) {
        const auto v = fixed_list(o.origin, 3, "--origin");
        org = {v[0], v[1], v[2]};
      }
      pb.workspace_3d = Workspace3D::from_voxels(read_npy_grid(o.voxels), o.resolution_m, org);
    }
    pb.cspace_cells = parse_res(o.cspace_res, 64);
    if (!goal_q) {
      const auto v = fixed_list(o.goal_xyz, 3, "--goal-xyz");
      pb.goal_xyz_m = std::array<double, 3>{v[0], v[1], v[2]};
      if (cmd.count("--goal-size")) pb.goal_size_m = o.goal_size_m;
    }
  }
  const ArmSolution sol = solve_arm_problem(pb, [&o](const ArmCSpace& cs) {
    note("C-space " + cs.grid.shape().to_string() + ": " +
         std::to_string(cs.grid.count(CellKind::DirichletObstacle)) + " of " +
         std::to_string(cs.grid.size()) + " cells occupied, built in " + std::to_string(cs.seconds) + " s");
    if (!o.cspace_out.empty()) write_npy_grid(o.cspace_out, cs.grid);
  });
  const ArmCSpace& cs = sol.cspace;
  const ArmPlanResult& r = sol.plan;
  if (r.goal_cells_dropped > 0)
    note("warning: " + std::to_string(r.goal_cells_dropped) + " of " + std::to_string(sol.goal_cells.size()) +
         " goal cells lie in C-space obstacles: dropped (inaccessible)");
  note(std::to_string(r.goal_cells) + " goal cells; " + r.reason + "; plan " + std::to_string(r.plan_s) +
       " s");
  if (!o.png.empty()) write_arm_pictures(o.png, pb, sol, o.frames, o.scale);
  if (o.json) {
    nlohmann::json j{{"reachable", r.reachable},
                     {"reached", r.reached},
                     {"reason", r.reason},
                     {"escapes", r.escapes},
                     {"joint_path", r.joint_path},
                     {spatial ? "xyz_path" : "xy_path", sol.effector_path_m},
                     {"goal_cells", r.goal_cells},
                     {"goal_cells_dropped", r.goal_cells_dropped},
                     {"cspace_shape", cs.grid.shape().to_string()},
                     {"cspace_occupied", cs.grid.count(CellKind::DirichletObstacle)},
                     {"cspace_s", cs.seconds},
                     {"field_s", r.field_s},
                     {"plan_s", r.plan_s}};
    print_json(j);
  }
  if (!r.reachable) return kOk;
  return r.reached ? kOk : kFailed;
}

}  // namespace

void add_arm_command(CLI::App& app, std::function<int()>& run) {
  auto o = std::make_shared<ArmOptions>();
  auto* cmd = app.add_subcommand(
      "arm", "Plan for a planar (2-3 links) or spatial (yaw + 2 pitch) arm in its C-space");
  cmd->add_option("--workspace", o->workspace,
                  "Planar workspace map: ROS .yaml, .pgm, .png, .map or 2-D .npy");
  cmd->add_option("--boxes", o->boxes,
                  "Spatial workspace: JSON list of boxes {\"min\": [x,y,z], \"max\": [x,y,z]} (m)");
  cmd->add_option("--voxels", o->voxels,
                  "Spatial workspace: 3-D .npy of cell codes (x fastest), with --resolution/--origin");
  cmd->add_option("--resolution", o->resolution_m, "Metres per cell of a plain image / .map / .npy workspace")
      ->capture_default_str();
  cmd->add_option("--origin", o->origin,
                  "X,Y (X,Y,Z for voxels): metric position of the lower-left cell's corner");
  cmd->add_flag("--invert", o->invert, "Images: bright pixels are blocked");
  cmd->add_option("--threshold", o->threshold, "Images: grey level (0..1] below which a pixel is blocked")
      ->capture_default_str();
  cmd->add_option("--links", o->links,
                  "Link lengths L1,L2[,L3] (m); spatial arm: H,L2,L3 (column, upper arm, forearm)")
      ->required();
  cmd->add_option("--widths", o->widths, "Link widths W1,W2[,W3] (m): capsule diameters (default 0)");
  cmd->add_option("--base", o->base, "Base position X,Y (spatial: X,Y,Z), metres (default the origin)");
  cmd->add_option("--limits", o->limits,
                  "Joint ranges, one per joint: full or LO:HI (rad), e.g. full,-2.5:2.5");
  cmd->add_option("--start-joints", o->start_joints, "Start joint angles A1,A2[,A3] (rad, CCW)")->required();
  cmd->add_option("--goal-joints", o->goal_joints, "Goal joint angles A1,A2[,A3] (rad)");
  cmd->add_option("--goal-xy", o->goal_xy, "Planar goal: end-effector position X,Y (m)");
  cmd->add_option("--goal-xyz", o->goal_xyz, "Spatial goal: end-effector position X,Y,Z (m)");
  cmd->add_option("--goal-size", o->goal_size_m,
                  "Boxes workspace: side (m) of the goal cube around --goal-xyz "
                  "(default 0.02)");
  cmd->add_option("--cspace-res", o->cspace_res,
                  "C-space cells per joint: N or N1,N2[,N3] (default 128 for 2 joints, 64 for 3)");
  cmd->add_option("--bc", o->bc, "Obstacle boundary condition: dirichlet|neumann|mixed")
      ->capture_default_str();
  cmd->add_option("--k", o->k, "eq. (9) weight phi = k phi_D + (1-k) phi_N (selects --bc mixed)")
      ->capture_default_str();
  cmd->add_option("--cspace-out", o->cspace_out,
                  "Write the C-space as a .npy of cell-kind codes (joint 1 = axis 0)");
  cmd->add_option("--png", o->png, "Write PREFIX_cspace.png, PREFIX_workspace.png, PREFIX_joints.png");
  cmd->add_option("--frames", o->frames, "Arm frames drawn along the path in PREFIX_workspace.png")
      ->capture_default_str();
  cmd->add_option("--scale", o->scale, "Pixels per C-space cell in PREFIX_cspace.png (0: automatic)");
  cmd->add_flag("--json", o->json, "Print one JSON object on stdout");
  cmd->callback([o, cmd, &run] { run = [o, cmd] { return run_arm(*o, *cmd); }; });
}

}  // namespace hfgrid::cli
