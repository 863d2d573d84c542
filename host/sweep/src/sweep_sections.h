// The list-valued sections of a sweep config (private to hfgrid::sweep): boundaries, maps and
// plots, each validated with its JSON path (sweep_json.h).
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "hfgrid/sweep/sweep_config.h"
#include "sweep_json.h"

namespace hfgrid::sweep {

struct BoundaryChoice {
  BoundaryMix mix;
  double k;  ///< eq. (9) weight of the Dirichlet part
};

/// `sweep.boundary`: "dirichlet", "neumann" or {"type": "mixed", "k": K or [K...]}.
std::vector<BoundaryChoice> parse_boundaries(const Ctx& c, const json& list, const std::string& jpath);

/// `sweep.map`: the families expanded (one MapSpec per density x seed, corridor width or file).
/// Street files resolve against `base_dir` and load once into `street_cache` (by resolved path).
std::vector<MapSpec> parse_maps(const Ctx& c, const json& list, const std::string& jpath,
                                const std::string& base_dir,
                                std::map<std::string, std::shared_ptr<const Grid>>& street_cache);

/// The `"plots"` section: syntax only (the selection is checked against the runs afterwards).
std::vector<PlotSpec> parse_plots(const Ctx& c, const json& list);

/// Every `where` value must match some run and every plot's selection must be non-empty: a typo
/// in a filter is reported before the sweep runs, not as an empty figure after it.
void check_plot_selections(const Ctx& c, const SweepConfig& cfg);

}  // namespace hfgrid::sweep
