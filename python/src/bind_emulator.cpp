// The analog emulator (emulator/emulator.h, `hfgrid emulate`: host/app/cmd_emulate.cpp): the RC
// network of a map integrated by CVODE, settled (run_until_settled) or advanced in time
// (advance_to), its node voltages as NumPy arrays of the map's shape.
#include <map>

#include "common.h"
#include "hfgrid/core/error.h"
#include "hfgrid/core/field.h"
#include "hfgrid/emulator/emulator.h"

namespace hfgrid::python {

namespace {

using emulator::Emulator;
using emulator::EmulatorParams;
using emulator::ProcessParams;
using emulator::SettleResult;

/// The ProcessParams fields a user may override by name (the names in process.h).
double& process_field(ProcessParams& p, const std::string& name) {
  static const std::map<std::string, double ProcessParams::*> fields = {
      {"c_node_farad", &ProcessParams::c_node_farad},
      {"r_on_ohm", &ProcessParams::r_on_ohm},
      {"r_switch_ohm", &ProcessParams::r_switch_ohm},
      {"g_off_siemens", &ProcessParams::g_off_siemens},
      {"v_high_volt", &ProcessParams::v_high_volt},
      {"v_gate_volt", &ProcessParams::v_gate_volt},
      {"vt0_volt", &ProcessParams::vt0_volt},
      {"kp_amp_per_volt2", &ProcessParams::kp_amp_per_volt2},
      {"l_um", &ProcessParams::l_um},
      {"lambda_per_volt", &ProcessParams::lambda_per_volt},
      {"gamma_sqrt_volt", &ProcessParams::gamma_sqrt_volt},
      {"phi_volt", &ProcessParams::phi_volt},
      {"a_vt_volt_um", &ProcessParams::a_vt_volt_um},
      {"temperature_kelvin", &ProcessParams::temperature_kelvin},
      {"gmin_siemens", &ProcessParams::gmin_siemens},
  };
  const auto it = fields.find(name);
  if (it == fields.end()) {
    std::string known;
    for (const auto& [n, f] : fields) known += (known.empty() ? "" : ", ") + n;
    throw InputError("process_overrides: '" + name + "' is not a process parameter (" + known + ")");
  }
  return p.*(it->second);
}

/// An Emulator with the shape of its map (for the arrays).
struct PyEmulator {
  std::unique_ptr<Emulator> emu;
  GridShape shape;
};

py::array_t<double> volt_array(std::vector<double>&& v, const GridShape& shape) {
  return owning_array(std::move(v), numpy_shape(shape));
}

}  // namespace

void bind_emulator(py::module_& m) {
  py::class_<SettleResult>(m, "SettleResult",
                           "What a settle run did (emulator.h); times in simulated seconds.")
      .def_readonly("settled", &SettleResult::settled, "max |v - v_DC| <= tol from settling_time_s on")
      .def_readonly("settling_time_s", &SettleResult::settling_time_s)
      .def_readonly("t_start_s", &SettleResult::t_start_s)
      .def_readonly("t_end_s", &SettleResult::t_end_s)
      .def_readonly("steps", &SettleResult::steps, "CVODE steps of this run")
      .def_readonly("wall_s", &SettleResult::wall_s)
      .def_readonly("max_error_volt", &SettleResult::max_error_volt, "max |v - v_DC| at t_end_s")
      .def("__bool__", [](const SettleResult& r) { return r.settled; });

  py::class_<PyEmulator>(
      m, "Emulator",
      "The analog array of a map as an RC network (docs/analog-model.md), integrated by SUNDIALS "
      "CVODE from t = 0 with every unclamped node at init_volt.")
      .def(py::init([](const PyMap& map, const py::object& goals, const std::string& bc,
                       const std::string& model, const std::string& process,
                       const std::map<std::string, double>& process_overrides, bool ideal_clamps,
                       const std::string& clamp_topology, std::optional<std::uint64_t> mismatch_seed,
                       bool leakage, bool body_effect, double init_volt, double rtol, double atol_volt,
                       const std::string& solver) {
             EmulatorParams p;
             p.process = emulator::process_preset(process, "process");
             for (const auto& [name, value] : process_overrides) process_field(p.process, name) = value;
             p.model = emulator::parse_channel_model(model, "model");
             p.ideal_clamps = ideal_clamps;
             p.clamp_topology = emulator::parse_clamp_topology(clamp_topology, "clamp_topology");
             p.mismatch_seed = mismatch_seed;
             p.leakage = leakage;
             p.body_effect = body_effect;
             p.init_volt = init_volt;
             p.rtol = rtol;
             p.atol_volt = atol_volt;
             p.linear_solver = emulator::parse_linear_solver(solver, "solver");
             emulator::validate(p);
             Grid grid = map.grid;
             if (bc == "dirichlet")
               grid.set_obstacle_kind(CellKind::DirichletObstacle);
             else if (bc == "neumann")
               grid.set_obstacle_kind(CellKind::NeumannObstacle);
             else if (bc != "given")
               throw InputError("bc: unknown '" + bc + "' (expected dirichlet|neumann|given)");
             std::vector<std::string> warnings;
             if (!goals.is_none()) place_goals(grid, coords_arg(goals, "goals"), warnings);
             warn_all(warnings);
             if (!emulator::design_rule_ok(p)) warn_all({emulator::design_rule_warning(p)});
             auto out = std::make_unique<PyEmulator>();
             out->shape = grid.shape();
             out->emu = without_gil([&] { return std::make_unique<Emulator>(grid, p); });
             return out;
           }),
           py::arg("map"), py::arg("goals") = py::none(), py::arg("bc") = "dirichlet",
           py::arg("model") = "linear", py::arg("process") = "2um",
           py::arg("process_overrides") = std::map<std::string, double>{}, py::arg("ideal_clamps") = false,
           py::arg("clamp_topology") = "rail", py::arg("mismatch_seed") = py::none(),
           py::arg("leakage") = false, py::arg("body_effect") = true, py::arg("init_volt") = 0.0,
           py::arg("rtol") = 1e-5, py::arg("atol_volt") = 1e-6, py::arg("solver") = "auto",
           "bc: dirichlet|neumann|given; model: linear|mosfet; process: 2um|65nm, with process_overrides by "
           "ProcessParams name ({'c_node_farad': 1e-13}); solver: auto|klu|krylov.")
      .def_property_readonly(
          "time_s", [](const PyEmulator& e) { return e.emu->time_s(); }, "simulated time, seconds")
      .def(
          "advance_to",
          [](PyEmulator& e, double t_s) {
            without_gil([&] {
              e.emu->advance_to(t_s);
              return 0;
            });
          },
          py::arg("t_s"), "Integrates to t_s >= time_s (a transient); InputError for a time in the past.")
      .def(
          "run_until_settled",
          [](PyEmulator& e, double tol_volt, double t_max_s) {
            if (!(tol_volt > 0.0)) throw InputError("tol_volt: must be > 0 V");
            if (!(t_max_s > 0.0)) throw InputError("t_max_s: must be a time > 0 s");
            return without_gil([&] { return e.emu->run_until_settled(tol_volt, t_max_s); });
          },
          py::arg("tol_volt") = 1e-3, py::arg("t_max_s") = 1.0,
          "Integrates until max |v - v_DC| stays <= tol_volt (the settling time) or until t_max_s.")
      .def(
          "voltages", [](const PyEmulator& e) { return volt_array(e.emu->voltages(), e.shape); },
          "Node voltages at time_s (the map's NumPy shape), volts.")
      .def(
          "dc_voltages",
          [](PyEmulator& e) {
            std::vector<double> v = without_gil([&] { return e.emu->dc_voltages(); });
            return volt_array(std::move(v), e.shape);
          },
          "The DC operating point of the network (the settled voltages), volts.")
      .def(
          "sample",
          [](PyEmulator& e, std::uint64_t seed) { return volt_array(e.emu->sample(seed), e.shape); },
          py::arg("seed"), "Node voltages with kT/C noise at the sample instant, volts.")
      .def(
          "max_error_to_dc",
          [](PyEmulator& e) { return without_gil([&] { return e.emu->max_error_to_dc(); }); },
          "max |v - v_DC| now, volts.")
      .def(
          "set_gate_voltage", [](PyEmulator& e, double v) { e.emu->set_gate_voltage(v); },
          py::arg("v_gate_volt"))
      .def(
          "set_v_high", [](PyEmulator& e, double v) { e.emu->set_v_high(v); }, py::arg("v_high_volt"))
      .def_property_readonly("v_high_volt",
                             [](const PyEmulator& e) { return e.emu->params().process.v_high_volt; })
      .def_property_readonly(
          "linear_solver", [](const PyEmulator& e) { return std::string(e.emu->linear_solver_name()); },
          "klu or krylov")
      .def_property_readonly("state_nodes", [](const PyEmulator& e) { return e.emu->network().states(); })
      .def(
          "stats",
          [](const PyEmulator& e) {
            const auto s = e.emu->stats();
            py::dict d;
            d["steps"] = s.steps;
            d["rhs_evals"] = s.rhs_evals;
            d["jac_evals"] = s.jac_evals;
            d["lin_setups"] = s.lin_setups;
            d["lin_iters"] = s.lin_iters;
            d["reinits"] = s.reinits;
            d["dc_s"] = s.dc_s;
            return d;
          },
          "Integrator counters since construction.");
}

}  // namespace hfgrid::python
