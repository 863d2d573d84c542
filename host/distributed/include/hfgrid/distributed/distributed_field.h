// The distributed counterpart of hfgrid::compute_field (field.h): the harmonic field of a grid
// (goals placed) for a boundary mix phi = k phi_D + (1 - k) phi_N (Connolly & Grupen 1993,
// eq. (9)), solved by hypre across the ranks of a communicator. Every rank holds the grid (each
// loads and validates the map, see load_grid_everywhere); each rank builds and solves only its
// block's rows and ends with u = 1 - phi on its own box.
#pragma once

#include <mpi.h>
#include <functional>
#include <vector>

#include "hfgrid/core/field.h"
#include "hfgrid/distributed/block_partition.h"
#include "hfgrid/distributed/hypre_solver.h"

namespace hfgrid::distributed {

struct DistributedOptions {
  /// Memory a rank may use, bytes; 0: the node's MemAvailable (/proc/meminfo) shared by the ranks
  /// on the node. A block whose estimated need exceeds it stops every rank with an InputError.
  double memory_per_rank_bytes = 0.0;
};

/// What one rank did (gathered on rank 0 for the report).
struct RankReport {
  int rank = 0;
  Index cells = 0;       ///< own cells
  Index unknowns = 0;    ///< own unknowns (summed over the solves of a mixed field)
  PhaseTimes times;      ///< summed over the solves
  double write_s = 0.0;  ///< field output, seconds (set by the caller)
};

struct DistributedFieldResult {
  BlockPartition partition;
  std::vector<double> u;     ///< u = 1 - phi on this rank's box, box order
  SolveReport report;        ///< combined as in compute_field: iterations summed, worst residual
  Index free_cells = 0;      ///< cells of kind Free (global)
  Index unknowns = 0;        ///< global unknowns (of the last solve)
  Index floating_cells = 0;  ///< free cells that carry no flow (global, of the last solve)
  RankReport rank_report;
  double estimated_bytes = 0.0;  ///< this rank's memory estimate (see check_memory)
};

/// Collective: runs `load` on every rank (load the map, place the goals), agrees on its failure,
/// and checks that every rank got the same grid (else an InputError naming the ranks that differ).
Grid load_grid_everywhere(MPI_Comm comm, const std::function<Grid()>& load);

/// Estimated peak bytes of one rank for `cells` own cells in a `dims`-D grid (block, labels,
/// numbering, hypre matrix, hierarchy and Krylov vectors; docs/scale-out.md gives the figures).
double estimate_rank_bytes(Index cells, int dims, HypreMethod method);

/// Collective: the field of `grid` (identical on every rank).
DistributedFieldResult compute_field(MPI_Comm comm, const Grid& grid, BoundaryMix mix, double k,
                                     HypreMethod method, const SolverParams& params = {},
                                     const DistributedOptions& options = {});

/// Collective: every rank's report, on rank 0 (empty elsewhere).
std::vector<RankReport> gather_rank_reports(MPI_Comm comm, const RankReport& mine);

}  // namespace hfgrid::distributed
