// One factorisation of a map's Laplace matrix, from which the field of any single goal is a
// pair of triangular solves: the planner's path for many goals on one map (scenario sets).
//
// Why it is the same field. Let A be the matrix of the map with no goal (laplace_system.h), the
// goal's cell g an unknown like any free cell, and v = A^{-1} e_g (the discrete Green's function
// of g). Then (A v)_i = 0 at every unknown i != g, and the row of such an i is the same whether
// g is a goal or a free cell: a face to either counts once on the diagonal and the link to g
// carries v_g. So u = v / v_g is 1 at g and solves the equations of the map with its goal at g,
// whose unknowns are those of A less g: u is that field. The substitutions run in wide-exponent
// arithmetic and add nonnegative terms only (wide_cholesky.h), so u keeps its relative accuracy
// at any depth, and a field costs nnz(L) operations instead of a solve.
//
// What can fail. The factor is computed in double: a fill entry that joins two cells through a
// long eliminated stretch of corridor is about exp(-a d) (d its length) and underflows past a
// few hundred cells, cutting the far end off (wide_cholesky.h gives the mechanism; the per-goal
// wide Cholesky avoids it by eliminating in bands of one goal's distance, which one factor for
// every goal cannot do). The factor is therefore checked once: every entry of L below the
// diagonal must be at least 2^-960. Every such entry is a sum of same-signed terms, so a term
// that underflowed (below 2^-1022) is at most a relative 2^-62 of it (times the number of terms):
// none that matters was lost. A map that fails the check is not factored (make() says why).
#pragma once

#include <optional>
#include <string>

#include "hfgrid/core/grid.h"
#include "hfgrid/core/laplace_system.h"
#include "hfgrid/planner/wide_cholesky.h"
#include "hfgrid/planner/wide_field.h"

namespace hfgrid {

struct MapFactorStats {
  Index unknowns = 0;
  double nnz_l = 0.0;           ///< entries of L
  double smallest_entry = 0.0;  ///< the smallest |l_ij| below the diagonal (the check above)
  double seconds = 0.0;         ///< assembly, ordering, analysis, factorisation and the check
};

class MapFactor {
 public:
  /// The smallest entry of L below its diagonal that the factor accepts: 2^-960.
  static constexpr double kSmallestEntry = 0x1p-960;
  /// Entries of L above which make() declines (12 bytes each: 3 GiB).
  static constexpr double kMaxEntries = 268435456.0;

  /// Factors the matrix of `map` with its goals made free cells and every obstacle of kind
  /// `obstacle` (Dirichlet or Neumann; InputError otherwise). Returns std::nullopt, with the
  /// reason in `why` when given, when L would exceed `max_entries` entries, when an entry of L
  /// falls below kSmallestEntry, or when CHOLMOD fails.
  static std::optional<MapFactor> make(const Grid& map, CellKind obstacle, std::string* why = nullptr,
                                       double max_entries = kMaxEntries);

  /// True when the field of a goal at `cell` comes from this factor: the cell is an unknown of
  /// the goal-less map (a free cell of a component that touches a clamp or the ring; a goal in
  /// a floating Neumann pocket makes its own system).
  bool covers(Index cell) const;
  /// The field of the map with its one goal at `cell` (covers(cell) must hold; InputError
  /// otherwise): u = 1 at the goal, 0 where it does not reach, as
  /// PlanningField::compute_component gives it. Const: threads may ask for fields at once.
  WideField field(Index cell) const;

  const MapFactorStats& stats() const { return stats_; }

 private:
  MapFactor() = default;
  GridShape shape_;
  std::vector<int> position_of_cell_;  ///< per cell: its unknown's position in the factor, or -1
  WideCholesky chol_;
  MapFactorStats stats_;
};

}  // namespace hfgrid
