// The options and JSON pieces shared by `hfgrid plan` (cmd_plan.cpp) and its chip backend
// (cmd_plan_chip.cpp).
#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cli_common.h"
#if HFGRID_HAVE_COSIM
#include "hfgrid/chip/emulated_session.h"
#endif
#include "hfgrid/core/map_io.h"
#include "hfgrid/planner/planner.h"

namespace hfgrid::cli {

struct PlanOptions {
  MapOptions map;
  std::string start, starts, scen, field, png;
  std::string csv;                       ///< --csv: one row per --scen query
  std::string start_world;               ///< --start-world X,Y (metres)
  std::vector<std::string> goals_world;  ///< --goal-world X,Y (metres), each
  double resolution_m = 0.0;             ///< --resolution: metres per cell of a map without metadata
  std::string origin;                    ///< --origin X,Y[,YAW]: metres, radians (map_server's origin)
  std::vector<std::string> goals;
  std::string bc = "dirichlet";
  std::vector<double> ks{0.5};
  std::size_t sample = 0;
  std::uint64_t seed = 1;
  int jobs = 0;                      ///< --jobs: --scen component solves at once (0: one per processor)
  std::string scen_fields = "auto";  ///< --scen-fields: auto|per-scenario|map-factor
  bool json = false;
  bool validity = false;
  bool verify = false;
  std::string backend = "digital";  ///< digital | chip (the emulated chip through the host driver)
#if HFGRID_HAVE_COSIM
  EmulatedChipOptions chip;
#endif
  std::string chip_path = "streamline";
  bool complete = false;  ///< --complete: successive goal expansion on the chip (chip/complete.h)
  Index scale = 1;
};

/// The map of a plan command and its metric frame: a ROS map's resolution and origin, or
/// --resolution/--origin for another format (frame.metric false when neither gives one).
struct PlanMap {
  Grid grid;
  MapMetadata frame;
};

/// The JSON object of one query (reachable, reached, reason, escapes, path, length, times).
nlohmann::json query_json(const PlanResult& r, double field_s);
/// The keys naming a MovingAI scenario: start, goal and the line of the .scen file.
nlohmann::json scenario_json(const Scenario& s);
/// Notes the validity score and, for a single --start, adds its keys to `out` (validity_percent,
/// validity_reachable_cells, and validity_s when `with_seconds`).
void add_validity(const ValidityReport& v, bool single_start, bool with_seconds, nlohmann::json& out);
/// "path_world" in `query` (the path in metres) when the map has a metric frame; `scale`: the path
/// is on the map downscaled by this factor (the chip backend's --scale).
void add_path_world(nlohmann::json& query, const Streamline& path, const PlanMap& map, Index scale = 1);
/// With --csv: refuses an output that is one of the command's inputs (--map, --scen), before any work.
void check_csv_output(const PlanOptions& o);
/// The progress line of a --scen run on a terminal (stderr is one), else an empty callback.
std::function<void(std::size_t, std::size_t)> scen_progress(const std::string& label);
/// --sample N when given.
std::optional<std::size_t> sample(const PlanOptions& o, const CLI::App& cmd);
#if HFGRID_HAVE_COSIM
/// `hfgrid plan --backend chip` (cmd_plan_chip.cpp).
int run_plan_chip(const PlanOptions& o, const CLI::App& cmd, BoundaryMix mix, const PlanMap& map);
#endif

}  // namespace hfgrid::cli
