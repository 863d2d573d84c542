// Arms: the conservative C-space of a planar arm on a workspace map or of the spatial arm among
// boxes or voxels, and the plan in it, as one call each (arm/problem.h solve_arm_problem, the call
// `hfgrid arm` makes: host/app/cmd_arm.cpp). Joint angles in radians, lengths in metres.
#include "common.h"
#include "hfgrid/arm/problem.h"
#include "hfgrid/core/error.h"

namespace hfgrid::python {

namespace {

struct PyArmSolution {
  bool reachable = false, reached = false;
  std::string reason;
  Index escapes = 0, goal_cells = 0, goal_cells_dropped = 0;
  py::object joint_path, effector_path_m, cspace;
  double cspace_s = 0.0, field_s = 0.0, plan_s = 0.0;
};

py::array_t<double> rows_array(const std::vector<std::vector<double>>& rows, py::ssize_t width) {
  std::vector<double> flat;
  flat.reserve(rows.size() * static_cast<std::size_t>(width));
  for (const auto& r : rows) flat.insert(flat.end(), r.begin(), r.end());
  return path_array(std::move(flat), static_cast<int>(width));
}

std::vector<double> fixed(const std::vector<double>& v, std::size_t n, const std::string& what) {
  if (v.size() != n)
    throw InputError(what + ": needs " + std::to_string(n) + " values, got " + std::to_string(v.size()));
  return v;
}

std::vector<Index> cspace_cells(const std::vector<Index>& cells, Index fallback) {
  if (cells.empty()) return {fallback};
  for (Index c : cells)
    if (c < 2 || c > 4096)
      throw InputError("cspace_cells: " + std::to_string(c) + " is not a cell count in [2, 4096]");
  return cells;
}

void set_plan(ArmProblem& pb, const std::string& bc, double k) {
  pb.plan.mix = parse_boundary_mix(bc, "bc");
  if (pb.plan.mix == BoundaryMix::Given)
    throw InputError("bc given: an arm's C-space has Dirichlet obstacles only");
  pb.plan.k = k;
}

std::vector<JointRange> ranges(const std::optional<std::string>& limits, int dof) {
  if (!limits) return std::vector<JointRange>(static_cast<std::size_t>(dof), JointRange::full_rotation());
  return parse_joint_ranges(*limits, dof, "limits");
}

PyArmSolution solve(const ArmProblem& pb) {
  ArmSolution sol = without_gil([&] { return solve_arm_problem(pb); });
  const int dof = sol.cspace.dims();
  PyArmSolution out;
  out.reachable = sol.plan.reachable;
  out.reached = sol.plan.reached;
  out.reason = sol.plan.reason;
  out.escapes = sol.plan.escapes;
  out.goal_cells = sol.plan.goal_cells;
  out.goal_cells_dropped = sol.plan.goal_cells_dropped;
  out.joint_path = rows_array(sol.plan.joint_path, dof);
  out.effector_path_m = rows_array(sol.effector_path_m, pb.planar ? 2 : 3);
  out.cspace_s = sol.cspace.seconds;
  out.field_s = sol.plan.field_s;
  out.plan_s = sol.plan.plan_s;
  out.cspace = cells_array(std::move(sol.cspace.grid));
  return out;
}

}  // namespace

void bind_arm(py::module_& m) {
  py::class_<PyArmSolution>(m, "ArmSolution",
                            "An arm plan (arm/problem.h ArmSolution; the keys of arm --json).")
      .def_readonly("reachable", &PyArmSolution::reachable)
      .def_readonly("reached", &PyArmSolution::reached)
      .def_readonly("reason", &PyArmSolution::reason)
      .def_readonly("escapes", &PyArmSolution::escapes)
      .def_readonly("joint_path", &PyArmSolution::joint_path,
                    "(n, dof) radians, full joints wrapped to [-pi, pi)")
      .def_readonly("effector_path_m", &PyArmSolution::effector_path_m,
                    "(n, 2) planar or (n, 3) spatial, metres")
      .def_readonly("cspace", &PyArmSolution::cspace,
                    "the C-space's cell codes, uint8, joint 1 fastest: shape (n2, n1) or (n3, n2, n1)")
      .def_readonly("goal_cells", &PyArmSolution::goal_cells)
      .def_readonly("goal_cells_dropped", &PyArmSolution::goal_cells_dropped,
                    "goal cells in C-space obstacles")
      .def_readonly("cspace_s", &PyArmSolution::cspace_s)
      .def_readonly("field_s", &PyArmSolution::field_s)
      .def_readonly("plan_s", &PyArmSolution::plan_s)
      .def("__bool__", [](const PyArmSolution& s) { return s.reached; });

  m.def(
      "plan_planar_arm",
      [](const PyMap& workspace, const std::vector<double>& links_m, const std::vector<double>& start_rad,
         std::optional<std::vector<double>> goal_joints_rad, std::optional<std::array<double, 2>> goal_xy_m,
         std::optional<std::vector<double>> widths_m, std::array<double, 2> base_m,
         std::optional<std::string> limits, const std::vector<Index>& cells, const std::string& bc, double k,
         std::optional<double> resolution_m, std::array<double, 2> origin_m) {
        if (workspace.grid.dims() != 2) throw InputError("workspace: a planar arm's workspace is a 2-D map");
        if (goal_joints_rad.has_value() == goal_xy_m.has_value())
          throw InputError("give exactly one goal: goal_joints_rad or goal_xy_m");
        const auto dof = links_m.size();
        ArmProblem pb;
        PlanarArm& arm = pb.planar.emplace();
        arm.lengths_m = links_m;
        arm.widths_m = widths_m ? fixed(*widths_m, dof, "widths_m") : std::vector<double>(dof, 0.0);
        arm.base_m = base_m;
        arm.joints = ranges(limits, static_cast<int>(dof));
        arm.validate();
        MapMetadata meta = workspace.meta;
        if (meta.metric) {
          if (resolution_m)
            throw InputError("resolution_m: the workspace map gives its own resolution and origin");
        } else {
          meta.resolution_m = resolution_m.value_or(1.0);
          meta.origin = {origin_m[0], origin_m[1], 0.0};
        }
        pb.workspace_2d = Workspace2D(workspace.grid, meta);
        pb.start_rad = fixed(start_rad, dof, "start_rad");
        if (goal_joints_rad) pb.goal_joints_rad = fixed(*goal_joints_rad, dof, "goal_joints_rad");
        pb.goal_xy_m = goal_xy_m;
        pb.cspace_cells = cspace_cells(cells, dof == 2 ? 128 : 64);
        set_plan(pb, bc, k);
        return solve(pb);
      },
      py::arg("workspace"), py::arg("links_m"), py::arg("start_rad"), py::arg("goal_joints_rad") = py::none(),
      py::arg("goal_xy_m") = py::none(), py::arg("widths_m") = py::none(),
      py::arg("base_m") = std::array<double, 2>{0, 0}, py::arg("limits") = py::none(),
      py::arg("cspace_cells") = std::vector<Index>{}, py::arg("bc") = "dirichlet", py::arg("k") = 0.5,
      py::arg("resolution_m") = py::none(), py::arg("origin_m") = std::array<double, 2>{0, 0},
      "A planar arm (2 or 3 links) on a 2-D workspace map: C-space and plan (`hfgrid arm --workspace`). "
      "limits as "
      "the CLI's --limits ('full,-2.5:2.5'); cspace_cells: one count for every joint or one per joint "
      "(default 128 "
      "for 2 joints, 64 for 3); resolution_m/origin_m for a map without a metric frame.");

  m.def(
      "plan_spatial_arm",
      [](const std::vector<double>& links_m, const std::vector<double>& start_rad,
         std::optional<std::vector<std::pair<std::array<double, 3>, std::array<double, 3>>>> boxes,
         std::shared_ptr<PyMap> voxels, double resolution_m, std::array<double, 3> origin_m,
         std::optional<std::vector<double>> goal_joints_rad, std::optional<std::array<double, 3>> goal_xyz_m,
         double goal_size_m, std::optional<std::vector<double>> widths_m, std::array<double, 3> base_m,
         std::optional<std::string> limits, const std::vector<Index>& cells, const std::string& bc,
         double k) {
        if (boxes.has_value() == static_cast<bool>(voxels))
          throw InputError("give exactly one workspace: boxes or voxels");
        if (goal_joints_rad.has_value() == goal_xyz_m.has_value())
          throw InputError("give exactly one goal: goal_joints_rad or goal_xyz_m");
        const auto l = fixed(links_m, 3, "links_m (H, L2, L3: column, upper arm, forearm)");
        const auto w = widths_m ? fixed(*widths_m, 3, "widths_m") : std::vector<double>(3, 0.0);
        const auto r = ranges(limits, 3);
        ArmProblem pb;
        SpatialArm& arm = pb.spatial.emplace();
        arm.column_m = l[0];
        arm.lengths_m = {l[1], l[2]};
        arm.widths_m = {w[0], w[1], w[2]};
        arm.base_m = base_m;
        arm.joints = {r[0], r[1], r[2]};
        arm.validate();
        if (boxes) {
          std::vector<Box3> bs;
          for (const auto& [lo, hi] : *boxes) bs.push_back({lo, hi});
          pb.workspace_3d = Workspace3D::from_boxes(std::move(bs));
        } else {
          if (voxels->grid.dims() != 3) throw InputError("voxels: a 3-D map (Z, Y, X)");
          pb.workspace_3d = Workspace3D::from_voxels(voxels->grid, resolution_m, origin_m);
        }
        pb.start_rad = fixed(start_rad, 3, "start_rad");
        if (goal_joints_rad) pb.goal_joints_rad = fixed(*goal_joints_rad, 3, "goal_joints_rad");
        pb.goal_xyz_m = goal_xyz_m;
        pb.goal_size_m = goal_size_m;
        pb.cspace_cells = cspace_cells(cells, 64);
        set_plan(pb, bc, k);
        return solve(pb);
      },
      py::arg("links_m"), py::arg("start_rad"), py::arg("boxes") = py::none(), py::arg("voxels") = py::none(),
      py::arg("resolution_m") = 1.0, py::arg("origin_m") = std::array<double, 3>{0, 0, 0},
      py::arg("goal_joints_rad") = py::none(), py::arg("goal_xyz_m") = py::none(),
      py::arg("goal_size_m") = 0.02, py::arg("widths_m") = py::none(),
      py::arg("base_m") = std::array<double, 3>{0, 0, 0}, py::arg("limits") = py::none(),
      py::arg("cspace_cells") = std::vector<Index>{}, py::arg("bc") = "dirichlet", py::arg("k") = 0.5,
      "The spatial arm (yaw + 2 pitch joints; links_m = column H, upper arm L2, forearm L3) among boxes "
      "[((x0, y0, z0), (x1, y1, z1)), ...] or a 3-D voxel map: C-space and plan (`hfgrid arm "
      "--boxes|--voxels`).");
}

}  // namespace hfgrid::python
