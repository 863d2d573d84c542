// One rank's rows of the free-cell Laplace system A u = b of laplace_system.h (u = 1 - phi;
// Connolly & Grupen 1993, eq. (3), h = 1, 2n-point stencil), built from the rank's block alone.
//
// Which free cells are unknowns is decided exactly as in hfgrid::assemble_laplace: a free cell is
// an unknown when its connected component (through free-free links, periodic axes wrapping)
// holds a free cell with a clamped neighbour (Dirichlet obstacle, source, goal) or the ghost
// ring; the other free cells carry no flow (phi = 1, paper §3.2). In parallel:
//  1. each rank labels the components of its own free cells (links inside its box);
//  2. a component is "flowing" when one of its cells touches a clamped cell or the ring;
//  3. the labels (global: rank offset + local label) cross the block faces by a halo exchange;
//     every free-free link across a face (or across a periodic wrap) is an edge between labels;
//  4. the edges and the flowing labels among their ends are gathered on every rank, which joins
//     them by union-find: a label is flowing when any label of its joined set is.
// Only components that touch a block face travel (step 4), so the traffic grows with the block
// faces, not the cells. Unknowns are numbered rank by rank (rank r's rows are contiguous, as
// hypre's IJ interface needs), in box order inside a rank.
#pragma once

#include <mpi.h>
#include <cstdint>
#include <vector>

#include "hfgrid/distributed/halo_exchange.h"
#include "hfgrid/distributed/local_block.h"

namespace hfgrid::distributed {

struct DistributedSystem {
  /// Global unknown id per padded cell (own and ghost), -1 where the cell is not an unknown.
  std::vector<std::int64_t> unknown_id;
  /// Padded cell of each local unknown, ascending in box order.
  std::vector<Index> cell_of_unknown;
  Index first_unknown = 0;  ///< global id of this rank's first unknown
  Index global_unknowns = 0;
  Index local_floating = 0;  ///< own free cells whose component carries no flow
  Index global_floating = 0;

  Index local_unknowns() const { return static_cast<Index>(cell_of_unknown.size()); }
};

/// Collective: the unknowns of the block and their global numbering.
DistributedSystem build_distributed_system(MPI_Comm comm, const LocalBlock& block, const HaloExchange& halo);

/// One row of A u = b: the diagonal, the off-diagonal columns (global unknown ids, merged when a
/// short periodic axis links a cell twice to the same neighbour) and the right-hand side.
struct SystemRow {
  double diag = 0.0;
  double rhs = 0.0;
  std::vector<std::int64_t> cols;
  std::vector<double> vals;
};

/// The row of the unknown at padded cell `cell` (see laplace_system.h for the coefficients).
void system_row(const LocalBlock& block, const DistributedSystem& sys, Index cell, SystemRow& row);

}  // namespace hfgrid::distributed
