// Plots and growth exponents from a sweep CSV. The CSV is the only input; the plots are PNGs
// drawn by gnuplot (Debian's gnuplot-nox) from data files and scripts this code writes beside
// them, so a user can edit a script and re-run `gnuplot sweep_settling.gp`. gnuplot is started
// without a shell, and every text in a script or data file (titles, series names from the CSV's
// fields) is one line and quoted for gnuplot, so no text can become a command.
#pragma once

#include <string>
#include <vector>

#include "hfgrid/core/grid.h"
#include "hfgrid/sweep/plot_spec.h"
#include "hfgrid/sweep/sweep_csv.h"

namespace hfgrid::sweep {

/// The least-squares slope p of log(settling time) against log(N) over one series (the rows of
/// one group_key: every parameter equal but N), and the same slope of the empty-grid theory.
struct ExponentFit {
  std::string label;  ///< the series' varying parameters, e.g. "neumann maze(w=3) 2um B=10"
  std::string group_key;
  int points = 0;
  Index n_min = 0, n_max = 0;
  double exponent = 0.0;         ///< measured p in t ~ N^p
  double theory_exponent = 0.0;  ///< the same fit of settle_theory_s (empty grid, ~2)
  double r2 = 0.0;               ///< coefficient of determination of the measured fit
};

/// One fit per group with settled runs at >= 2 distinct N.
std::vector<ExponentFit> fit_exponents(const CsvTable& table);

/// The practical size limit of one series over N (every parameter but N equal, seeds averaged):
/// the largest tested N such that the validity at every tested N' <= N is >= `threshold_percent`.
struct SizeLimit {
  std::string label;
  Index n_limit = 0;       ///< 0: already below the threshold at the smallest N
  Index n_first_fail = 0;  ///< the smallest tested N below the threshold (0: none)
  Index n_max_tested = 0;
  double validity_at_limit = 0.0;
};
std::vector<SizeLimit> size_limits(const CsvTable& table, double threshold_percent = 99.0);

/// The series label of a row: the parameters that vary over the table (except `skip` columns),
/// with the map's seed left out when `drop_seeds` (so seeds are averaged).
std::string series_label(const CsvTable& table, const std::vector<std::string>& row,
                         const std::vector<std::string>& skip, bool drop_seeds);

/// The rows of `table` that `spec.where` selects (every clause matches one of its values), same
/// header. Throws InputError when a clause names a column the table lacks.
CsvTable select_rows(const CsvTable& table, const PlotSpec& spec);

/// For each spec: DIR/STEM.dat and DIR/STEM.gp from the rows it selects, and the PNG DIR/spec.file
/// by running gnuplot on the script when `run_gnuplot`; then DIR/sweep_exponents.csv and
/// DIR/sweep_size_limits.csv over the whole table. Returns the PNG paths. A spec that selects no
/// row (or names a column the CSV lacks) is an InputError "CONFIG: plots[i].where: ..." raised
/// before any file is written. Throws hfgrid::Error when gnuplot fails or is missing.
std::vector<std::string> write_plots(const CsvTable& table, const std::string& dir,
                                     const std::vector<PlotSpec>& specs, const std::string& config_path,
                                     bool run_gnuplot = true);
/// The same with default_plot_specs().
std::vector<std::string> write_plots(const CsvTable& table, const std::string& dir, bool run_gnuplot = true);

}  // namespace hfgrid::sweep
