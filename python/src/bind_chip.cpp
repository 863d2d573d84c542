// The emulated chip (host/chip/emulated: ChipSession = the co-simulated chip, its host driver and
// field source): program a map, settle, read the ADC codes (`hfgrid cosim`, cmd_cosim.cpp), and
// plan through it (chip/plan.h, `hfgrid plan --backend chip`, cmd_plan_chip.cpp).
//
// One chip per process. SystemC elaborates one design per process and cannot elaborate another
// after it (IEEE 1666-2011 clause 4: one elaboration, before the first sc_start), so the
// Python Chip is a process-wide resource: the first construction opens it, and a second one in
// the same process raises hfgrid.ComputationError saying so, even after the first was deleted.
// One chip takes any number of maps (settle, cosim and plan each program the map they are given),
// so a script needs one; a second chip runs in another process (subprocess, multiprocessing with
// the spawn start method), as the co-simulated sweep runs do. Raising rather than running each
// chip in a child process keeps the chip's state (cycles, programmed map) inspectable in Python
// and the arrays without serialisation; docs/python.md says why in full.
#include <atomic>

#include "common.h"
#include "hfgrid/chip/array_map.h"
#include "hfgrid/chip/cosim_run.h"
#include "hfgrid/chip/emulated_session.h"
#include "hfgrid/chip/plan.h"
#include "hfgrid/core/error.h"
#include "hfgrid/core/field.h"

