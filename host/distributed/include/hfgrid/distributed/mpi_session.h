// MPI for hfgrid's distributed solves: a move-only session that initialises MPI when it is not
// yet initialised and finalises it when it did the initialising, and the rank queries.
#pragma once

#include <mpi.h>

namespace hfgrid::distributed {

class MpiSession {
 public:
  /// MPI_Init unless MPI is already initialised (e.g. by a test harness).
  MpiSession();
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  MPI_Comm comm() const { return MPI_COMM_WORLD; }
  int rank() const;
  int size() const;

 private:
  bool owns_ = false;
};

int comm_rank(MPI_Comm comm);
int comm_size(MPI_Comm comm);
/// Ranks of `comm` that share this rank's node (MPI_COMM_TYPE_SHARED).
int ranks_on_node(MPI_Comm comm);
/// Wall-clock time, seconds (MPI_Wtime).
double wall_seconds();

}  // namespace hfgrid::distributed
