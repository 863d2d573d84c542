#include "hfgrid/distributed/mpi_session.h"

namespace hfgrid::distributed {

MpiSession::MpiSession() {
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (!initialised) {
    MPI_Init(nullptr, nullptr);
    owns_ = true;
  }
}

MpiSession::~MpiSession() {
  int finalised = 0;
  MPI_Finalized(&finalised);
  if (owns_ && !finalised) MPI_Finalize();
}

int MpiSession::rank() const { return comm_rank(MPI_COMM_WORLD); }
int MpiSession::size() const { return comm_size(MPI_COMM_WORLD); }

int comm_rank(MPI_Comm comm) {
  int r = 0;
  MPI_Comm_rank(comm, &r);
  return r;
}

int comm_size(MPI_Comm comm) {
  int s = 1;
  MPI_Comm_size(comm, &s);
  return s;
}

int ranks_on_node(MPI_Comm comm) {
  MPI_Comm node;
  MPI_Comm_split_type(comm, MPI_COMM_TYPE_SHARED, comm_rank(comm), MPI_INFO_NULL, &node);
  const int n = comm_size(node);
  MPI_Comm_free(&node);
  return n;
}

double wall_seconds() { return MPI_Wtime(); }

}  // namespace hfgrid::distributed
