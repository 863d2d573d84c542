// Names, canonical text and run keys of sweep runs (sweep_config.h). A run key is the FNV-1a 64
// hash (core/hash.h) of the canonical text: a resumed CSV finds its rows by it, so the text of an
// existing run must never change.
#include "hfgrid/sweep/sweep_config.h"

#include <cstdio>

#include "hfgrid/core/hash.h"
#include "sweep_json.h"

namespace hfgrid::sweep {

const char* to_string(MapFamily f) {
  switch (f) {
    case MapFamily::Empty: return "empty";
    case MapFamily::Random: return "random";
    case MapFamily::Street: return "street";
    case MapFamily::Maze: return "maze";
  }
  return "?";
}

const char* to_string(AdcPath a) { return a == AdcPath::Cosim ? "cosim" : "ideal"; }

const char* to_string(GoalPlacement g) {
  switch (g) {
    case GoalPlacement::Center: return "center";
    case GoalPlacement::Corner: return "corner";
    case GoalPlacement::None: return "none";
  }
  return "?";
}

std::string MapSpec::label() const {
  switch (family) {
    case MapFamily::Empty: return "empty";
    case MapFamily::Random: {
      char buf[64];
      std::snprintf(buf, sizeof buf, "random(%g,seed=%llu)", density, static_cast<unsigned long long>(seed));
      return buf;
    }
    case MapFamily::Maze: return "maze(w=" + std::to_string(corridor_width) + (closed ? ",closed)" : ")");
    case MapFamily::Street: return "street(" + file_label + ")";
  }
  return "?";
}

std::string hash_hex(const std::string& text) {
  char buf[20];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(fnv1a64(text)));
  return buf;
}

std::string canonical_text(const RunSpec& r, const SweepSettings& s, bool with_n) {
  std::string t;
  if (with_n) t += "n=" + std::to_string(r.n) + ";";
  t += "bc=" + std::string(to_string(r.boundary));
  if (r.boundary == BoundaryMix::Mixed) t += ";k=" + fmt(r.k);
  t += ";map=" + std::string(to_string(r.map.family));
  switch (r.map.family) {
    case MapFamily::Empty: break;
    case MapFamily::Random:
      t += ";density=" + fmt(r.map.density) + ";map_seed=" + std::to_string(r.map.seed);
      break;
    case MapFamily::Maze:
      t += ";corridor=" + std::to_string(r.map.corridor_width) + (r.map.closed ? ";closed=1" : "");
      break;
    case MapFamily::Street:
      t += ";file=" + r.map.file_label + ";file_fnv=" + std::to_string(r.map.file_hash);
      break;
  }
  t += ";goal=" + std::string(to_string(r.goal));
  t += ";process=" + r.process + ";model=" + emulator::to_string(r.model);
  t += ";v_gate=" + fmt(r.v_gate_volt) + ";c_node=" + fmt(r.c_node_farad);
  t += ";bits=" + std::to_string(r.adc_bits);
  // Ideal runs keep the key they had before the adc key existed (their CSVs resume).
  if (r.adc == AdcPath::Cosim) t += ";adc=cosim";
  t += ";a_vt=" + fmt(r.a_vt_volt_um);
  if (r.a_vt_volt_um > 0.0) t += ";mismatch_seed=" + std::to_string(r.mismatch_seed);
  t += ";leakage=" + std::string(r.leakage ? "1" : "0");
  t += ";t_max=" + fmt(s.t_max_s) +
       ";noise=" + (s.kt_c_noise ? std::to_string(s.noise_seed) : std::string("off"));
  t += ";ideal_clamps=" + std::string(s.ideal_clamps ? "1" : "0");
  // Runs keyed before the clamp topology was part of a run were the node topology (they resume).
  if (r.clamp_topology == emulator::ClampTopology::Rail) t += ";clamp=rail";
  // Runs keyed before goal expansion existed were single settles (they resume).
  if (r.complete) t += ";complete=1";
  if (r.adcs != 1) t += ";adcs=" + std::to_string(r.adcs);
  // The linear solver changes the trajectory only within the integrator's tolerances, but a
  // resumed CSV must be the same computation: it is part of the key.
  t += ";solver=" + std::to_string(static_cast<int>(s.solver));
  return t;
}

std::string run_key(const RunSpec& run, const SweepSettings& settings) {
  return hash_hex(canonical_text(run, settings, true));
}
std::string group_key(const RunSpec& run, const SweepSettings& settings) {
  return hash_hex(canonical_text(run, settings, false));
}

}  // namespace hfgrid::sweep
