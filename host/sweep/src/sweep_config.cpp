// Sweep configuration: the parser (docs/sweeps.md), in the order it validates: the JSON, the
// settings, every sweep dimension, the size of the product, the maps at every size, the expanded
// runs, the plots. The list-valued sections are in sweep_sections.cpp, the typed getters in
// sweep_json.cpp, run keys in sweep_keys.cpp and maps in sweep_maps.cpp.
#include "hfgrid/sweep/sweep_config.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "hfgrid/core/error.h"
#include "hfgrid/core/input_limits.h"
#include "hfgrid/rtl/built_chips.h"
#include "hfgrid/rtl/register_map.h"
#include "sweep_json.h"
#include "sweep_sections.h"

namespace hfgrid::sweep {

namespace {

using emulator::ChannelModel;
using OptD = std::optional<double>;  // std::nullopt: "preset", the process preset's value

/// Largest number of runs one config may expand to (a typo in a list should not start a year-long sweep).
constexpr std::size_t kMaxRuns = 100000;

/// The values of every sweep dimension, in the order the runs expand them (the first outermost).
struct SweepAxes {
  std::vector<Index> ns;
  std::vector<BoundaryChoice> boundaries;
  std::vector<MapSpec> maps;
  std::vector<GoalPlacement> goals;
  std::vector<std::string> processes;
  std::vector<ChannelModel> models;
  std::vector<OptD> v_gates, c_nodes;
  std::vector<int> bits;
  std::vector<OptD> a_vts;
  std::vector<std::uint64_t> mismatch_seeds;
  std::vector<bool> leakages;
  std::vector<AdcPath> adcs;
  std::vector<emulator::ClampTopology> clamps;
  std::vector<bool> completes;
  std::vector<unsigned> adcs_k;

