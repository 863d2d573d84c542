// solve: the harmonic field of a map by one of the digital solvers (`hfgrid solve`,
// host/app/cmd_solve.cpp: place_goals + compute_field of field.h).
#include "common.h"
#include "hfgrid/core/error.h"
#include "hfgrid/core/field.h"

namespace hfgrid::python {

namespace {

/// What `hfgrid solve --json` prints, as an object.
struct PySolveReport {
  std::string method, bc, status, reason;
  bool converged = false;
  long iterations = 0;
  double residual = 0.0;
  double seconds = 0.0;
  Index cells = 0, free_cells = 0;
};

}  // namespace

void bind_solve(py::module_& m) {
  py::class_<PySolveReport>(m, "SolveReport",
                            "What a solve did (solver.h SolveReport; the keys of solve --json).")
      .def_readonly("method", &PySolveReport::method)
      .def_readonly("bc", &PySolveReport::bc)
      .def_readonly("converged", &PySolveReport::converged)
      .def_readonly("status", &PySolveReport::status,
                    "converged, max-iterations, stagnated, numerical-failure")
      .def_readonly("reason", &PySolveReport::reason)
      .def_readonly("iterations", &PySolveReport::iterations)
      .def_readonly("residual", &PySolveReport::residual, "final relative residual ||b - A u|| / ||b||")
      .def_readonly("seconds", &PySolveReport::seconds, "wall time of the solve, seconds")
      .def_readonly("cells", &PySolveReport::cells)
      .def_readonly("free_cells", &PySolveReport::free_cells)
      .def("__bool__", [](const PySolveReport& r) { return r.converged; })
      .def(
          "to_dict",
          [](const PySolveReport& r) {
            py::dict d;
            d["method"] = r.method;
            d["bc"] = r.bc;
            d["converged"] = r.converged;
            d["status"] = r.status;
            d["reason"] = r.reason;
            d["iterations"] = r.iterations;
            d["residual"] = r.residual;
            d["solve_s"] = r.seconds;
            d["cells"] = r.cells;
            d["free_cells"] = r.free_cells;
            return d;
          },
          "The report as `hfgrid solve --json` prints it.")
      .def("__repr__", [](const PySolveReport& r) {
        return "SolveReport(method='" + r.method + "', converged=" + (r.converged ? "True" : "False") +
               ", iterations=" + std::to_string(r.iterations) + ", residual=" + std::to_string(r.residual) +
               ", seconds=" + std::to_string(r.seconds) + ")";
      });

  m.def(
      "solve",
      [](const PyMap& map, const py::object& goals, const std::string& bc, double k,
         const std::string& method, double tol, long max_iter, double omega, int threads) {
        const BoundaryMix mix = parse_boundary_mix(bc, "bc");
        const Method meth = parse_method(method, "method");
        if (!(k >= 0.0 && k <= 1.0)) throw InputError("k: must lie in [0, 1], got " + std::to_string(k));
        const std::vector<Coord> gs = coords_arg(goals, "goals");
        SolverParams params;
        params.tol = tol;
        params.max_iter = max_iter;
        params.omega = omega;
        params.threads = threads;
        Grid grid = map.grid;
        std::vector<std::string> warnings;
        FieldResult res = without_gil([&] {
          place_goals(grid, gs, warnings);
          return compute_field(grid, mix, k, meth, params);
        });
        warn_all(warnings);
        PySolveReport rep;
        rep.method = res.report.method;
        rep.bc = std::string(to_string(mix));
        rep.converged = static_cast<bool>(res.report);
        rep.status = std::string(to_string(res.report.status));
        rep.reason = res.report.reason;
        rep.iterations = res.report.iterations;
        rep.residual = res.report.residual;
        rep.seconds = res.report.seconds;
        rep.cells = grid.size();
        rep.free_cells = res.free_cells;
        // phi = 1 - u, in place in the field's own vector (Field stores u, field.h)
        for (double& u : res.field.u) u = 1.0 - u;
        auto phi = owning_array(std::move(res.field.u), numpy_shape(grid.shape()));
        return py::make_tuple(std::move(phi), rep);
      },
      py::arg("map"), py::arg("goals"), py::arg("bc") = "dirichlet", py::arg("k") = 0.5,
      py::arg("method") = "cholmod", py::arg("tol") = 1e-10, py::arg("max_iter") = 0, py::arg("omega") = 1.8,
      py::arg("threads") = 0,
      "Solves Laplace's equation on the map's free cells with the goals at phi = 0: returns (phi, report), "
      "phi "
      "float64 of the map's NumPy shape. bc: dirichlet|neumann|mixed|given; method: "
      "cholmod|jacobi|gs|sor|rbsor|mg. The GIL is released while it runs.");
}

}  // namespace hfgrid::python
