// Plot specs of a sweep config (see plot_spec.h).
#include "hfgrid/sweep/plot_spec.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "hfgrid/sweep/sweep_csv.h"

namespace hfgrid::sweep {

const std::vector<std::pair<std::string, PlotKind>>& plot_kinds() {
  static const std::vector<std::pair<std::string, PlotKind>> kinds = {
      {"settling_vs_n", PlotKind::SettlingVsN},
      {"validity_vs_bits", PlotKind::ValidityVsBits},
      {"validity_vs_mismatch", PlotKind::ValidityVsMismatch},
      {"min_diff_vs_n", PlotKind::MinDiffVsN}};
  return kinds;
}

const char* to_string(PlotKind k) {
  for (const auto& [name, kind] : plot_kinds())
    if (kind == k) return name.c_str();
  return "?";
}

bool WhereValue::matches(const std::string& field) const {
  if (!numeric) return field == text;
  if (field.empty()) return false;
  char* end = nullptr;
  const double x = std::strtod(field.c_str(), &end);
  if (!end || *end != '\0') return false;
  // The CSV prints numbers with 9 significant digits (sweep_csv.cpp): relative 1e-9 is exact
  // for every value a config can name, and 0 matches only 0.
  return std::abs(x - number) <= 1e-9 * std::max(std::abs(x), std::abs(number));
}

std::string WhereValue::to_string() const {
  if (!numeric) return "\"" + text + "\"";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", number);
  return buf;
}

std::string PlotSpec::stem() const { return file.substr(0, file.size() - 4); }

const std::vector<std::string>& plot_parameter_columns() {
  // The CSV's parameter block, n .. complete, without the two columns the run computes
  // (r_on_ohm, lsb_volt): what the config alone determines.
  static const std::vector<std::string> cols = [] {
    const auto& all = csv_columns();
    auto first = std::find(all.begin(), all.end(), "n"), last = std::find(all.begin(), all.end(), "complete");
    std::vector<std::string> out;
    for (auto it = first; it != all.end() && it <= last; ++it)
      if (*it != "r_on_ohm" && *it != "lsb_volt") out.push_back(*it);
    return out;
  }();
  return cols;
}

std::vector<PlotSpec> default_plot_specs() {
  std::vector<PlotSpec> out;
  const std::pair<PlotKind, const char*> defs[] = {
      {PlotKind::SettlingVsN, "sweep_settling.png"},
      {PlotKind::ValidityVsBits, "sweep_validity_bits.png"},
      {PlotKind::ValidityVsMismatch, "sweep_validity_mismatch.png"},
      {PlotKind::MinDiffVsN, "sweep_min_drop.png"}};
  for (const auto& [kind, file] : defs) {
    PlotSpec s;
    s.kind = kind;
    s.file = file;
    s.key = "default";
    out.push_back(s);
  }
  return out;
}

}  // namespace hfgrid::sweep
