// hfgrid arm: harmonic-function planning for planar and spatial arms in their configuration
// spaces (Connolly & Grupen 1993, §2, Figs. 1-5). docs/paper-figures.md.
#include <chrono>
#include <cmath>
#include <optional>

#include "cli_common.h"
#include "hfgrid/core/error.h"
#include "hfgrid/core/map_io.h"
#include "hfgrid/core/npy.h"
#include "hfgrid/core/png_image.h"
#include "hfgrid/arm/cspace.h"
#include "hfgrid/arm/plan.h"
#include "hfgrid/arm/render.h"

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

  ArmCSpace cs;
  std::vector<GoalConfig> goal_cells;
  PlanarArm parm;
  SpatialArm sarm;
  Workspace2D ws2;
  Workspace3D ws3;
  std::optional<std::array<double, 2>> goal_xy;
  std::optional<std::array<double, 3>> goal_xyz;
  if (!spatial) {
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
    ws2 = Workspace2D(std::move(g), meta);
    cs = build_planar_cspace(parm, ws2, parse_res(o.cspace_res, dof == 2 ? 128 : 64));
    if (goal_q) {
      goal_cells = {joint_goal(cs, *goal_q)};
    } else {
      const auto v = fixed_list(o.goal_xy, 2, "--goal-xy");
      goal_xy = std::array<double, 2>{v[0], v[1]};
      goal_cells = planar_goal_cells(cs, parm, ws2, *goal_xy);
    }
  } else {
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
      ws3 = Workspace3D::read_boxes_json(o.boxes);
    } else {
      std::array<double, 3> org{0, 0, 0};
      if (!o.origin.empty()) {
        const auto v = fixed_list(o.origin, 3, "--origin");
        org = {v[0], v[1], v[2]};
      }
      ws3 = Workspace3D::from_voxels(read_npy_grid(o.voxels), o.resolution_m, org);
    }
    cs = build_spatial_cspace(sarm, ws3, parse_res(o.cspace_res, 64));
    if (goal_q) {
      goal_cells = {joint_goal(cs, *goal_q)};
    } else {
      const auto v = fixed_list(o.goal_xyz, 3, "--goal-xyz");
      goal_xyz = std::array<double, 3>{v[0], v[1], v[2]};
      const double cube = cmd.count("--goal-size") ? o.goal_size_m : 0.02;
      goal_cells = spatial_goal_cells(cs, sarm, ws3, *goal_xyz, cube);
    }
  }
  note("C-space " + cs.grid.shape().to_string() + ": " +
       std::to_string(cs.grid.count(CellKind::DirichletObstacle)) + " of " + std::to_string(cs.grid.size()) +
       " cells occupied, built in " + std::to_string(cs.seconds) + " s");
  if (!o.cspace_out.empty()) write_npy_grid(o.cspace_out, cs.grid);
  if (goal_cells.empty())
    throw InputError(
        spatial ? "--goal-xyz: no configuration of the arm puts the end effector there (out of reach)"
                : "--goal-xy: no configuration of the arm puts the end effector there (out of reach)");

  ArmPlanParams pp;
  pp.mix = mix;
  pp.k = o.k;
  const ArmPlanResult r = plan_arm(cs, start, goal_cells, pp);
  if (r.goal_cells_dropped > 0)
    note("warning: " + std::to_string(r.goal_cells_dropped) + " of " + std::to_string(goal_cells.size()) +
         " goal cells lie in C-space obstacles: dropped (inaccessible)");
  note(std::to_string(r.goal_cells) + " goal cells; " + r.reason + "; plan " + std::to_string(r.plan_s) +
       " s");

  nlohmann::json jp = nlohmann::json::array(), cart = nlohmann::json::array();
  for (const auto& q : r.joint_path) {
    jp.push_back(q);
    if (!spatial) {
      const auto p = parm.end_effector(q);
      cart.push_back({p[0], p[1]});
    } else {
      const auto p = sarm.end_effector({q[0], q[1], q[2]});
      cart.push_back({p[0], p[1], p[2]});
    }
  }
  if (!o.png.empty()) {
    const int cscale =
        o.scale > 0
            ? o.scale
            : static_cast<int>(std::max<Index>(1, 512 / std::max(cs.axes[0].cells, cs.axes[1].cells)));
    write_png(o.png + "_cspace.png",
              render_arm_cspace(cs, r.grid, r.joint_path, cscale, r.dropped_goal_cells));
    if (!spatial) {
      const Index ext = std::max(ws2.grid().shape().extent(0), ws2.grid().shape().extent(1));
      const int wscale = static_cast<int>(std::max<Index>(1, 640 / ext));
      write_png(o.png + "_workspace.png",
                render_planar_workspace(ws2, parm, r.joint_path, o.frames, wscale, goal_xy));
    } else {
      write_png(o.png + "_workspace.png",
                render_spatial_workspace(ws3, sarm, r.joint_path, o.frames, 480, goal_xyz));
    }
    write_png(o.png + "_joints.png", render_joint_plot(cs, r.joint_path, 800, 300));
  }
  if (o.json) {
    nlohmann::json j{{"reachable", r.reachable},
                     {"reached", r.reached},
                     {"reason", r.reason},
                     {"escapes", r.escapes},
                     {"joint_path", jp},
                     {spatial ? "xyz_path" : "xy_path", cart},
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
