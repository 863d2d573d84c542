// One plot of a sweep's `"plots"` config section: which figure (kind), which CSV rows (a `where`
// filter over parameter columns), how the rows form series, its title and its PNG's name.
// docs/sweeps.md ("Plot specs") documents the keys; sweep_config.cpp parses and validates them,
// sweep_plots.cpp draws them.
#pragma once

#include <string>
#include <vector>

namespace hfgrid::sweep {

enum class PlotKind {
  SettlingVsN,         ///< settling time to 1/2 LSB vs N, log-log, with the empty-grid theory (dashed)
  ValidityVsBits,      ///< validity vs ADC bits
  ValidityVsMismatch,  ///< validity vs Pelgrom A_VT
  MinDiffVsN,          ///< smallest neighbouring drop along descent vs N (min, 10th percentile, 1 LSB)
};
const char* to_string(PlotKind k);
/// The kinds by name, for parsing and for the error message that lists them.
const std::vector<std::pair<std::string, PlotKind>>& plot_kinds();

/// One value a `where` column may take: a number (compared numerically, relative 1e-9, so 0.03
/// matches the CSV's "0.03" and 10 matches "10") or a string (compared exactly).
struct WhereValue {
  bool numeric = false;
  double number = 0.0;
  std::string text;
  bool matches(const std::string& field) const;
  std::string to_string() const;
};

/// A row is selected when, for every clause, its column equals one of the clause's values.
struct WhereClause {
  std::string column;
  std::vector<WhereValue> values;
};

struct PlotSpec {
  PlotKind kind = PlotKind::SettlingVsN;
  std::string file;   ///< the PNG's name inside the --plots folder ("sweep_limits_settling.png")
  std::string title;  ///< empty: the kind's default title
  std::vector<WhereClause> where;
  /// Columns whose values name a series (rows with equal values and equal x are averaged).
  /// Empty: every parameter column that varies over the selected rows (map seeds averaged).
  std::vector<std::string> series;
  std::string key;  ///< where it came from, for errors: "plots[2]" (or "default" without a section)

  /// The file name without ".png": the stem of the .dat and .gp files beside it.
  std::string stem() const;
};

/// The columns a `where` clause or a `series` list may name: the run's parameters, which the
/// config determines (so a selection can be checked before anything runs).
const std::vector<std::string>& plot_parameter_columns();

/// The plots drawn when a config has no `"plots"` section: one per kind over every row,
/// sweep_settling.png, sweep_validity_bits.png, sweep_validity_mismatch.png, sweep_min_drop.png.
std::vector<PlotSpec> default_plot_specs();

}  // namespace hfgrid::sweep