  /// The size of the cartesian product (a double: it may be huge).
  double count() const {
    double n = 1.0;
    for (std::size_t s :
         {ns.size(), boundaries.size(), maps.size(), goals.size(), processes.size(), models.size(),
          v_gates.size(), c_nodes.size(), bits.size(), a_vts.size(), mismatch_seeds.size(), leakages.size(),
          adcs.size(), clamps.size(), completes.size(), adcs_k.size()})
      n *= static_cast<double>(s);
    return n;
  }
};

/// The `"settings"` object (defaults where absent).
SweepSettings parse_settings(const Ctx& c, const json& root) {
  SweepSettings st;
  if (!root.contains("settings")) return st;
  const json& s = root["settings"];
  if (!s.is_object()) c.fail("settings", "expected an object, got " + type_name(s));
  check_keys(c, s, "settings",
             {"t_max_s", "kt_c_noise", "noise_seed", "ideal_clamps", "clamp_topology", "solver"});
  if (s.contains("clamp_topology"))
    c.fail(
        "settings.clamp_topology",
        "the clamp topology is a sweep dimension now: \"sweep\": {\"clamp_topology\": [\"rail\", \"node\"]}");
  if (s.contains("t_max_s")) {
    st.t_max_s = get_number(c, s["t_max_s"], "settings.t_max_s");
    if (!(st.t_max_s > 0.0)) c.fail("settings.t_max_s", "must be a time > 0 s");
  }
  if (s.contains("kt_c_noise")) st.kt_c_noise = get_bool(c, s["kt_c_noise"], "settings.kt_c_noise");
  if (s.contains("noise_seed")) st.noise_seed = get_seed(c, s["noise_seed"], "settings.noise_seed");
  if (s.contains("ideal_clamps")) st.ideal_clamps = get_bool(c, s["ideal_clamps"], "settings.ideal_clamps");
  using LS = emulator::EmulatorParams::LinearSolver;
  if (s.contains("solver"))
    st.solver = get_choice(c, s["solver"], "settings.solver", "solver", {LS::Auto, LS::Klu, LS::Krylov});
  return st;
}

/// A value that must be > 0 or "preset".
OptD positive_or_preset(const Ctx& c, const json& v, const std::string& p, const std::string& what) {
  const OptD x = get_number_or_preset(c, v, p);
  if (x && !(*x > 0.0)) c.fail(p, what);
  return x;
}

/// The `"sweep"` object: every dimension's values, each checked on its own.
SweepAxes parse_axes(const Ctx& c, const json& root, const std::string& base_dir) {
  if (!root.contains("sweep")) c.fail("sweep", "missing: the parameter grid (at least {\"n\": [...]})");
  const json& sw = root["sweep"];
  if (!sw.is_object()) c.fail("sweep", "expected an object, got " + type_name(sw));
  check_keys(c, sw, "sweep",
             {"n", "boundary", "map", "goal", "process", "model", "v_gate_volt", "c_node_farad", "adc_bits",
              "a_vt_volt_um", "mismatch_seed", "leakage", "adc", "clamp_topology", "complete", "adcs"});
  if (!sw.contains("n")) c.fail("sweep.n", "missing: the array sizes N (N x N cells), e.g. [16, 32, 64]");

  SweepAxes ax;
  ax.ns = parse_list<Index>(c, sw, "n", {}, [&](const json& v, const std::string& p) {
    return static_cast<Index>(get_int(c, v, p, 3, kMaxN));
  });
  ax.boundaries = {{BoundaryMix::Dirichlet, 1.0}};
  if (sw.contains("boundary"))
    ax.boundaries = parse_boundaries(c, require_list(c, sw["boundary"], "sweep.boundary"), "sweep.boundary");
  ax.maps = {MapSpec{}};
  std::map<std::string, std::shared_ptr<const Grid>> street_cache;  // each street file loaded once
  if (sw.contains("map"))
    ax.maps = parse_maps(c, require_list(c, sw["map"], "sweep.map"), "sweep.map", base_dir, street_cache);
  ax.goals = parse_list<GoalPlacement>(
      c, sw, "goal", {GoalPlacement::Center}, [&](const json& v, const std::string& p) {
        return get_choice(c, v, p, "goal placement",
                          {GoalPlacement::Center, GoalPlacement::Corner, GoalPlacement::None});
      });
  ax.processes = parse_list<std::string>(c, sw, "process", {"2um"}, [&](const json& v, const std::string& p) {
    const std::string s = get_string(c, v, p);
    try {
      emulator::process_preset(s, p);
    } catch (const InputError& e) {
      c.fail(p, e.what());
    }
    return s;
  });
  ax.models = parse_list<ChannelModel>(
      c, sw, "model", {ChannelModel::Linear}, [&](const json& v, const std::string& p) {
        return get_choice(c, v, p, "model", {ChannelModel::Linear, ChannelModel::Mosfet});
      });
  ax.v_gates =
      parse_list<OptD>(c, sw, "v_gate_volt", {std::nullopt}, [&](const json& v, const std::string& p) {
        return positive_or_preset(c, v, p, "a gate voltage must be > 0 V");
      });
  ax.c_nodes =
      parse_list<OptD>(c, sw, "c_node_farad", {std::nullopt}, [&](const json& v, const std::string& p) {
        return positive_or_preset(c, v, p, "a node capacitance must be > 0 F");
      });
  ax.bits = parse_list<int>(c, sw, "adc_bits", {10}, [&](const json& v, const std::string& p) {
    return static_cast<int>(get_int(c, v, p, 6, kMaxAdcBits));
  });
  ax.a_vts = parse_list<OptD>(c, sw, "a_vt_volt_um", {0.0}, [&](const json& v, const std::string& p) {
    const OptD x = get_number_or_preset(c, v, p);
    if (x && *x < 0.0) c.fail(p, "A_VT must be >= 0 V um (0: no mismatch)");
    return x;
  });
  ax.mismatch_seeds = parse_list<std::uint64_t>(
      c, sw, "mismatch_seed", {1}, [&](const json& v, const std::string& p) { return get_seed(c, v, p); });
  ax.leakages = parse_list<bool>(c, sw, "leakage", {false},
                                 [&](const json& v, const std::string& p) { return get_bool(c, v, p); });
  ax.adcs = parse_list<AdcPath>(c, sw, "adc", {AdcPath::Ideal}, [&](const json& v, const std::string& p) {
    return get_choice(c, v, p, "ADC path", {AdcPath::Ideal, AdcPath::Cosim});
  });
  using CT = emulator::ClampTopology;
  ax.clamps = parse_list<CT>(c, sw, "clamp_topology", {emulator::EmulatorParams{}.clamp_topology},
                             [&](const json& v, const std::string& p) {
                               return get_choice(c, v, p, "clamp topology", {CT::Rail, CT::Node});
                             });
  ax.completes = parse_list<bool>(c, sw, "complete", {false},
                                  [&](const json& v, const std::string& p) { return get_bool(c, v, p); });
  ax.adcs_k = parse_list<unsigned>(c, sw, "adcs", {1u}, [&](const json& v, const std::string& p) {
    return static_cast<unsigned>(get_int(c, v, p, 1, 256));
  });
  return ax;
}

/// The size of the product before expanding it (guards against a huge typo).
void check_run_count(const Ctx& c, const SweepAxes& ax) {
  const double count = ax.count();
  if (count > static_cast<double>(kMaxRuns))
    c.fail("sweep", "the parameter grid has " + fmt(count) + " runs, more than the limit of " +
                        std::to_string(kMaxRuns));
}

/// Every (map, n) must be buildable and hold a goal cell.
void check_maps(const Ctx& c, const SweepAxes& ax) {
  for (std::size_t mi = 0; mi < ax.maps.size(); ++mi) {
    const MapSpec& m = ax.maps[mi];
    const std::string p = idx("sweep.map", mi);
    // Each (map, n) is built once, whatever the number of goal placements or repeated sizes.
    for (Index n : std::set<Index>(ax.ns.begin(), ax.ns.end())) {
      if (m.family == MapFamily::Maze && (n + 1 - (m.closed ? 2 : 0)) / (m.corridor_width + 1) < 2)
        c.fail(p, "maze corridor_width " + std::to_string(m.corridor_width) +
                      " is too wide for n = " + std::to_string(n) +
                      " (a serpentine maze needs (n + 1) / (corridor_width + 1) >= 2 corridors)");
      std::optional<Grid> built;
      for (GoalPlacement g : std::set<GoalPlacement>(ax.goals.begin(), ax.goals.end())) {
        if (g == GoalPlacement::None) continue;
        try {
          if (!built) built = build_map(m, n);
          choose_goal(*built, g);
        } catch (const InputError& e) {
          c.fail(p, m.label() + " at n = " + std::to_string(n) + ": " + e.what());
        }
      }
    }
  }
}

/// Every run of `runs` once per value (set(run, value)), the existing order outermost.
template <class T, class Set>
void multiply(std::vector<RunSpec>& runs, const std::vector<T>& values, Set&& set) {
  std::vector<RunSpec> out;
  out.reserve(runs.size() * values.size());
  for (const RunSpec& r : runs)
    for (const T& v : values) {
      out.push_back(r);
      set(out.back(), v);
    }
  runs = std::move(out);
}

/// The cartesian product of the dimensions, the first outermost, "preset" values resolved.
std::vector<RunSpec> expand(const SweepAxes& ax) {
  auto preset = [](const RunSpec& r) { return emulator::process_preset(r.process); };
  std::vector<RunSpec> runs(1);
  multiply(runs, ax.ns, [](RunSpec& r, Index n) { r.n = n; });
  multiply(runs, ax.boundaries, [](RunSpec& r, const BoundaryChoice& b) {
    r.boundary = b.mix;
    r.k = b.k;
  });
  multiply(runs, ax.maps, [](RunSpec& r, const MapSpec& m) { r.map = m; });
  multiply(runs, ax.goals, [](RunSpec& r, GoalPlacement g) { r.goal = g; });
  multiply(runs, ax.processes, [](RunSpec& r, const std::string& p) { r.process = p; });
  multiply(runs, ax.models, [](RunSpec& r, ChannelModel m) { r.model = m; });
  multiply(runs, ax.v_gates,
           [&](RunSpec& r, const OptD& v) { r.v_gate_volt = v ? *v : preset(r).v_gate_volt; });
  multiply(runs, ax.c_nodes,
           [&](RunSpec& r, const OptD& v) { r.c_node_farad = v ? *v : preset(r).c_node_farad; });
  multiply(runs, ax.bits, [](RunSpec& r, int b) { r.adc_bits = b; });
  multiply(runs, ax.a_vts,
           [&](RunSpec& r, const OptD& v) { r.a_vt_volt_um = v ? *v : preset(r).a_vt_volt_um; });
  // the mismatch seed only matters with mismatch
  multiply(runs, ax.mismatch_seeds,
           [](RunSpec& r, std::uint64_t s) { r.mismatch_seed = r.a_vt_volt_um > 0.0 ? s : 0; });
  multiply(runs, ax.leakages, [](RunSpec& r, bool leak) { r.leakage = leak; });
  multiply(runs, ax.adcs, [](RunSpec& r, AdcPath adc) { r.adc = adc; });
  multiply(runs, ax.clamps, [](RunSpec& r, emulator::ClampTopology t) { r.clamp_topology = t; });
  multiply(runs, ax.completes, [](RunSpec& r, bool complete) { r.complete = complete; });
  multiply(runs, ax.adcs_k, [](RunSpec& r, unsigned k) { r.adcs = k; });
  return runs;
}

/// A cosim run must be a chip that exists: the built rtl arrays and ADC widths (rtl/, docs/cosim.md),
/// the preset's gate voltage (GATE_DAC code 255), node capacitance and A_VT (the chip's mismatch
/// is the preset's, seeded), no leakage model.
void check_cosim_run(const Ctx& c, const RunSpec& r, const emulator::ProcessParams& pp) {
  const std::string why = "the co-simulated chip (\"adc\": \"cosim\") ";
  if (r.n <= 0 || r.n > Index{1} << 16 || !rtl::is_built_array(static_cast<unsigned>(r.n)))
    c.fail("sweep.adc", why + "is built for n = " + rtl::built_arrays_text() +
                            " only, not n = " + std::to_string(r.n) +
                            " (put the other sizes in a config with \"adc\": [\"ideal\"])");
  if (r.adc_bits <= 0 || !rtl::is_built_adc_bits(static_cast<unsigned>(r.adc_bits)))
    c.fail("sweep.adc",
           why + "has " + rtl::built_adc_bits_text() + "-bit ADCs, not " + std::to_string(r.adc_bits));
  if (r.v_gate_volt != pp.v_gate_volt || r.c_node_farad != pp.c_node_farad)
    c.fail("sweep.adc", why + "runs at the preset's gate voltage and node capacitance (use \"preset\")");
  if (r.a_vt_volt_um != 0.0 && r.a_vt_volt_um != pp.a_vt_volt_um)
    c.fail("sweep.adc", why + "has the preset's mismatch or none: a_vt_volt_um 0 or \"preset\", not " +
                            fmt(r.a_vt_volt_um));
  if (r.leakage) c.fail("sweep.adc", why + "has no leakage model (\"leakage\": [false])");
  if (!rtl::regmap::adc_lanes_valid(static_cast<unsigned>(r.n), r.adcs))
    c.fail("sweep.adcs", std::to_string(r.adcs) + " converters do not divide n = " + std::to_string(r.n) +
                             " (converter j reads the columns x with x mod K = j)");
}

/// A complete run (goal expansion, chip/complete.h) runs on the co-simulated chip, with Dirichlet
/// obstacles and a goal.
void check_complete_run(const Ctx& c, const RunSpec& r) {
  if (!r.complete) return;
  if (r.adc != AdcPath::Cosim)
    c.fail("sweep.complete", "goal expansion runs on the co-simulated chip: \"adc\": [\"cosim\"]");
  if (r.boundary != BoundaryMix::Dirichlet)
    c.fail("sweep.complete",
           "goal expansion needs Dirichlet obstacles (a Neumann dead end is flat: one code "
           "over the pocket): \"boundary\": [\"dirichlet\"]");
  if (r.goal == GoalPlacement::None) c.fail("sweep.complete", "goal expansion needs a goal");
}

/// The runs without duplicates (equal canonical text, e.g. a mismatch seed without mismatch),
/// each within the emulator's limits (emulator::validate) and, for "cosim", a chip that exists.
std::vector<RunSpec> checked_runs(const Ctx& c, std::vector<RunSpec> runs, const SweepSettings& st) {
  std::set<std::string> seen;
  std::vector<RunSpec> out;
  for (RunSpec& r : runs) {
    if (!seen.insert(canonical_text(r, st)).second) continue;  // a duplicate point
    emulator::EmulatorParams ep = emulator_params(r, st);
    ep.process.v_gate_volt = r.v_gate_volt;  // validate the run's gate voltage too
    try {
      emulator::validate(ep);
    } catch (const InputError& e) {
      c.fail("sweep", "process " + r.process + " with v_gate_volt " + fmt(r.v_gate_volt) + ", c_node_farad " +
                          fmt(r.c_node_farad) + ": " + e.what());
    }
    if (r.adc == AdcPath::Cosim) check_cosim_run(c, r, emulator::process_preset(r.process));
    check_complete_run(c, r);
    if (r.adc != AdcPath::Cosim && r.adcs != 1)
      c.fail("sweep.adcs",
             "parallel converters are the co-simulated chip's: \"adc\": [\"cosim\"], or \"adcs\": [1]");
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace

emulator::EmulatorParams emulator_params(const RunSpec& run, const SweepSettings& settings) {
  emulator::EmulatorParams p;
  p.process = emulator::process_preset(run.process);
  p.process.c_node_farad = run.c_node_farad;
  p.process.a_vt_volt_um = run.a_vt_volt_um > 0.0 ? run.a_vt_volt_um : p.process.a_vt_volt_um;
  if (run.a_vt_volt_um > 0.0) p.mismatch_seed = run.mismatch_seed;
  p.model = run.model;
  p.leakage = run.leakage;
  p.ideal_clamps = settings.ideal_clamps;
  p.clamp_topology = run.clamp_topology;
  p.linear_solver = settings.solver;
  p.init_volt = 0.0;
  // CVODE's tolerances at the level a settle run to the finest ADC (kMaxAdcBits) ties them to
  // (Emulator::run_until_settled: rtol V_high <= e / 100, atol <= e / 1000, e = tol or tol / 4
  // for MOSFET), for every run: so they do not depend on adc_bits, and the runs of a group
  // settled on one array stay equal to separate runs (docs/sweeps.md).
  const double e_rel =
      std::ldexp(1.0, -(kMaxAdcBits + 1)) * (run.model == emulator::ChannelModel::Mosfet ? 0.25 : 1.0);
  p.rtol = std::min(p.rtol, 0.01 * e_rel);
  p.atol_volt = std::min(p.atol_volt, 1e-3 * e_rel * p.process.v_high_volt);
  return p;
}

SweepConfig parse_sweep_config(const std::string& text, const std::string& path,
                               const std::string& base_dir) {
  const Ctx c(path);
  const json root = parse_json(c, text);
  if (!root.is_object()) c.fail("(top level)", "expected a JSON object, got " + type_name(root));
  check_keys(c, root, "", {"description", "sweep", "settings", "plots"});
  SweepConfig cfg;
  cfg.path = path;
  if (root.contains("description")) cfg.description = get_string(c, root["description"], "description");
  cfg.settings = parse_settings(c, root);
  const SweepAxes axes = parse_axes(c, root, base_dir);
  check_run_count(c, axes);
  check_maps(c, axes);
  cfg.runs = checked_runs(c, expand(axes), cfg.settings);
  cfg.plots = root.contains("plots") ? parse_plots(c, root["plots"]) : default_plot_specs();
  check_plot_selections(c, cfg);
  return cfg;
}

SweepConfig load_sweep_config(const std::string& path) {
  const std::string text = read_input_file(path, default_input_limits().max_text_bytes);
  std::filesystem::path base = std::filesystem::path(path).parent_path();
  if (base.empty()) base = ".";
  return parse_sweep_config(text, path, base.string());
}

}  // namespace hfgrid::sweep
