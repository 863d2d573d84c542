// Streamlines of the harmonic potential (Connolly & Grupen 1993, §3.1): from a start point,
// follow the unit descent direction of the multilinearly interpolated potential with an
// adaptive Runge-Kutta integrator until the path is inside a goal cell.
//
//  - Integrator: Bogacki-Shampine 3(2) (Bogacki & Shampine, Appl. Math. Lett. 2 (1989) 321-325)
//    on dp/ds = d(p), s the arc length in cells, with the usual step control
//    h <- h min(5, max(0.2, 0.9 (tol / err)^(1/3))) (Hairer, Norsett & Wanner, "Solving ODEs I",
//    §II.4).
//  - A path never enters a blocked cell, not even between its points: every step's segment is
//    checked exactly against the cells it crosses (check_segment); a step that would enter one
//    is shortened, and at a wall the direction slides along it (its components into the wall
//    removed).
//  - Critical points (saddles), plateaus (a flat potential, e.g. a Neumann dead end) and steps
//    that cannot continue are escaped by the paper's neighbourhood search (§3): a breadth-first
//    search over the free cells around the point, bounded by the plateau it explores, for the
//    nearest cell whose potential lies strictly below the point's (ascent of u); the path goes
//    there through cell centres and the streamline resumes. Each search counts as one escape.
//    Since every escape lands strictly lower in phi and a streamline only descends, a path
//    cannot cycle.
//  - Periodic axes wrap: path points are kept in [-0.5, extent - 0.5).
#pragma once

#include <functional>
#include <span>
#include <string>
#include <vector>

#include "hfgrid/planner/planning_field.h"

namespace hfgrid {

/// Parameters of the streamline integrator (lengths in cells).
struct StreamlineParams {
  double tol_cells = 1e-3;        ///< local error per step
  double h_init_cells = 0.25;     ///< first step
  double h_min_cells = 1e-3;      ///< below this a blocked step slides or escapes
  double h_max_cells = 1.0;       ///< longest step
  Index max_steps = 0;            ///< 0: 50 per grid cell + 100000
  Index max_escapes = 0;          ///< 0: one per grid cell
  Index escape_search_cells = 0;  ///< cells one escape may visit; 0: the whole grid
};

/// One traced path. `points` holds dims() coordinates per point (continuous cell coordinates,
/// cell centres at integers): the first point is the start, the last one inside the goal cell
/// when `reached`.
struct Streamline {
  bool reached = false;
  std::string reason;
  Index escapes = 0;
  Index steps = 0;
  double length_cells = 0.0;
  int dims = 0;
  std::vector<double> points;

  Index size() const { return dims == 0 ? 0 : static_cast<Index>(points.size()) / dims; }
  std::span<const double> point(Index i) const {
    return {points.data() + i * dims, static_cast<std::size_t>(dims)};
  }
};

/// What a straight segment between two points crosses.
struct SegmentCheck {
  bool blocked = false;  ///< enters the open interior of a blocked cell or the ghost ring
  bool goal = false;     ///< enters a goal cell before any blocked cell
  double goal_t = 0.0;   ///< a parameter in [0, 1] strictly inside the first goal cell it enters
};

/// Exact test of the segment p0 -> p1 (at most a few cells long) against the cells it crosses,
/// blocked cells grown by 1e-9 cells (grazing one, or passing the point where two blocked cells
/// meet diagonally, counts as entering); on periodic axes coordinates wrap.
SegmentCheck check_segment(const Grid& grid, std::span<const double> p0, std::span<const double> p1);

class StreamlineTracer {
 public:
  explicit StreamlineTracer(const PlanningField& field, StreamlineParams params = {});

  /// Traces from `start` (inside a free or goal cell). `stop`, when given, is called at every
  /// new point and ends the trace as reached when it returns true (used by the validity memo).
  Streamline trace(std::span<const double> start,
                   const std::function<bool(std::span<const double>)>& stop = {}) const;

  const StreamlineParams& params() const { return params_; }

 private:
  bool escape(std::vector<double>& p, Streamline& out) const;

  const PlanningField& field_;
  StreamlineParams params_;
};

/// Turning angle at every interior point of a path (radians, 0 = straight on), skipping points
/// closer than `min_seg_cells` to the previous one.
std::vector<double> turning_angles(const Streamline& path, const GridShape& shape,
                                   double min_seg_cells = 1e-6);

/// The step from a to b, wrapped to the nearest image on periodic axes.
void wrapped_delta(const GridShape& shape, std::span<const double> a, std::span<const double> b,
                   std::span<double> d);

}  // namespace hfgrid
