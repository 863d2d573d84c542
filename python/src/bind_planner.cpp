// Planning: the Planner (planner.h: one field, many queries), plan_paths (plan_request.h: the call
// `hfgrid plan` makes), metric endpoints and paths (path_world, world_point_cell), MovingAI
// scenario sets (scenario_runner.h: `hfgrid plan --scen`).
#include "common.h"
#include "hfgrid/core/error.h"
#include "hfgrid/planner/plan_request.h"
#include "hfgrid/planner/scenario_runner.h"

namespace hfgrid::python {

namespace {

struct PyPlanner {
  Planner planner;
  MapMetadata meta;
  std::vector<std::string> warnings;
  double field_s = 0.0;
};

struct PyValidity {
  Index reachable_cells = 0, reached_cells = 0, cells_with_escapes = 0;
  double percent = 0.0, seconds = 0.0;
  py::object failed_cells;
};

PyValidity validity_to_python(ValidityReport&& v) {
  PyValidity out;
  out.reachable_cells = v.reachable_cells;
  out.reached_cells = v.reached_cells;
  out.cells_with_escapes = v.cells_with_escapes;
  out.percent = v.percent;
  out.seconds = v.seconds;
  const auto n = static_cast<py::ssize_t>(v.failed_cells.size());
  out.failed_cells = owning_array(std::move(v.failed_cells), {n});
  return out;
}

struct PyPlanResponse {
  std::vector<PyPlanResult> results;
  std::vector<std::string> warnings;
  double field_s = 0.0;
  std::optional<PyValidity> validity;
  bool any_failed = false;
};

BoundaryMix plan_mix(const std::string& bc, double k) {
  const BoundaryMix mix = parse_boundary_mix(bc, "bc");
  if (!(k >= 0.0 && k <= 1.0)) throw InputError("k: must lie in [0, 1], got " + std::to_string(k));
  return mix;
}

std::vector<PyPlanResult> plan_all(const PyPlanner& p, const std::vector<Coord>& starts) {
  // every start checked before any query (as plan_paths does), then the queries without the GIL
  for (const auto& s : starts) {
    if (static_cast<int>(s.size()) != p.planner.grid().dims())
      throw InputError("start " + format_coord(s) + ": has " + std::to_string(s.size()) +
                       " coordinates, the map has " + std::to_string(p.planner.grid().dims()) + " axes");
    if (!p.planner.grid().shape().contains(s))
      throw InputError("start " + format_coord(s) + ": outside the map " +
                       p.planner.grid().shape().to_string());
  }
  std::vector<PlanResult> rs = without_gil([&] {
    std::vector<PlanResult> out;
    out.reserve(starts.size());
    for (const auto& s : starts) out.push_back(p.planner.plan(s));
    return out;
  });
  std::vector<PyPlanResult> out;
  out.reserve(rs.size());
  for (auto& r : rs) out.push_back(to_python(std::move(r), p.meta, p.planner.grid()));
  return out;
}

py::array_t<double> scenario_path(const ScenarioResult& r) {
  std::vector<double> pts = r.path.points;
  return path_array(std::move(pts), r.path.dims);
}

}  // namespace

void bind_planner(py::module_& m) {
  py::class_<PyPlanResult>(m, "PlanResult", "One path query's answer (planner.h PlanResult).")
      .def_readonly("path", &PyPlanResult::path, "(n, dims) float64: points in cell coordinates (x first)")
      .def_readonly("path_world", &PyPlanResult::path_world,
                    "(n, 2) float64 in metres on a metric map, else None")
      .def_readonly("reached", &PyPlanResult::reached, "the path ends inside a goal cell")
      .def_readonly("reachable", &PyPlanResult::reachable, "the start's free region holds a goal")
      .def_readonly("reason", &PyPlanResult::reason)
      .def_readonly("escapes", &PyPlanResult::escapes, "neighbourhood searches used (paper §3)")
      .def_readonly("steps", &PyPlanResult::steps)
      .def_readonly("length", &PyPlanResult::length_cells, "path length, cells")
      .def_readonly("query_s", &PyPlanResult::query_s, "seconds")
      .def("__bool__", [](const PyPlanResult& r) { return r.reached; })
      .def("__repr__", [](const PyPlanResult& r) {
        return "PlanResult(reached=" + std::string(r.reached ? "True" : "False") +
               ", length=" + std::to_string(r.length_cells) + ", reason='" + r.reason + "')";
      });

  py::class_<PyValidity>(m, "ValidityReport", "% of reachable free cells whose streamline reaches a goal.")
      .def_readonly("percent", &PyValidity::percent)
      .def_readonly("reachable_cells", &PyValidity::reachable_cells)
      .def_readonly("reached_cells", &PyValidity::reached_cells)
      .def_readonly("cells_with_escapes", &PyValidity::cells_with_escapes)
      .def_readonly("seconds", &PyValidity::seconds)
      .def_readonly("failed_cells", &PyValidity::failed_cells, "flat cell indices (x fastest) that failed");

  py::class_<PyPlanResponse>(m, "PlanResponse", "The answer of plan_paths (plan_request.h PlanResponse).")
      .def_readonly("results", &PyPlanResponse::results, "one PlanResult per start, in order")
      .def_readonly("warnings", &PyPlanResponse::warnings, "goals dropped")
      .def_readonly("field_s", &PyPlanResponse::field_s, "field computed or read, seconds")
      .def_readonly("validity", &PyPlanResponse::validity, "ValidityReport with validity=True, else None")
      .def_readonly("any_failed", &PyPlanResponse::any_failed,
                    "a reachable start whose path did not reach a goal (the CLI's exit 1)");

  py::class_<PyPlanner>(
      m, "Planner",
      "The harmonic planner (planner.h): the field of a map and its goals, computed once at "
      "construction (GIL released), then many path queries.")
      .def(py::init([](const PyMap& map, const py::object& goals, const std::string& bc, double k,
                       std::optional<std::string> field_path) {
             const BoundaryMix mix = plan_mix(bc, k);
             const std::vector<Coord> gs = coords_arg(goals, "goals");
             auto p = std::make_unique<PyPlanner>();
             p->meta = map.meta;
             without_gil([&] {
               p->planner.set_grid(map.grid);
               p->warnings = p->planner.set_goals(gs);
               p->planner.set_boundary(mix, k);
               if (field_path)
                 p->planner.load_field(*field_path);
               else
                 p->planner.compute_field();
               p->field_s = p->planner.field_stats().seconds;
               return 0;
             });
             warn_all(p->warnings);
             return p;
           }),
           py::arg("map"), py::arg("goals"), py::arg("bc") = "dirichlet", py::arg("k") = 0.5,
           py::arg("field_path") = py::none(),
           "bc: dirichlet|neumann|mixed (eq. (9) with weight k)|given; field_path: plan on a .npy field "
           "written "
           "earlier (phi, or log(1 - phi)) instead of computing it.")
      .def(
          "field_phi",
          [](const PyPlanner& p) {
            const Grid& g = p.planner.grid();
            std::vector<double> phi(static_cast<std::size_t>(g.size()));
            without_gil([&] {
              const PlanningField& f = p.planner.field();
              for (Index i = 0; i < g.size(); ++i)
                phi[static_cast<std::size_t>(i)] = 1.0 - f.value(i).to_double();
              return 0;
            });
            return owning_array(std::move(phi), numpy_shape(g.shape()));
          },
          "phi per cell (float64, the map's NumPy shape); far from the goal it rounds to 1: see field_log.")
      .def(
          "field_log",
          [](const PyPlanner& p) {
            auto lg = without_gil([&] { return p.planner.field().log_values(); });
            return owning_array(std::move(lg), numpy_shape(p.planner.grid().shape()));
          },
          "log(1 - phi) per cell from the wide-exponent field: finite wherever a goal is reachable, -inf at "
          "obstacles and in regions without a goal.")
      .def(
          "plan",
          [](const PyPlanner& p, const py::object& start) {
            return std::move(plan_all(p, {coord_arg(start, "start")}).front());
          },
          py::arg("start"),
          "One path from a start cell (x, y[, ...]); InputError outside the map or in an obstacle.")
      .def(
          "plan_many",
          [](const PyPlanner& p, const py::object& starts) {
            return plan_all(p, coords_arg(starts, "starts"));
          },
          py::arg("starts"),
          "Paths from many starts (a sequence of cells or an (n, dims) integer array) on the one field, in "
          "one "
          "call without the GIL.")
      .def(
          "validity",
          [](const PyPlanner& p, bool memoised) {
            return validity_to_python(without_gil([&] { return p.planner.validity(memoised); }));
          },
          py::arg("memoised") = true, "The validity score over every reachable free cell.")
      .def(
          "reachable",
          [](const PyPlanner& p, const py::object& cell) {
            const Coord c = coord_arg(cell, "cell");
            if (static_cast<int>(c.size()) != p.planner.grid().dims() ||
                !p.planner.grid().shape().contains(c))
              throw InputError("cell " + format_coord(c) + ": outside the map " +
                               p.planner.grid().shape().to_string());
            return p.planner.reachable(p.planner.grid().shape().index(c));
          },
          py::arg("cell"), "True when the cell's free region holds a goal.")
      .def_property_readonly(
          "map",
          [](const PyPlanner& p) {
            auto out = std::make_shared<PyMap>();
            out->grid = p.planner.grid();
            out->meta = p.meta;
            return out;
          },
          "The map the field is solved on (goals placed, obstacles of the boundary condition).")
      .def_readonly("warnings", &PyPlanner::warnings, "goals dropped (in obstacles)")
      .def_readonly("field_s", &PyPlanner::field_s, "field computed or read, seconds");

  m.def(
      "plan_paths",
      [](const PyMap& map, const py::object& goals, const py::object& starts, const std::string& bc, double k,
         std::optional<std::string> field_path, bool validity) {
        PlanRequest req;
        req.grid = map.grid;
        req.goals = coords_arg(goals, "goals");
        req.starts = coords_arg(starts, "starts");
        req.mix = plan_mix(bc, k);
        req.k = k;
        req.field_path = field_path.value_or("");
        req.validity = validity;
        PlanResponse res = without_gil([&] { return plan_paths(req); });
        warn_all(res.warnings);
        PyPlanResponse out;
        out.any_failed = res.any_failed();
        out.field_s = res.field_s;
        out.warnings = res.warnings;
        for (auto& r : res.results) out.results.push_back(to_python(std::move(r), map.meta, map.grid));
        if (res.validity) out.validity = validity_to_python(std::move(*res.validity));
        return out;
      },
      py::arg("map"), py::arg("goals"), py::arg("starts"), py::arg("bc") = "dirichlet", py::arg("k") = 0.5,
      py::arg("field_path") = py::none(), py::arg("validity") = false,
      "The call `hfgrid plan` makes (plan_request.h): checks every start, computes (or loads) the field once "
      "and "
      "plans every start on it.");

  m.def(
      "path_world",
      [](const py::array_t<double, py::array::c_style | py::array::forcecast>& path, const PyMap& map,
         Index scale) {
        if (path.ndim() != 2 || path.shape(1) != 2)
          throw InputError("path_world: the path is an (n, 2) array of cell coordinates");
        if (!map.meta.metric)
          throw InputError("path_world: the map has no resolution and origin (not metric)");
        Streamline s;
        s.dims = 2;
        s.points.assign(path.data(), path.data() + path.size());
        std::vector<double> flat;
        for (const auto& p : hfgrid::path_world(s, map.meta, map.grid.shape().extent(1), scale))
          flat.insert(flat.end(), p.begin(), p.end());
        return path_array(std::move(flat), 2);
      },
      py::arg("path"), py::arg("map"), py::arg("scale") = 1,
      "A 2-D path in cell coordinates -> metres on the metric map (plan_request.h path_world).");
  m.def(
      "world_point_cell",
      [](std::array<double, 2> point_m, const PyMap& map, const std::string& what) {
        const Coord c = world_point_cell(point_m, map.grid, map.meta, what);
        return std::pair<Index, Index>(c[0], c[1]);
      },
      py::arg("point_m"), py::arg("map"), py::arg("what") = "point",
      "The cell (x, y) holding a metric point (map_server's rule); InputError outside or on a map without a "
      "frame.");

  py::class_<Scenario>(m, "Scenario", "One MovingAI scenario row.")
      .def_readonly("bucket", &Scenario::bucket)
      .def_readonly("map", &Scenario::map)
      .def_readonly("width", &Scenario::width)
      .def_readonly("height", &Scenario::height)
      .def_readonly("start", &Scenario::start)
      .def_readonly("goal", &Scenario::goal)
      .def_readonly("optimal_length", &Scenario::optimal_length, "octile length, cells")
      .def_readonly("line", &Scenario::line);
  py::class_<ScenarioResult>(m, "ScenarioResult", "One scenario's query.")
      .def_readonly("scenario", &ScenarioResult::scenario)
      .def_readonly("reachable", &ScenarioResult::reachable)
      .def_readonly("reached", &ScenarioResult::reached)
      .def_readonly("reason", &ScenarioResult::reason)
      .def_readonly("escapes", &ScenarioResult::escapes)
      .def_readonly("length", &ScenarioResult::length_cells)
      .def_readonly("field_s", &ScenarioResult::field_s)
      .def_readonly("query_s", &ScenarioResult::query_s)
      .def_readonly("blocked_crossings", &ScenarioResult::blocked_crossings)
      .def_property_readonly("path", &scenario_path, "(n, 2) float64 (empty unless keep_paths)");
  py::class_<ScenarioRun>(m, "ScenarioRun", "One scenario set at one mixing weight (scenario_runner.h).")
      .def_property_readonly("bc", [](const ScenarioRun& r) { return std::string(to_string(r.mix)); })
      .def_readonly("k", &ScenarioRun::k)
      .def_readonly("results", &ScenarioRun::results)
      .def_readonly("reached", &ScenarioRun::reached)
      .def_readonly("failures", &ScenarioRun::failures, "reachable but not reached")
      .def_readonly("escapes", &ScenarioRun::escapes)
      .def_readonly("mean_length_ratio", &ScenarioRun::mean_length_ratio)
      .def_readonly("turning_p50_rad", &ScenarioRun::turning_p50_rad)
      .def_readonly("turning_p95_rad", &ScenarioRun::turning_p95_rad)
      .def_readonly("turning_p99_rad", &ScenarioRun::turning_p99_rad)
      .def_readonly("turning_max_rad", &ScenarioRun::turning_max_rad)
      .def_readonly("turning_per_cell_rad", &ScenarioRun::turning_per_cell_rad)
      .def_readonly("field_s", &ScenarioRun::field_s)
      .def_readonly("query_s", &ScenarioRun::query_s)
      .def_readonly("factor_s", &ScenarioRun::factor_s,
                    "seconds factoring the map once for every goal (0 without it)")
      .def_readonly("factor_fields", &ScenarioRun::factor_fields,
                    "component fields taken from the map's factor")
      .def_readonly("factor_note", &ScenarioRun::factor_note, "why a component was not factored");

  m.def(
      "run_scenarios",
      [](const PyMap& map, const std::string& scen_path, const std::string& bc, const std::vector<double>& ks,
         std::optional<std::size_t> sample, std::uint64_t seed, bool keep_paths, int jobs,
         const std::string& fields) {
        const BoundaryMix mix = parse_boundary_mix(bc, "bc");
        const ScenarioFields how = parse_scenario_fields(fields, "fields");
        for (double k : ks)
          if (!(k >= 0.0 && k <= 1.0)) throw InputError("ks: must lie in [0, 1], got " + std::to_string(k));
        return without_gil([&] {
          const auto all = map.meta.path.empty() ? read_scenarios(scen_path)
                                                 : read_scenarios_for(scen_path, map.meta.path);
          return run_scenarios(map.grid, select_scenarios(all, sample, seed), scen_path, mix, ks, {},
                               keep_paths, {}, jobs, how);
        });
      },
      py::arg("map"), py::arg("scen_path"), py::arg("bc") = "dirichlet",
      py::arg("ks") = std::vector<double>{0.5}, py::arg("sample") = py::none(), py::arg("seed") = 1,
      py::arg("keep_paths") = false, py::arg("jobs") = 0, py::arg("fields") = "auto",
      "Plans every scenario of a MovingAI .scen file (or a seeded sample of them) on the map: one "
      "ScenarioRun per weight in ks (bc mixed), or one. jobs field components are solved at once, one "
      "thread each (0: one per processor). fields: 'auto' (one factorisation of a 2-D map for every "
      "goal from 8 scenarios on), 'per-scenario' or 'map-factor'.");
  m.def(
      "check_crossings",
      [](const PyMap& map, ScenarioRun& run) {
        return without_gil([&] { return check_crossings(map.grid, run); });
      },
      py::arg("map"), py::arg("run"),
      "The independent crossing check of every reached path (run with keep_paths=True): sets each result's "
      "blocked_crossings and returns the paths that cross a blocked cell.");
  m.def("scenario_csv", &scenario_csv, py::arg("map_name"), py::arg("runs"),
        py::arg("with_crossings") = false,
        "One CSV row per query (the columns of `hfgrid plan --scen --csv`).");
}

}  // namespace hfgrid::python
