// Reactive planning (Connolly & Grupen 1993, §4): an effector in a grid C-space (2-D, 3-D, or the
// 2-link arm's C-space with periodic axes) moving in a true world that holds obstacles its model
// does not know, driven by the controller of eq. (10) (react/admittance.h) while the model's
// harmonic field is corrected and relaxed concurrently (§4.3, Fig. 9).
//
// World and contact: the effector is a point p in continuous cell coordinates (cell centres at
// integers); it occupies cell round(p). It moves in steps of `step_cells`, one axis at a time, so
// no step cuts the corner of a cell. A move whose end lies in a true obstacle (or beyond a
// non-periodic edge) is refused: the effector stops at the face (p_a = c_a +- 0.499), the cell is
// sensed and injected into the model as a Dirichlet obstacle, and while the effector touches the
// face and the command presses into it, it feels the contact normal w = -dir e_a (out of the
// obstacle), summed over touched faces and normalised.
//
// Field update (ReactUpdate): the model field is u = 1 - phi on the model's free cells (Dirichlet
// walls, goal at u = 1), initially the converged CHOLMOD solution on the known map. After new
// cells are sensed the system is re-assembled and u carried over cell by cell (warm start); every
// control step then runs `iters_per_step` Jacobi sweeps (paper eq. 4) or multigrid V-cycles
// (`Solver`) on it, so the effector follows a field that is not yet converged.
//
// The wide-range problem: a double u underflows to 0 about 225 (w + 1) cells down a corridor of
// width w (docs/planner.md), and a Jacobi-relaxed u is also 0 wherever relaxation has not yet
// arrived. Directions are taken from the relaxing u where its multilinear stencil is nonzero and
// not flat; elsewhere from the planner's wide-exponent field of the known map (the last converged
// field, planning_field.h), which never underflows but does not know the sensed obstacles there.
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "hfgrid/core/grid.h"
#include "hfgrid/core/png_image.h"

