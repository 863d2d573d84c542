// libFuzzer target: hfgrid::sweep::parse_sweep_config (host/sweep/src/sweep_config.cpp), the
// whole validation of a sweep config from its text. Street maps resolve against the process's
// private folder, which holds one small map, street.map (its name is in the seeds and the
// dictionary). Expected outcomes: a config, or InputError (sweep_config.h). Checked on success:
// at least one run and at most the documented limit of the product, every run within the
// documented ranges (3 <= n <= kMaxN, 6 <= adc_bits <= kMaxAdcBits), no two runs with one
// canonical text (duplicates are removed), and at least one plot.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <set>
#include <string>

#include "fuzz_util.h"
#include "hfgrid/core/error.h"
#include "hfgrid/sweep/sweep_config.h"

namespace {

/// A 6 x 4 street map with free cells in a wall frame (a goal can be placed at every n).
constexpr const char* kStreetMap =
    "type octile\nheight 4\nwidth 6\nmap\n"
    "@@@@@@\n"
    "@....@\n"
    "@..@.@\n"
    "@@@@@@\n";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hfgrid;
  using namespace hfgrid::sweep;
  static const bool have_map = (fuzz::write_input("street.map", kStreetMap), true);
  (void)have_map;
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::optional<SweepConfig> cfg;
  try {
    cfg = parse_sweep_config(text, fuzz::temp_path("fuzz.json"), fuzz::temp_dir());
  } catch (const InputError&) {
    return 0;
  }
  fuzz::check(!cfg->runs.empty(), "a config expands to at least one run");
  fuzz::check(cfg->runs.size() <= 100000, "at most the documented 100000 runs");
  std::set<std::string> texts;
  for (const RunSpec& r : cfg->runs) {
    fuzz::check(r.n >= 3 && r.n <= kMaxN, "3 <= n <= kMaxN");
    fuzz::check(r.adc_bits >= 6 && r.adc_bits <= kMaxAdcBits, "6 <= adc_bits <= kMaxAdcBits");
    fuzz::check(texts.insert(canonical_text(r, cfg->settings)).second, "duplicate runs are removed");
  }
  fuzz::check(!cfg->plots.empty(), "a config has its plots or the default ones");
  return 0;
}
