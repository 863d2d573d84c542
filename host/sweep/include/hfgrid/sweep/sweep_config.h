// A sweep configuration: a JSON parameter grid whose cartesian product is a list of runs of the
// emulated analog array. docs/sweeps.md documents every key.
//
// The whole configuration is validated before anything runs: unknown keys (named with their JSON
// path), wrong types, empty lists, impossible sizes (N < 3 or N > kMaxN, a maze corridor too wide
// for N, a map without a free cell for the goal), unreadable street maps, emulator parameters
// that emulator::validate() rejects, numbers outside the range of a double and plot text (titles,
// street map names) that is not printable on one line are InputErrors naming the config file and
// the JSON path.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "hfgrid/core/field.h"
#include "hfgrid/core/grid.h"
#include "hfgrid/emulator/process.h"
#include "hfgrid/sweep/plot_spec.h"

namespace hfgrid::sweep {

/// Largest array side a sweep accepts (the emulator's Krylov path handles 1024^2, see
/// docs/analog-model.md; larger arrays do not fit this project's time budget).
inline constexpr Index kMaxN = 1024;

enum class MapFamily { Empty, Random, Street, Maze };
const char* to_string(MapFamily f);

/// Where the goal cell goes.
enum class GoalPlacement {
  Center,  ///< the cell of the largest free component nearest the array's centre
  Corner,  ///< the cell of the largest free component nearest (0, 0)
  None,    ///< no goal: only the ring (at V_high) clamps the array; no validity is measured
};
const char* to_string(GoalPlacement g);

/// How a run's field reaches the descent check.
enum class AdcPath {
  Ideal,  ///< Emulator::sample() through the ideal B-bit quantiser (sweep_run.h), in this process
  Cosim,  ///< the co-simulated chip (rtl + analog core): program, settle, SAR burst readout, in a
          ///< child process (one EmulatedChip per process); needs a built n and B (rtl/built_chips.h)
};
const char* to_string(AdcPath a);

/// One map of the family list (already expanded: one density, one seed, one width).
struct MapSpec {
  MapFamily family = MapFamily::Empty;
  double density = 0.0;      ///< random: probability of an obstacle per cell
  std::uint64_t seed = 0;    ///< random: generator seed (map_generator.h)
  Index corridor_width = 0;  ///< maze: corridor width in cells (serpentine maze)
  /// maze: closed in a 1-cell wall frame (the ring cannot reach the lanes) with a Source cell at
  /// the far end of the corridor: one long corridor between the source and a goal at its start.
  bool closed = false;
  std::string file;                    ///< street: the map file, resolved against the config's folder
  std::string file_label;              ///< street: the file's name (the run key uses it and file_hash)
  std::uint64_t file_hash = 0;         ///< street: FNV-1a 64 of the file's bytes
  std::shared_ptr<const Grid> source;  ///< street: the map as loaded (shared by every run)