namespace hfgrid::python {

namespace {

std::atomic<bool> g_chip_opened{false};

struct PyChip {
  std::unique_ptr<ChipSession> session;
};

struct PyChipReadout {
  std::string obstacle;
  std::uint64_t settle_cycles = 0, bound_cycles = 0;
  double tau_s = 0.0;
  unsigned adc_bits = 0;
  py::object codes;
};

struct PyChipQuery {
  PyPlanResult result;
  bool saturated = false, field_guided = false;
  Index chip_steps = 0, unit_steps = 0;
};

struct PyChipPlanResponse {
  std::vector<PyChipQuery> queries;
  double field_s = 0.0;
  std::vector<std::uint64_t> settle_cycles;
  std::optional<double> validity_percent;
  bool any_failed = false;
};

/// The map as the chip takes it: downscaled by `scale`, goals scaled and placed, fitting the array.
Grid chip_map(const PyChip& c, const PyMap& map, const py::object& goals, Index scale) {
  if (scale < 1) throw InputError("scale: must be at least 1, got " + std::to_string(scale));
  if (map.grid.dims() != 2) throw InputError("map: the chip's maps are 2-D");
  Grid g = scale == 1 ? map.grid : downscale_any_blocked(map.grid, scale);
  const unsigned n = c.session->options().array;
  check_fits_array(g, n, n, "map");
  std::vector<Coord> gs;
  for (const Coord& goal : coords_arg(goals, "goals")) {
    if (goal.size() != 2)
      throw InputError("goals " + format_coord(goal) + ": the chip's maps are 2-D (x, y)");
    gs.push_back(downscale_coord(goal, scale));
  }
  std::vector<std::string> warnings;
  place_goals(g, gs, warnings);
  warn_all(warnings);
  return g;
}

PyChip& open(PyChip& c) {
  if (!c.session) throw InputError("Chip: closed");
  return c;
}

}  // namespace

void bind_chip(py::module_& m) {
  py::class_<PyChipReadout>(m, "ChipReadout",
                            "One settle and burst read-out (chip/field_source.h ChipReadout).")
      .def_readonly("codes", &PyChipReadout::codes, "ADC codes per map cell, uint32, shape (H, W)")
      .def_readonly("obstacle", &PyChipReadout::obstacle)
      .def_readonly("settle_cycles", &PyChipReadout::settle_cycles, "cycles programmed")
      .def_readonly("bound_cycles", &PyChipReadout::bound_cycles, "the host's settle bound (chip/settle.h)")
      .def_readonly("tau_s", &PyChipReadout::tau_s, "slowest time constant bound, seconds")
      .def_readonly("adc_bits", &PyChipReadout::adc_bits);
  py::class_<PyChipQuery>(m, "ChipPlanQuery",
                          "One start's answer through the chip (chip/plan.h ChipPlanQuery).")
      .def_readonly("result", &PyChipQuery::result)
      .def_readonly("saturated", &PyChipQuery::saturated, "1 - phi below one LSB at the start")
      .def_readonly("field_guided", &PyChipQuery::field_guided, "reached, and the chip's field led the way")
      .def_readonly("chip_steps", &PyChipQuery::chip_steps)
      .def_readonly("unit_steps", &PyChipQuery::unit_steps);
  py::class_<PyChipPlanResponse>(m, "ChipPlanResponse",
                                 "Paths through the chip (chip/plan.h ChipPlanResponse).")
      .def_readonly("queries", &PyChipPlanResponse::queries)
      .def_readonly("field_s", &PyChipPlanResponse::field_s, "program + settle + read-out, wall seconds")
      .def_readonly("settle_cycles", &PyChipPlanResponse::settle_cycles)
      .def_readonly("validity_percent", &PyChipPlanResponse::validity_percent)
      .def_readonly("any_failed", &PyChipPlanResponse::any_failed);

  py::class_<PyChip>(
      m, "Chip",
      "The emulated chip (rtl + analog array in one SystemC simulation) with its host driver. One per "
      "process: a second construction raises ComputationError (docs/python.md).")
      .def(py::init([](unsigned array, unsigned adc_bits, unsigned adcs, const std::string& mode,
                       double clock_hz, const std::string& model, const std::string& process,
                       std::optional<std::uint64_t> mismatch_seed, bool ideal_clamps,
                       const std::string& clamp_topology, unsigned gate_code, std::uint64_t settle_cycles,
                       double settle_margin, Index plateau_search_cells,
                       std::optional<std::uint64_t> noise_seed, const std::string& vcd) {
             EmulatedChipOptions o;
             o.array = array;
             o.adc_bits = adc_bits;
             o.adcs = adcs;
             o.mode = mode;
             o.clock_hz = clock_hz;
             o.model = model;
             o.process = process;
             o.mismatch_seed = mismatch_seed;
             o.ideal_clamps = ideal_clamps;
             o.clamp_topology = clamp_topology;
             o.gate_code = gate_code;
             o.settle_cycles = settle_cycles;
             o.settle_margin = settle_margin;
             o.plateau_search_cells = plateau_search_cells;
             o.noise_seed = noise_seed;
             o.vcd = vcd;
             if (g_chip_opened.exchange(true))
               throw Error(
                   "Chip: this process already opened the emulated chip, and SystemC elaborates one chip per "
                   "process: reuse that Chip (it takes any map), or open another in a child process "
                   "(docs/python.md, \"One chip per process\")");
             auto c = std::make_unique<PyChip>();
             try {
               c->session = without_gil([&] { return std::make_unique<ChipSession>(o); });
             } catch (const InputError&) {
               g_chip_opened = false;  // refused before elaboration: the options were wrong
               throw;
             }
             return c;
           }),
           py::arg("array") = 64, py::arg("adc_bits") = 12, py::arg("adcs") = 1, py::arg("mode") = "time",
           py::arg("clock_hz") = 100e6, py::arg("model") = "linear", py::arg("process") = "2um",
           py::arg("mismatch_seed") = py::none(), py::arg("ideal_clamps") = false,
           py::arg("clamp_topology") = "rail", py::arg("gate_code") = 255, py::arg("settle_cycles") = 0,
           py::arg("settle_margin") = 1.0, py::arg("plateau_search_cells") = 64,
           py::arg("noise_seed") = py::none(), py::arg("vcd") = "",
           "Opens the emulated chip (the options of `hfgrid cosim`: --array, --adc-bits, ...).")
      .def_property_readonly("array", [](PyChip& c) { return open(c).session->options().array; })
      .def_property_readonly("adc_bits", [](PyChip& c) { return open(c).session->driver().info().adc_bits; })
      .def_property_readonly("info", [](PyChip& c) { return open(c).session->driver().info().to_string(); })
      .def_property_readonly("v_high_volt", [](PyChip& c) { return open(c).session->v_high_volt(); })
      .def_property_readonly(
          "cycles", [](PyChip& c) { return open(c).session->chip_cycles(); },
          "clock cycles simulated since the reset")
      .def(
          "settle",
          [](PyChip& c, const PyMap& map, const py::object& goals, const std::string& bc, Index scale) {
            open(c);
            const BoundaryMix mix = parse_boundary_mix(bc, "bc");
            if (mix != BoundaryMix::Dirichlet && mix != BoundaryMix::Neumann)
              throw InputError("bc: one settle is dirichlet or neumann");
            const Grid g = chip_map(c, map, goals, scale);
            const CellKind kind =
                mix == BoundaryMix::Dirichlet ? CellKind::DirichletObstacle : CellKind::NeumannObstacle;
            ChipReadout rd = without_gil([&] { return c.session->source().settle_and_read(g, kind); });
            PyChipReadout out;
            out.obstacle = std::string(to_string(rd.obstacle));
            out.settle_cycles = rd.settle_cycles;
            out.bound_cycles = rd.bound.cycles;
            out.tau_s = rd.bound.tau_s;
            out.adc_bits = c.session->driver().info().adc_bits;
            out.codes = owning_array(std::move(rd.codes), numpy_shape(g.shape()));
            return out;
          },
          py::arg("map"), py::arg("goals"), py::arg("bc") = "dirichlet", py::arg("scale") = 1,
          "Programs the map (downscaled by scale, goals placed, padded onto the array), settles for the "
          "host's "
          "bound and reads the map's ADC codes: code c says phi in [c, c + 1) / 2^adc_bits.")
      .def(
          "cosim",
          [](PyChip& c, const PyMap& map, const py::object& goals, const std::string& bc, double k,
             Index scale) {
            open(c);
            CosimRequest req;
            req.mix = parse_boundary_mix(bc, "bc");
            if (req.mix == BoundaryMix::Given) throw InputError("bc: dirichlet, neumann or mixed");
            req.k = k;
            req.map = chip_map(c, map, goals, scale);
            const CosimReport rep = without_gil([&] { return run_cosim(*c.session, req); });
            py::list settles;
            for (const CosimSettle& st : rep.settles) {
              py::dict d;
              d["obstacle"] = std::string(to_string(st.obstacle));
              d["settle_cycles"] = st.settle_cycles;
              d["bound_cycles"] = st.bound.cycles;
              d["tau_s"] = st.bound.tau_s;
              d["settle_s"] = st.settle_s;
              d["emulator_half_lsb_s"] = st.emulator_half_lsb_s;
              d["max_lsb_error_vs_reference"] = st.max_lsb_error;
              d["max_code_error_vs_reference"] = st.max_code_error;
              d["readout_cycles"] = st.readout_cycles;
              std::vector<std::uint32_t> codes = st.codes;
              d["codes"] = owning_array(std::move(codes), numpy_shape(req.map.shape()));
              settles.append(d);
            }
            py::dict out;
            out["cycles"] = rep.cycles;
            out["sim_time_s"] = rep.sim_time_s;
            out["settle_cycles"] = rep.settle_cycles;
            out["max_lsb_error_vs_reference"] = rep.max_lsb_error;
            out["max_code_error_vs_reference"] = rep.max_code_error;
            out["mixed_lsb_error_vs_reference"] = rep.mixed_lsb_error;
            out["settle_vs_emulator_ratio"] = rep.settle_vs_emulator_ratio;
            out["transfers"] = rep.transfers;
            out["adc_bits"] = rep.info.adc_bits;
            out["settles"] = settles;
            return out;
          },
          py::arg("map"), py::arg("goals"), py::arg("bc") = "dirichlet", py::arg("k") = 0.5,
          py::arg("scale") = 1,
          "`hfgrid cosim`'s run (chip/cosim_run.h): each settle's codes scored against CHOLMOD on the same "
          "array "
          "image and against the emulator alone; a dict of the --json keys, each settle's codes as (H, W) "
          "uint32.")
      .def(
          "plan",
          [](PyChip& c, const PyMap& map, const py::object& goals, const py::object& starts,
             const std::string& bc, double k, Index scale, const std::string& path, bool validity,
             bool complete) {
            open(c);
            ChipPlanRequest req;
            req.map = map.grid;
            req.scale = scale;
            req.goals = coords_arg(goals, "goals");
            req.starts = coords_arg(starts, "starts");
            req.mix = parse_boundary_mix(bc, "bc");
            req.k = k;
            req.mode = parse_chip_path_mode(path, "path");
            req.validity = validity;
            req.complete = complete;
            if (scale < 1) throw InputError("scale: must be at least 1, got " + std::to_string(scale));
            check_fits_array(downscale_any_blocked(map.grid, scale), c.session->options().array,
                             c.session->options().array, "map");
            ChipPlanSetup setup = prepare_chip_plan(std::move(req));
            warn_all(setup.warnings);
            ChipPlanResponse res = without_gil([&] { return plan_on_chip(c.session->source(), setup); });
            PyChipPlanResponse out;
            out.any_failed = res.any_failed();
            out.field_s = res.field_s;
            out.settle_cycles = res.settle_cycles;
            if (res.validity) out.validity_percent = res.validity->percent;
            for (auto& q : res.queries) {
              PyChipQuery pq;
              pq.result = to_python(std::move(q.result), map.meta, map.grid, scale);
              pq.saturated = q.saturated;
              pq.field_guided = q.field_guided;
              pq.chip_steps = q.chip_steps;
              pq.unit_steps = q.unit_steps;
              out.queries.push_back(std::move(pq));
            }
            return out;
          },
          py::arg("map"), py::arg("goals"), py::arg("starts"), py::arg("bc") = "dirichlet",
          py::arg("k") = 0.5, py::arg("scale") = 1, py::arg("path") = "streamline",
          py::arg("validity") = false, py::arg("complete") = false,
          "Paths through the chip (`hfgrid plan --backend chip`): goals and starts in the map's cells, the "
          "map "
          "downscaled by scale onto the array; path: streamline (host planner on the chip's field) or "
          "descent (the "
          "chip's descent unit); paths are in the downscaled map's cells, path_world in metres on a metric "
          "map.")
      .def(
          "close",
          [](PyChip& c) {
            without_gil([&] {
              c.session.reset();
              return 0;
            });
          },
          "Releases the driver and the chip (the process still cannot open another: SystemC's one "
          "elaboration).");
}

}  // namespace hfgrid::python
