// ADC-in-the-loop sweep runs on the co-simulated chip, and their child processes (sweep_on_chip.h).
#include "hfgrid/chip/sweep_on_chip.h"

#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>

#include "hfgrid/chip/array_map.h"
#include "hfgrid/chip/complete.h"
#include "hfgrid/chip/emulated_session.h"
#include "hfgrid/chip/settle.h"
#include "hfgrid/core/error.h"
#include "hfgrid/core/input_limits.h"
#include "hfgrid/core/process.h"
#include "hfgrid/core/stopwatch.h"
#include "hfgrid/cosim/emulated_chip.h"
#include "hfgrid/emulator/emulator.h"

namespace hfgrid::sweep {

RunResult run_on_chip(const RunSpec& run, const SweepSettings& settings) {
  const auto t0 = SteadyClock::now();
  if (run.adc != AdcPath::Cosim) throw InputError("run_on_chip: not an adc = cosim run");
  RunResult r = nominal_result(run, settings);
  EmulatedChipOptions o;
  o.array = static_cast<unsigned>(run.n);
  o.adc_bits = static_cast<unsigned>(run.adc_bits);
  o.adcs = run.adcs;
  o.model = emulator::to_string(run.model);
  o.process = run.process;
  // The chip's mismatch is the preset's A_VT (the config checks a_vt is 0 or the preset's).
  if (run.a_vt_volt_um > 0.0) o.mismatch_seed = run.mismatch_seed;
  o.ideal_clamps = settings.ideal_clamps;
  o.clamp_topology = emulator::to_string(run.clamp_topology);
  o.solver = settings.solver;
  if (settings.kt_c_noise) o.noise_seed = readout_noise_seed(run, settings);
  ChipSession s(o);
  ChipDriver& drv = s.driver();
  const unsigned w = drv.info().width, h = drv.info().height;
  const Grid topo = run_grid(run, CellKind::DirichletObstacle);
  const auto cells = static_cast<std::size_t>(topo.size());
  std::vector<double> codes(cells, 0.0), v_dc(cells, 0.0);
  const emulator::EmulatorParams ep = emulator_params(run, settings);
  for (const FieldPart& part : field_parts(run)) {
    const Grid g = run_grid(run, part.obstacle);
    const std::vector<CellKind> image = place_on_array(g, w, h);
    const SettleBound b = settle_bound(image, w, h, s.spec(), drv.info().adc_bits);
    drv.program(image);
    drv.settle(b.cycles);
    const std::vector<std::uint32_t> burst = drv.burst(0, 0, w - 1, h - 1);
    for (Index c = 0; c < topo.size(); ++c)
      codes[static_cast<std::size_t>(c)] +=
          part.weight * static_cast<double>(burst[static_cast<std::size_t>(array_node(topo, c, w))]);
    // From the last configuration change (program()'s APPLY) to within 1/2 LSB, as the
    // emulator alone sees it; NaN when not by t_max_s after it.
    const double t_start_s = s.chip().engine().config_log().changes.back().t_s;
    const double t_alone_s =
        s.chip().standalone_settling_time_s(r.settle_tol_volt, t_start_s + settings.t_max_s);
    if (std::isnan(t_alone_s)) {
      r.settled = false;
      r.settling_time_s += settings.t_max_s;
    } else {
      r.settling_time_s += t_alone_s - t_start_s;
    }
    r.steps += s.chip().analog().stats().steps;
    // The DC field of the same network (the drop columns describe it, not the read-out).
    emulator::Emulator dc(g, ep);
    const std::vector<double>& v = dc.dc_voltages();
    for (std::size_t c = 0; c < cells; ++c) v_dc[c] += part.weight * v[c];
    // The chip's array is the run's network (same grid, ring, switches, mismatch draw): after
    // the settle its reachable cells are within half an LSB of this DC field (measured: below 1 uV,
    // the analog core snaps to its DC point once quiescent). A larger distance means another
    // network or a settle bound that fell short; either makes the row meaningless.
    // (Reachable cells only: a free pocket that Neumann walls cut off from every clamp floats,
    // its DC value is a convention, and no descent starts there.)
    const std::vector<double> v_chip = s.chip().node_voltages();
    const std::vector<char> reach = reachable_from_goals(g);
    double dist = 0.0;
    for (Index c = 0; c < topo.size(); ++c)
      if (reach[static_cast<std::size_t>(c)])
        dist = std::max(dist, std::abs(v_chip[static_cast<std::size_t>(array_node(topo, c, w))] -
                                       v[static_cast<std::size_t>(c)]));
    if (dist > r.settle_tol_volt)
      throw Error("after the settle the chip's array is " + std::to_string(dist) +
                  " V from the run's DC field, more than half an LSB (" + std::to_string(r.settle_tol_volt) +
                  " V)");
  }
  measure_readout(run, topo, codes, v_dc, r);
  if (run.complete) {
    // Successive goal expansion on the same chip (chip/complete.h): its validity replaces the one
    // settle's, and its rounds and clock time are the cost of a complete field.
    CompleteParams cp;
    cp.field = s.source().params();
    cp.clock_cycles = [&s] { return s.chip_cycles(); };
    const CompleteResult cr = complete_field(drv, run_grid(run, CellKind::DirichletObstacle), cp);
    r.reachable_cells = cr.reachable;
    r.valid_cells = cr.resolved;
    r.stuck_cells = cr.reachable - cr.resolved;
    r.validity_percent = cr.validity_percent;
    r.rounds = static_cast<long>(cr.rounds.size());
    r.chip_time_s = cr.chip_time_s;
  }
  r.wall_s = seconds_since(t0);
  return r;
}

namespace {

nlohmann::json num(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }
double num(const nlohmann::json& j) {
  return j.is_number() ? j.get<double>() : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

std::string cosim_result_line(const RunResult& r) {
  const nlohmann::json j = {{"status", r.status},
                            {"settled", r.settled},
                            {"settle_tol_volt", num(r.settle_tol_volt)},
                            {"settling_time_s", num(r.settling_time_s)},
                            {"steps", r.steps},
                            {"r_on_ohm", num(r.r_on_ohm)},
                            {"tau1_theory_s", num(r.tau1_theory_s)},
                            {"settle_theory_s", num(r.settle_theory_s)},
                            {"lsb_volt", num(r.lsb_volt)},
                            {"free_cells", r.free_cells},
                            {"reachable_cells", r.reachable_cells},
                            {"valid_cells", r.valid_cells},
                            {"stuck_cells", r.stuck_cells},
                            {"validity_percent", num(r.validity_percent)},
                            {"min_drop_volt", num(r.min_drop_volt)},
                            {"min_drop_lsb", num(r.min_drop_lsb)},
                            {"drop_p10_volt", num(r.drop_p10_volt)},
                            {"rounds", r.rounds},
                            {"chip_time_s", num(r.chip_time_s)},
                            {"wall_s", num(r.wall_s)}};
  return std::string(kCosimResultPrefix) + j.dump() + "\n";
}

RunResult parse_cosim_result(const std::string& text) {
  RunResult r;
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    r.status = j.at("status").get<std::string>();
    r.settled = j.at("settled").get<bool>();
    r.settle_tol_volt = num(j.at("settle_tol_volt"));
    r.settling_time_s = num(j.at("settling_time_s"));
    r.steps = j.at("steps").get<long>();
    r.r_on_ohm = num(j.at("r_on_ohm"));
    r.tau1_theory_s = num(j.at("tau1_theory_s"));
    r.settle_theory_s = num(j.at("settle_theory_s"));
    r.lsb_volt = num(j.at("lsb_volt"));
    r.free_cells = j.at("free_cells").get<Index>();
    r.reachable_cells = j.at("reachable_cells").get<Index>();
    r.valid_cells = j.at("valid_cells").get<Index>();
    r.stuck_cells = j.at("stuck_cells").get<Index>();
    r.validity_percent = j.at("validity_percent").is_number() ? j["validity_percent"].get<double>() : -1.0;
    r.min_drop_volt = num(j.at("min_drop_volt"));
    r.min_drop_lsb = num(j.at("min_drop_lsb"));
    r.drop_p10_volt = num(j.at("drop_p10_volt"));
    r.rounds = j.at("rounds").get<long>();
    r.chip_time_s = num(j.at("chip_time_s"));
    r.wall_s = num(j.at("wall_s"));
  } catch (const nlohmann::json::exception& e) {
    throw Error(std::string("malformed cosim result: ") + e.what());
  }
  return r;
}

RunResult run_cosim_child(const CosimChild& child, const RunSpec& run, const SweepSettings& settings) {
  const auto t0 = SteadyClock::now();
  const std::string key = run_key(run, settings);
  const std::string what = "cosim child (hfgrid sweep " + child.config_path + " --cosim-run " + key + ")";
  RunResult fail = nominal_result(run, settings);
  fail.settled = false;
  auto failed = [&](const std::string& why) {
    fail.status = "error: " + what + " " + why;
    fail.wall_s = seconds_since(t0);
    return fail;
  };
  if (child.executable.empty()) return failed("not started: no executable given");
  // The child's argument vector, passed to posix_spawn as it is: no shell sees the config path or
  // the key. Its stdout and stderr are captured: the child's last words explain a failure.
  ProcessOptions po;
  po.env = {"OMP_NUM_THREADS=" + std::to_string(std::max(1, child.omp_threads))};
  po.capture_output = true;
  ProcessResult pr;
  try {
    // The child reads the config again, under this process's input limits.
    const InputLimits& lim = default_input_limits();
    pr = run_process({child.executable, "sweep", child.config_path, "--cosim-run", key, "--max-cells",
                      std::to_string(lim.max_cells), "--max-text-bytes", std::to_string(lim.max_text_bytes)},
                     po);
  } catch (const Error& e) {
    return failed(std::string("not started: ") + e.what());
  }
  const std::string& out = pr.output;
  std::string result_json, last;
  std::size_t pos = 0;
  while (pos < out.size()) {
    std::size_t end = out.find('\n', pos);
    if (end == std::string::npos) end = out.size();
    const std::string line = out.substr(pos, end - pos);
    if (line.rfind(kCosimResultPrefix, 0) == 0)
      result_json = line.substr(std::string(kCosimResultPrefix).size());
    else if (!line.empty())
      last = line;
    pos = end + 1;
  }
  if (pr.signal != 0) return failed("was killed by signal " + std::to_string(pr.signal) + ": " + last);
  if (pr.exit_code != 0) return failed("exited with status " + std::to_string(pr.exit_code) + ": " + last);
  if (result_json.empty()) return failed("printed no result: " + last);
  try {
    return parse_cosim_result(result_json);
  } catch (const Error& e) {
    return failed(e.what());
  }
}

}  // namespace hfgrid::sweep