  /// "empty", "random(0.2,seed=1)", "maze(w=3)", "maze(w=3,closed)", "street(Berlin_1_256.map)".
  std::string label() const;
};

/// One run: every parameter resolved to a value (presets applied).
struct RunSpec {
  Index n = 0;  ///< the array is n x n cells
  BoundaryMix boundary = BoundaryMix::Dirichlet;
  double k = 1.0;  ///< eq. (9) weight of the Dirichlet part (Mixed only)
  MapSpec map;
  GoalPlacement goal = GoalPlacement::Center;
  std::string process = "2um";
  emulator::ChannelModel model = emulator::ChannelModel::Linear;
  double v_gate_volt = 0.0;   ///< gate voltage of the on channels
  double c_node_farad = 0.0;  ///< node capacitance
  int adc_bits = 10;          ///< B, 6..14
  AdcPath adc = AdcPath::Ideal;
  double a_vt_volt_um = 0.0;        ///< Pelgrom A_VT; 0 = no mismatch
  std::uint64_t mismatch_seed = 0;  ///< used when a_vt_volt_um > 0
  bool leakage = false;
  /// Where channels at clamped cells end (docs/analog-model.md, "Clamp topology"). Runs keyed
  /// before the topology was part of a run were the node topology: their keys stay theirs.
  emulator::ClampTopology clamp_topology = emulator::EmulatorParams{}.clamp_topology;
  /// adc = cosim only: successive goal expansion (chip/complete.h) after the one settle; the
  /// validity columns then give the protocol's, and rounds / chip_time_s its cost.
  bool complete = false;
  /// adc = cosim only: SAR converters working in parallel on the chip (K dividing n; docs/chip.md,
  /// "Parallel converters"). 1 for ideal runs.
  unsigned adcs = 1;
};

/// Settings shared by every run of a sweep (part of every run key).
struct SweepSettings {
  double t_max_s = 1e-2;   ///< cap of each settle run, seconds (a run that hits it: settled 0)
  bool kt_c_noise = true;  ///< sample with kT/C noise (Emulator::sample)
  std::uint64_t noise_seed = 1;
  bool ideal_clamps = false;  ///< clamp nodes ideally instead of through switches
  emulator::EmulatorParams::LinearSolver solver = emulator::EmulatorParams::LinearSolver::Auto;
};

struct SweepConfig {
  std::string path;         ///< the config file
  std::string description;  ///< free text from the config
  SweepSettings settings;
  std::vector<RunSpec> runs;  ///< the expanded cartesian product, duplicates removed, in order
  /// The `"plots"` section, validated against `runs` (every `where` value matches a run, every
  /// selection is non-empty); default_plot_specs() when the config has none.
  std::vector<PlotSpec> plots;
};

/// Reads, expands and validates a config file. Throws InputError ("FILE: json.path: what").
SweepConfig load_sweep_config(const std::string& path);
/// The same from text; `path` names it in errors and `base_dir` resolves street-map files.
SweepConfig parse_sweep_config(const std::string& text, const std::string& path, const std::string& base_dir);

/// The run's parameters and the settings as one canonical text ("n=64;bc=dirichlet;...").
std::string canonical_text(const RunSpec& run, const SweepSettings& settings, bool with_n = true);
/// The 64-bit FNV-1a hash of `text` (hfgrid::fnv1a64, core/hash.h) as 16 hex digits.
std::string hash_hex(const std::string& text);
/// The run key: hash_hex(canonical_text(run, settings)).
std::string run_key(const RunSpec& run, const SweepSettings& settings);
/// The key of the run's series over N: hash_hex(canonical_text(run, settings, false)).
std::string group_key(const RunSpec& run, const SweepSettings& settings);

/// The finest ADC a sweep accepts (`adc_bits` 6..14).
inline constexpr int kMaxAdcBits = 14;

/// The emulator parameters of a run: the process preset with the run's node capacitance, A_VT
/// and mismatch seed, model, leakage, clamps and solver. The gate voltage is NOT applied here: the
/// channel width is sized by the preset's R_on at the preset's gate voltage, and the run's gate
/// voltage is then set on the built array (Emulator::set_gate_voltage), as a gate DAC would.
/// CVODE's tolerances are those of a settle run at kMaxAdcBits, whatever the run's adc_bits.
emulator::EmulatorParams emulator_params(const RunSpec& run, const SweepSettings& settings);

/// The run's n x n map of Free and DirichletObstacle cells (before the boundary kind and goal).
/// Street maps are scaled by area-weighted majority: target cell (x, y) covers the source box
/// [x W/n, (x+1) W/n) x [y H/n, (y+1) H/n); it is blocked when blocked source area >= half the box.
Grid build_map(const MapSpec& map, Index n);
/// Scales a 2-D grid of Free/blocked cells to n x n by the rule of build_map: core's
/// resample_majority(source, n, n) (core/grid_algorithms.h).
Grid scale_map(const Grid& source, Index n);
/// The goal cell for `placement` on `map` (-1 for None). Throws InputError when there is no free cell.
Index choose_goal(const Grid& map, GoalPlacement placement);

}  // namespace hfgrid::sweep
