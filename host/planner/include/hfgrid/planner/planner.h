// The harmonic planner: set the grid, the goals and the boundary mix, compute the field once,
// then answer many path queries (Connolly & Grupen 1993, §3).
//
// Completeness (paper §3.2): a path exists exactly when the start's connected free region (2n
// neighbours, periodic axes wrapped) holds a goal. The planner decides that combinatorially and
// says so with the reason; in a region with a goal the wide-exponent field keeps a descent
// direction everywhere (planning_field.h), and the streamline follows it (streamline.h).
#pragma once

#include <string>
#include <vector>

#include "hfgrid/core/field.h"
#include "hfgrid/core/grid.h"
#include "hfgrid/core/grid_algorithms.h"
#include "hfgrid/planner/planning_field.h"
#include "hfgrid/planner/streamline.h"

namespace hfgrid {

struct PlannerParams {
  BoundaryMix mix = BoundaryMix::Dirichlet;
  double k = 0.5;  ///< eq. (9) weight, with BoundaryMix::Mixed
  StreamlineParams streamline;
};

struct PlanResult {
  bool reachable = false;  ///< the start's free region holds a goal
  bool reached = false;    ///< the path ends inside a goal cell
  std::string reason;
  Index escapes = 0;  ///< neighbourhood searches used (plateaus, critical points)
  Streamline path;
  double query_s = 0.0;  ///< seconds
};

/// % of reachable free cells whose streamline (from the cell centre) reaches a goal.
struct ValidityReport {
  Index reachable_cells = 0;
  Index reached_cells = 0;
  Index cells_with_escapes = 0;  ///< reached cells whose own trace used an escape
  double percent = 0.0;
  double seconds = 0.0;
  bool memoised = true;  ///< traces ended on joining a bin (1/4 cell) of an earlier successful one
  std::vector<Index> failed_cells;
};

/// How a field file is written.
enum class FieldFileForm {
  Auto,  ///< log form if any value is negative (or -inf), phi form otherwise
  Phi,   ///< phi in [0, 1]
  Log,   ///< log(1 - phi) <= 0, -inf at obstacles
};

class Planner {
 public:
  explicit Planner(PlannerParams params = {}) : params_(params) {}

  /// The map; its obstacles keep their kinds until the boundary mix overrides them.
  void set_grid(Grid grid);
  /// Places the goals (replacing earlier ones). Goals in obstacles are dropped and returned as
  /// warnings; a goal outside the grid, or none left, is an InputError.
  std::vector<std::string> set_goals(const std::vector<Coord>& goals);
  void set_boundary(BoundaryMix mix, double k);
  void set_streamline_params(const StreamlineParams& p) { params_.streamline = p; }

  /// Solves the field for the current grid, goals and mix.
  const PlanningFieldStats& compute_field();
  /// Uses a field computed elsewhere (it must belong to this grid and goals).
  void set_field(PlanningField field);
  /// Reads a `.npy` float64 field of this grid (phi, or log(1 - phi) as `hfgrid solve --out-log`
  /// writes it). Values that are not a potential are an InputError naming the file and cell.
  void load_field(const std::string& path, FieldFileForm form = FieldFileForm::Auto);

  /// One path query from a cell (InputError when outside the grid or in an obstacle).
  PlanResult plan(const Coord& start) const;
  /// The validity score over every reachable free cell.
  ValidityReport validity(bool memoised = true) const;

  bool reachable(Index cell) const;
  const Grid& grid() const { return grid_; }
  const PlanningField& field() const { return field_; }
  const PlanningFieldStats& field_stats() const { return stats_; }
  const PlannerParams& params() const { return params_; }

 private:
  /// Marks the free components of grid_ (components_, labelled once per grid by set_grid) that
  /// hold a goal (paper §3.2: "no path" is decided combinatorially).
  void mark_goal_components();

  PlannerParams params_;
  Grid base_, grid_;
  ComponentLabels components_;        // the free components of grid_
  std::vector<char> component_goal_;  // per component: holds a goal
  PlanningField field_;
  PlanningFieldStats stats_;
};

}  // namespace hfgrid
