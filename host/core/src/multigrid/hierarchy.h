// The core multigrid's hierarchy and its preconditioner (private to hfgrid::core). See
// hfgrid/core/multigrid_solver.h for the method and its sources.
//   fine_level.cpp  the fine level from the stencil, off the matrix or off a grid's cells, its clamp
//                   term, the unit form
//   hierarchy.cpp   the coarsening by 2^n boxes (Galerkin stencils) and the coarsest factorisation
//   cycle.cpp       the cycle and the K-cycle (smoother, residual and restriction, prolongation)
//
// The lines, the smoother, the Galerkin aggregation, the prolongation and the coarsest Cholesky
// are shared with the emulator's W-cycle preconditioner through hfgrid/core/multigrid_parts.h.
// What stays here is what the emulator cannot use, and why:
//  - Level holds the stencil of one assembled matrix with its diagonal fixed when it is built;
//    the emulator's operator is CVODE's Newton matrix m I + alpha G with per-node capacitance terms
//    m and a new alpha at every setup, so it keeps G's links and re-forms only the diagonals;
//  - the fine level's unit form (UnitStencil) and the double-precision outer operator
//    (DoubleView) serve the outer FCG on an assembled Laplacian to 1e-10; the emulator's links are
//    conductances and its Krylov tolerance a few digits (single precision throughout);
//  - the K-cycle is not a fixed linear operator (its Krylov coefficients depend on the residual):
//    it needs this flexible outer CG, while the emulator's PCG needs its fixed, symmetric W-cycle;
//  - the split-box stop with a sparse coarsest factorisation suits a cycle that visits the
//    coarsest level once; the W-cycle visits it 2^(levels-1) times and coarsens to 64 cells;
//  - the residual is fused into the restriction (the emulator also needs it alone, on the coarse
//    levels of its second W iteration);
//  - no mask of floating components: assemble_laplace (and build_fine from a grid, with the same
//    detail::Flow) makes unknowns only of the free cells connected to a clamped cell or the ring,
//    while the emulator's network keeps every node a state, floating ones included
//    (grid_preconditioner.h).
#pragma once

#include <cstdint>
#include <vector>

#include "../grid_faces.h"
#include "hfgrid/core/laplace_system.h"
#include "hfgrid/core/multigrid_parts.h"
#include "hfgrid/core/multigrid_solver.h"
#include "level.h"

namespace hfgrid::multigrid {

/// The hierarchy and the preconditioner M ~ A^{-1} (one multigrid cycle from a zero guess).
class Hierarchy {
 public:
  Hierarchy(const MultigridParams& params, int threads) : p_(params), threads_(threads) {}

  /// Builds every level from the assembled system. Throws InputError if it is not a grid stencil.
  void build(const LaplaceSystem& system);
  /// The fine level straight from a grid's cells: the system assemble_laplace(grid) would give
  /// (the unknowns: the free cells that `flow` marks), in the unit form, with its right-hand side
  /// on the grid's cells written to `b` (grid.size() values, 0 off the unknowns). build_coarse()
  /// completes the hierarchy.
  struct GridRhs {
    double bb = 0.0;     ///< b.b
    Index unknowns = 0;  ///< the free cells that flow
  };
  GridRhs build_fine(const Grid& grid, const detail::Flow& flow, double* b);
  /// The coarse levels below the fine level and the coarsest factorisation.
  void build_coarse();

  int levels() const { return static_cast<int>(nlevels_); }
  void set_threads(int threads) { threads_ = threads; }
  /// The fine level; the reference holds while build_coarse() adds levels (init_fine reserves
  /// kMaxLevels of them).
  Level& fine() { return levels_[0]; }
  /// The outer operator in double precision weights when single precision is not exact.
  bool fine_weights_exact() const { return fine_exact_; }
  const DoubleStencil& fine_double() const { return fine_double_; }

  /// x = M b on level l (x, b: level-l vectors; x is overwritten).
  void cycle(int l, const float* b, float* x);

 private:
  // fine_level.cpp
  void init_fine(const GridShape& shape);
  void build_fine(const LaplaceSystem& sys);
  template <class Active, class Degree>
  void fine_unit(Active active, Degree degree, int faces);
  template <class T>
  unsigned fill_fine(const LaplaceSystem& sys, Level& lv, T* d, const std::array<T*, kMaxDims>& w);
  void fine_clamp(const LaplaceSystem& sys);
  void make_unit(Level& lv, int faces);
  // hierarchy.cpp
  void coarsen(Level& f, const std::vector<double>& fclamp, Level& c, std::vector<double>& cclamp);
  void finish_level(Level& lv);
  void build_coarsest(const Level& lv);
  double split_box_fraction(const Level& f) const;
  // cycle.cpp
  void kcycle(int l);
  bool par(const Level& lv) const { return lv.cells >= kParallelCells; }

  static constexpr std::size_t kMaxLevels = 64;  // 2^n boxes: at most log2(2^34 cells) + 1 levels

  MultigridParams p_;
  int threads_;
  // Levels [0, nlevels_) are in use; the vector keeps the buffers of every level it ever held, so
  // a solver object reused for the next solve allocates (and page-faults) nothing new.
  std::vector<Level> levels_;
  std::size_t nlevels_ = 0;
  std::vector<double> clamp_, cclamp_;
  std::vector<std::uint8_t> act_;
  DoubleStencil fine_double_;
  bool fine_exact_ = true;
  /// The fine level is unit and has a no-flux (Neumann) face: an active cell whose diagonal
  /// counts fewer than the grid's 2n faces (a face is a link, the ring, a goal or a clamp;
  /// laplace_system.h). Found by build_fine_stencil or make_unit as they read the diagonals.
  bool noflux_ = false;
  CoarsestSolve coarse_;  ///< the coarsest level: Cholesky on its active cells
};

}  // namespace hfgrid::multigrid
