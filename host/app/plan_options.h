// The options and JSON pieces shared by `hfgrid plan` (cmd_plan.cpp) and its chip backend
// (cmd_plan_chip.cpp).
#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cli_common.h"
#include "hfgrid/chip/emulated_session.h"
#include "hfgrid/core/map_io.h"
#include "hfgrid/planner/planner.h"

namespace hfgrid::cli {

struct PlanOptions {
  MapOptions map;
  std::string start, starts, scen, field, png;
  std::vector<std::string> goals;
  std::string bc = "dirichlet";
  std::vector<double> ks{0.5};
  std::size_t sample = 0;
  std::uint64_t seed = 1;
  bool json = false;
  bool validity = false;
  bool verify = false;
  std::string backend = "digital";  ///< digital | chip (the emulated chip through the host driver)
  EmulatedChipOptions chip;
  std::string chip_path = "streamline";
  bool complete = false;  ///< --complete: successive goal expansion on the chip (chip/complete.h)
  Index scale = 1;
};

/// The JSON object of one query (reachable, reached, reason, escapes, path, length, times).
nlohmann::json query_json(const PlanResult& r, double field_s);
/// The keys naming a MovingAI scenario: start, goal and the line of the .scen file.
nlohmann::json scenario_json(const Scenario& s);
/// Notes the validity score and, for a single --start, adds its keys to `out` (validity_percent,
/// validity_reachable_cells, and validity_s when `with_seconds`).
void add_validity(const ValidityReport& v, bool single_start, bool with_seconds, nlohmann::json& out);
/// --sample N when given.
std::optional<std::size_t> sample(const PlanOptions& o, const CLI::App& cmd);
/// `hfgrid plan --backend chip` (cmd_plan_chip.cpp).
int run_plan_chip(const PlanOptions& o, const CLI::App& cmd, BoundaryMix mix);

}  // namespace hfgrid::cli
