// The ghost-layer exchange of a block decomposition: fills the face ghost cells of a padded-box
// array with the values their owners hold. The pattern (who needs which cell from whom) is built
// once; each exchange is one MPI_Alltoallv of the values.
#pragma once

#include <mpi.h>
#include <cstdint>
#include <vector>

#include "hfgrid/distributed/local_block.h"

namespace hfgrid::distributed {

class HaloExchange {
 public:
  /// Collective over `comm` (one rank per block of `block.partition()`).
  HaloExchange(MPI_Comm comm, const LocalBlock& block);

  /// Collective: sets every ghost entry of `padded` (one value per padded cell) to the value the
  /// owner of that cell holds at its own entry. Ghosts that wrap onto this rank's own cells (a
  /// periodic axis not split) are copied locally.
  void exchange(std::vector<std::int64_t>& padded) const;
  void exchange(std::vector<double>& padded) const;

 private:
  template <class T>
  void exchange_impl(std::vector<T>& padded, MPI_Datatype type) const;

  MPI_Comm comm_;
  std::vector<int> send_counts_, send_displs_, recv_counts_, recv_displs_;
  std::vector<Index> send_cells_;              ///< own padded cells to send, grouped by destination rank
  std::vector<Index> recv_cells_;              ///< ghost padded cells to fill, grouped by source rank
  std::vector<std::pair<Index, Index>> self_;  ///< (ghost, own) padded cells: local wrap copies
};

}  // namespace hfgrid::distributed
