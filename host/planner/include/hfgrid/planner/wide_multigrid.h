// The harmonic field u = 1 - phi of one boundary condition over any range of values, by
// multigrid solves in double on level sets of u ("layers"), each rescaled by the exponent of its
// boundary values; no factorisation (compare wide_cholesky.h, whose 3-D fill grows like n^(4/3)).
// Cost: a multigrid solve per layer over the pending cells near the layer's frontier, and a layer
// covers about log10(1 / accept) decades of u, so a field spanning D decades takes about D / 6
// layers. Open regions decay slowly and need few (street maps at 256^2: work of 3.4 to 12.4
// solves of the whole grid); a corridor loses decades per cell and needs a layer every few dozen
// cells (a maze: see max_work).
//
// Layer 0 solves A u = b (laplace_system.h) on every unknown; a cell whose value is at least
// `accept` (relative to the largest boundary value of its solve, 1 at a goal) keeps it: there the
// solve's absolute error, about tol times the data, is a small relative one. The other cells form
// the next layer: its cells within a window of the frontier (breadth-first, 16 steps more than
// three times the depth the last layer accepted; deeper where the cut is not negligible), each
// connected part of them solved alone in its bounding box, with the values of its accepted
// neighbours as Dirichlet data, scaled by 2^-E for E the largest exponent among them (wide.h),
// and so on until every cell is accepted. The restriction is exact: a part of a
// layer meets the rest of the grid only through faces to accepted cells, whose values u_j enter
// its equations as b_i += u_j. A cell next to the largest datum d of its part holds at least
// d / 2n (a harmonic value is the mean of its 2n neighbours), so every layer accepts cells and the
// sequence ends. Errors do not grow from layer to layer: the error of a layer is harmonic inside
// it, so by the maximum principle its relative size is at most that on the layer's boundary plus
// the layer's own solve error (docs/planner.md, "The wide field by layered multigrid").
#pragma once

#include <vector>

#include "hfgrid/core/grid.h"
#include "hfgrid/planner/wide_field.h"

namespace hfgrid {

struct WideMultigridParams {
  double tol = 1e-13;    ///< relative residual of each layer's solve
  double accept = 1e-6;  ///< a cell is accepted at u >= accept * (its solve's largest datum)
  /// More layers than this is an error; 0: no limit (every layer accepts a cell of each part it
  /// solves, so the layers end within the unknowns' count).
  Index max_layers = 0;
  int threads = 0;  ///< multigrid threads (0: its default)
  /// Give up (WideMultigridStats::abandoned, an empty field) once the work, the bounding-box
  /// cells solved plus kSolveCost per solve, exceeds this many times the unknowns before the field
  /// is complete, unless the work per accepted cell so far says the field will be done within
  /// twice this (a field nearly done is finished); past twice this, always. 0: never. Long
  /// corridors (a maze) take a layer per few dozen cells of corridor: their rate is far above the
  /// limit, and they stop at it.
  double max_work = 0.0;
};

/// The fixed cost of one multigrid solve (set-up, a few vectors), in cells of work.
inline constexpr double kSolveCost = 512.0;

struct WideMultigridStats {
  Index unknowns = 0;
  Index layers = 0;        ///< layers solved
  Index solves = 0;        ///< multigrid solves (connected parts of the layers)
  long iterations = 0;     ///< outer iterations summed over the solves
  Index cells_solved = 0;  ///< bounding-box cells summed over the solves (the work)
  /// cut windows that held at least half of the pending cells and were widened to all of them
  /// (docs/planner.md, "The window")
  Index widened = 0;
  double worst_residual = 0.0;  ///< the largest final relative residual of a solve
  bool abandoned = false;       ///< the work exceeded WideMultigridParams::max_work
  double seconds = 0.0;
};

/// Solves the Laplace problem of `grid` (goals placed, obstacles of their own kinds) to the same
/// field solve_wide() computes (wide_field.h). Returns an empty field (`u` empty) when it gives up
/// (see max_work). Throws Error when a layer's solve fails.
WideField solve_wide_multigrid(const Grid& grid, WideMultigridStats* stats = nullptr,
                               const WideMultigridParams& params = {});

}  // namespace hfgrid
