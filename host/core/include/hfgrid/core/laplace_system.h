// The discrete Laplace system on the free cells of a grid (Connolly & Grupen 1993, eq. (3)
// with h = 1 and the 2n-point stencil).
//
// hfgrid solves for u = 1 - phi rather than phi. With phi = 1 on obstacles, sources and the
// ghost ring and phi = 0 on goals, eq. (3) for a free cell i reads
//     sum_{j in N(i), j not Neumann} (u_i - u_j) = 0,
// with u_j = 0 on cells held at 1 and u_j = 1 on goals. So A u = b, where A is the free-cell
// graph Laplacian plus, on its diagonal, one for every clamped (or ring) neighbour, and b_i is
// the number of goal neighbours of i. A is a symmetric M-matrix, b >= 0 and u >= 0: every
// solver works in the well-scaled variable u, which carries the field's variation near phi = 1.
//
// Free cells of a component that touches no clamped cell and no ring carry no flow: their
// potential is the constant 1 (paper §3.2). They are not unknowns (u = 0 there).
#pragma once

#include <Eigen/Sparse>
#include <cstdint>
#include <vector>

#include "hfgrid/core/grid.h"

namespace hfgrid {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;  // symmetric

struct LaplaceSystem {
  GridShape shape;
  /// Unknown -> cell index, ascending (unknowns are numbered in cell order).
  std::vector<Index> cell_of_unknown;
  /// Cell -> unknown, or -1 for a cell that is not an unknown.
  std::vector<Index> unknown_of_cell;
  /// The system matrix on the unknowns (symmetric, both triangles stored). Empty (0 x 0) in a
  /// system assembled in LaplaceForm::Stencil: the stencil below defines it.
  SparseMatrix a;
  /// a_ii of each unknown: its faces that are not Neumann (to free, clamped, goal or ring cells).
  /// With unknown_of_cell this is the whole stencil: a_ij = -1 for every pair of neighbouring
  /// unknowns (twice for the two faces of an extent-2 periodic axis), 0 otherwise.
  std::vector<std::uint8_t> diagonal;
  /// Right-hand side: the number of goal neighbours of each unknown.
  Eigen::VectorXd b;
  /// Free cells that are not unknowns because their component carries no flow (phi = 1).
  Index floating_cells = 0;

  Index unknowns() const { return static_cast<Index>(cell_of_unknown.size()); }
  /// True when `a` holds the matrix (always so for a system without unknowns).
  bool has_matrix() const { return a.rows() == unknowns() && a.cols() == unknowns(); }
};

/// What assemble_laplace builds: the matrix as well as the stencil (for the direct and the
/// relaxation solvers, and every caller that reads `a`), or the stencil only (for the matrix-free
/// multigrid, which reads the grid's links off `unknown_of_cell` and `diagonal`).
enum class LaplaceForm { Matrix, Stencil };

/// Assembles the system for `grid` as it stands (its obstacles keep their own kinds). The matrix
/// is written directly in compressed column form, each column in ascending row order.
LaplaceSystem assemble_laplace(const Grid& grid, LaplaceForm form = LaplaceForm::Matrix);

/// The matrix of a system's stencil (what LaplaceForm::Matrix stores in `a`).
SparseMatrix stencil_matrix(const LaplaceSystem& system);

/// Scatters the unknowns' values into a field over all cells: u on unknowns, 1 on goals and 0
/// everywhere else (obstacles, sources and floating free cells are at phi = 1).
std::vector<double> scatter_field(const Grid& grid, const LaplaceSystem& system, const Eigen::VectorXd& u);

/// The relative residual ||b - A u||_2 / ||b||_2 (0 when b = 0 and u = 0), with `a` or, in a
/// system without a matrix, the stencil.
double relative_residual(const LaplaceSystem& system, const Eigen::VectorXd& u);

}  // namespace hfgrid
