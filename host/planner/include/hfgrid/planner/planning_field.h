// The potential a planner descends: phi = k phi_D + (1 - k) phi_N (Connolly & Grupen 1993,
// eq. (9)), held as its wide-exponent components u = 1 - phi (wide_field.h), with the descent
// direction of its multilinear interpolant between cell centres (paper §3.1).
//
// Descent of phi is ascent of u. Where a component is numerically flat over the interpolation
// stencil (its corner values agree to `flat_tol`: a Neumann dead end, where phi_N is constant),
// its gradient is rounding noise and the sum k u_D + (1 - k) u_N has lost u_D's variation in any
// floating-point value. The direction is then the combination of the other components'
// gradients, k grad u_D + (1 - k) grad u_N taken term by term in wide arithmetic, without the
// flat term: the gradients (directions) are combined, not the values.
#pragma once

#include <memory>
#include <span>
#include <vector>

#include "hfgrid/core/field.h"
#include "hfgrid/core/grid.h"
#include "hfgrid/planner/wide_field.h"

namespace hfgrid {

/// What a direction evaluation found.
enum class DirectionStatus {
  Ok,        ///< a unit descent direction
  Flat,      ///< every component is flat here (a plateau: phi constant to flat_tol)
  Critical,  ///< the gradient vanishes relative to the local potential (a saddle or extremum)
};

/// A comparable potential value: u = 1 - phi combined by eq. (9), and the Dirichlet component
/// (or u again) that orders points inside a region where the combination is flat.
struct PotentialKey {
  Wide u;
  Wide tie;
};

/// How the wide-range components are computed: layered multigrid (wide_multigrid.h), the
/// default, with a cost about linear in the cells; or the banded wide Cholesky factorisation
/// (wide_field.h), the reference it is tested against, whose 3-D fill grows like n^(4/3).
/// Multigrid factors all the same where that is as fast: 2-D grids below 128^2 cells, and 2-D
/// fields whose layers pass 8 times the cells' work (mazes); PlanningFieldStats::solver says which
/// ran.
enum class WideSolver { Multigrid, Cholesky };

struct PlanningFieldStats {
  double seconds = 0.0;  ///< wall time of the whole field computation
  Index unknowns = 0;    ///< unknowns of the largest component system
  WideSolver solver = WideSolver::Multigrid;
  double nnz_l = 0.0;   ///< Cholesky: entries of the factors, summed over components
  int bands = 0;        ///< Cholesky: elimination bands (largest over components)
  Index layers = 0;     ///< multigrid: layers (largest over components)
  Index solves = 0;     ///< multigrid: solves, summed over components
  long iterations = 0;  ///< multigrid: outer iterations, summed over components
};

class PlanningField {
 public:
  PlanningField() = default;

  /// Solves the components `mix` needs (Dirichlet, Neumann, or both for Mixed) on `grid` (goals
  /// placed). Throws InputError when k is outside [0, 1].
  static PlanningField compute(const Grid& grid, BoundaryMix mix, double k,
                               PlanningFieldStats* stats = nullptr,
                               WideSolver solver = WideSolver::Multigrid);
  /// One component of compute(): the wide field u = 1 - phi of `grid` (goals placed) with every
  /// obstacle made `obstacle` (CellKind::DirichletObstacle or CellKind::NeumannObstacle), by the
  /// solver compute() would choose, its multigrid solves on `threads` threads (0: the solver's
  /// default). For callers that schedule components themselves (run_scenarios solves the
  /// components of several scenarios at once); from_values() and from_components() make the field.
  /// InputError for another obstacle kind.
  static WideField compute_component(const Grid& grid, CellKind obstacle, int threads,
                                     PlanningFieldStats* stats = nullptr,
                                     WideSolver solver = WideSolver::Multigrid);
  /// A field given per cell (u = 1 - phi), e.g. read from a file: one component. With
  /// `neumann_walls` obstacles mirror their free neighbours in the interpolation (no flux);
  /// otherwise they are held at u = 0 (phi = 1).
  static PlanningField from_values(const Grid& grid, std::vector<Wide> u, bool neumann_walls);
  /// A mixed field (eq. 9) from two fields given per cell, e.g. read from the chip after a
  /// Dirichlet and a Neumann settle (chip/field_source.h): the same components compute() builds.
  static PlanningField from_components(const Grid& grid, std::vector<Wide> u_dirichlet,
                                       std::vector<Wide> u_neumann, double k);
  /// The same components with another mixing weight (Mixed fields only; others return a copy).
  PlanningField with_k(double k) const;

  bool empty() const { return grid_ == nullptr; }
  const Grid& grid() const { return *grid_; }
  BoundaryMix mix() const { return mix_; }
  double k() const { return k_; }

  /// u = 1 - phi at a cell, combined by eq. (9) in wide arithmetic.
  Wide value(Index cell) const;
  PotentialKey key(Index cell) const;
  /// The multilinear interpolant of the potential at a point (continuous cell coordinates).
  PotentialKey interpolate(std::span<const double> p) const;
  /// The unit descent direction of phi (ascent of u) at `p`, written to `dir`.
  DirectionStatus direction(std::span<const double> p, std::span<double> dir) const;

  /// true when `a` is above `b` beyond the flatness tolerance (used by escapes).
  bool above(const PotentialKey& a, const PotentialKey& b) const;
  /// true when a step from `from` to `to` does not go up in phi: u does not decrease (exactly, for
  /// one component; for a mixed field, beyond flat_tol, and inside it the Dirichlet part decides).
  bool step_ok(const PotentialKey& from, const PotentialKey& to) const;

  /// log(1 - phi) per cell of the combined field (-inf where u = 0).
  std::vector<double> log_values() const;

  double flat_tol = 1e-10;      ///< relative spread under which a component is flat
  double critical_tol = 1e-11;  ///< relative gradient under which a point is critical

 private:
  struct Component {
    std::shared_ptr<const WideField> field;
    std::shared_ptr<const WideField> interp;  ///< field with the Neumann ghost values at obstacles
    bool neumann_walls = false;
    double weight = 1.0;
  };
  void add_component(std::shared_ptr<const WideField> f, bool neumann_walls, double weight);

  std::shared_ptr<const Grid> grid_;
  std::vector<Component> comps_;
  BoundaryMix mix_ = BoundaryMix::Dirichlet;
  double k_ = 1.0;
  int tie_comp_ = -1;  ///< the Dirichlet component of a mixed field (orders flat regions)
};

}  // namespace hfgrid