namespace hfgrid {

enum class ReactUpdate {
  None,    ///< the field is never recomputed (Fig. 7): admittance alone feels around obstacles
  Jacobi,  ///< iters_per_step Jacobi sweeps per control step (§4.3, Fig. 9)
  Solver,  ///< iters_per_step warm-started multigrid V-cycles per control step
};
ReactUpdate parse_react_update(const std::string& text, const std::string& what = "--update");

enum class ReactController {
  Admittance,       ///< eq. (10): g + K_EQ (I - g g^T) w, speed normalised after contact clipping
  GradientDescent,  ///< q_dot = g only; moves into contacts are simply refused (the baseline)
};

struct ReactParams;

/// The field the controller follows. The default (ReactParams::field empty) is the model's
/// relaxing double field described above; `hfgrid react --backend chip` plugs in the emulated
/// chip's read-out field (chip/react_field.h). The simulator calls, per control step: relax() once,
/// then direction() and possibly cell_values(); remodel() after cells were sensed.
class ReactField {
 public:
  virtual ~ReactField() = default;
  /// The model gained obstacles (the sensed cells are already in `model`).
  virtual void remodel(const Grid& model) = 0;
  /// One control step's worth of relaxation; `p` is the effector's position (continuous cells).
  virtual void relax(const Grid& model, std::span<const double> p) = 0;
  /// Unit descent direction at p; `fallback` says it came from a secondary field (the wide field
  /// of the model where the primary one resolves none). False: no field gives a direction.
  virtual bool direction(const Grid& model, std::span<const double> p, std::span<double> dir,
                         bool& fallback) = 0;
  /// The secondary field's unit descent direction at p (the wide field of the model), which
  /// direction() falls back on; the simulator also asks for it when the primary field makes no
  /// progress (ReactParams::progress_steps). False: no direction there.
  virtual bool fallback_direction(const Grid& model, std::span<const double> p, std::span<double> dir) = 0;
  /// u = 1 - phi per cell of the model, as the field knows it now (tie-breaks, frames).
  virtual std::vector<double> cell_values(const Grid& model) = 0;
  /// u = 1 - phi of one cell (the progress watchdog asks every step); by default from cell_values().
  virtual double cell_value(const Grid& model, Index cell) {
    return cell_values(model)[static_cast<std::size_t>(cell)];
  }
  /// The values drawn in a frame; by default cell_values() (a chip reads its whole map here).
  virtual std::vector<double> frame_values(const Grid& model) { return cell_values(model); }
};
/// Makes the field of the initial model (known map, goal placed, obstacles Dirichlet).
using ReactFieldFactory =
    std::function<std::unique_ptr<ReactField>(const Grid& model, const ReactParams& params)>;

/// The default field: the model's double field relaxed by `params.update` (see the header comment).
std::unique_ptr<ReactField> make_digital_react_field(const Grid& model, const ReactParams& params);

struct ReactParams {
  ReactUpdate update = ReactUpdate::Jacobi;
  ReactController controller = ReactController::Admittance;
  int iters_per_step = 20;  ///< Jacobi sweeps or V-cycles per control step
  long max_steps = 20000;   ///< the step budget
  double step_cells = 0.5;  ///< effector step length, cells (0 < step <= 0.5)
  double eps_eq = 1e-3;     ///< eps_EQ of eq. (12)
  long stall_limit = 200;   ///< consecutive steps without displacement that end a run (stalled)
  /// Progress watchdog: after this many steps in which the effector's cell value u never rose
  /// above its best since the last model change, directions come from the fallback field until it
  /// does (0: 4 x the largest extent of the grid, the steps of a slide along any wall and back).
  long progress_steps = 0;
  long frame_every = 0;         ///< snapshot every this many steps (0: no frames)
  std::size_t max_frames = 64;  ///< snapshots kept (older ones are thinned out evenly)
  ReactFieldFactory field;      ///< empty: make_digital_react_field. With a field of its own only
                                ///< `update == None` matters: remodel() is then never called
};

enum class ReactStatus {
  Reached,          ///< the effector is in the goal cell
  BudgetExhausted,  ///< max_steps ran out
  Enclosed,         ///< the model (known + sensed obstacles) separates the effector from the goal
  Stalled,          ///< no displacement for stall_limit steps
};
std::string_view to_string(ReactStatus status);

/// One snapshot for pictures: the model grid and field, and the trail so far.
struct ReactFrame {
  long step = 0;
  Grid model;
  std::vector<double> u;  ///< u = 1 - phi per cell of the model (double)
  Polyline trail;         ///< (x, y) of the path so far
};

struct ReactResult {
  ReactStatus status = ReactStatus::BudgetExhausted;
  bool reached = false;
  std::string reason;
  long steps = 0;
  long contacts = 0;             ///< steps with at least one contact (felt or refused move)
  long sensed_cells = 0;         ///< true obstacle cells injected into the model
  long worst_stall_steps = 0;    ///< longest run of steps without displacement
  long worst_contact_run = 0;    ///< longest run of consecutive steps in contact
  long fallback_directions = 0;  ///< steps whose direction came from the wide field
  long watchdog_steps = 0;   ///< of those, steps the progress watchdog forced (ReactParams::progress_steps)
  double path_length = 0.0;  ///< cells
  std::vector<std::vector<double>> path;  ///< every position, incl. the axis-by-axis corners
  bool entered_obstacle = false;          ///< set if the effector ever stood in a true obstacle
  double wall_s = 0.0;
  std::vector<ReactFrame> frames;
  Grid final_model;                 ///< known map + sensed obstacles at the end (goal placed)
  std::vector<double> final_field;  ///< the field's cell values at the end (frame_values)
};

/// Runs one reactive episode. `truth` and `known` must have the same shape (extents and
/// periodicity); every obstacle of `known` must be an obstacle of `truth` (the model may only
/// lack obstacles); start and goal must be free in both. Violations are InputError naming the
/// `truth_name` / `known_name` files.
ReactResult simulate_react(const Grid& truth, const Grid& known, const Coord& start, const Coord& goal,
                           const ReactParams& params, const std::string& truth_name = "true map",
                           const std::string& known_name = "known map");

/// Breadth-first search over the 2n neighbours (periodic axes wrapped): does `grid` connect the
/// two cells through unblocked cells?
bool grid_connected(const Grid& grid, Index from, Index to);

}  // namespace hfgrid
