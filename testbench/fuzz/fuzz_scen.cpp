// libFuzzer target: hfgrid::read_scenarios (host/core/src/movingai_map.cpp), the MovingAI .scen
// reader, on arbitrary bytes. Expected outcomes: the scenarios, or InputError (map_io.h).
// Checked on success: every row as Scenario documents it (a map name, a positive size, start
// and goal inside it, a finite non-negative optimal length, its line after the version line),
// and read_scenarios_for with the first row's map name accepts the file exactly when every row
// names that map.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "fuzz_util.h"
#include "hfgrid/core/error.h"
#include "hfgrid/core/map_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hfgrid;
  const std::string path = fuzz::write_input("input.scen", data, size);
  std::vector<Scenario> scen;
  try {
    scen = read_scenarios(path);
  } catch (const InputError&) {
    return 0;
  }
  long last_line = 1;
  for (const Scenario& s : scen) {
    fuzz::check(s.line > last_line, "scenarios come in file order, after the version line");
    last_line = s.line;
    fuzz::check(s.bucket >= 0, "the bucket is non-negative");
    fuzz::check(!s.map.empty(), "every scenario names a map");
    fuzz::check(s.width >= 1 && s.height >= 1, "the map size is positive");
    for (const Coord& c : {s.start, s.goal}) {
      fuzz::check(c.size() == 2, "start and goal are 2-D");
      fuzz::check(c[0] >= 0 && c[0] < s.width && c[1] >= 0 && c[1] < s.height, "start and goal lie inside");
    }
    fuzz::check(std::isfinite(s.optimal_length) && s.optimal_length >= 0, "the optimal length is >= 0");
  }
  if (scen.empty()) return 0;
  // read_scenarios_for compares file names: every row must name the first row's map.
  const std::string want = std::filesystem::path(scen.front().map).filename().string();
  bool all_same = true;
  for (const Scenario& s : scen)
    all_same = all_same && std::filesystem::path(s.map).filename().string() == want;
  if (want.empty() || want == "." || want == "..") return 0;  // no file name to pass as --map
  bool accepted = true;
  try {
    read_scenarios_for(path, fuzz::temp_path(want));
  } catch (const InputError&) {
    accepted = false;
  }
  fuzz::check(accepted == all_same, "read_scenarios_for accepts exactly the files whose rows name its map");
  return 0;
}
