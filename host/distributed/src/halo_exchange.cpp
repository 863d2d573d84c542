#include "hfgrid/distributed/halo_exchange.h"

#include <cstdint>

#include "hfgrid/distributed/mpi_session.h"

namespace hfgrid::distributed {

namespace {

// The padded index, in the block of `box`, of global cell `g` (which lies in `box`).
Index padded_index_in(const Box& box, std::span<const Index> g) {
  Index p = 0, stride = 1;
  for (int a = 0; a < box.dims(); ++a) {
    const auto ua = static_cast<std::size_t>(a);
    p += (g[ua] - box.lo[ua] + 1) * stride;
    stride *= box.extent(a) + 2;
  }
  return p;
}

std::vector<int> displacements(const std::vector<int>& counts) {
  std::vector<int> d(counts.size(), 0);
  for (std::size_t i = 1; i < counts.size(); ++i) d[i] = d[i - 1] + counts[i - 1];
  return d;
}

}  // namespace

HaloExchange::HaloExchange(MPI_Comm comm, const LocalBlock& block) : comm_(comm) {
  const int size = comm_size(comm), me = block.rank();
  const auto& part = block.partition();
  // Group the ghosts by owner; ask each owner for its padded indices of them.
  std::vector<std::vector<Index>> ghosts(static_cast<std::size_t>(size)),
      asks(static_cast<std::size_t>(size));
  std::vector<Box> boxes(static_cast<std::size_t>(size));
  std::vector<char> have_box(static_cast<std::size_t>(size), 0);
  for (std::size_t h = 0; h < block.halo_cells().size(); ++h) {
    const Coord& g = block.halo_coords()[h];
    const int owner = part.owner(g);
    const auto uo = static_cast<std::size_t>(owner);
    if (!have_box[uo]) {
      boxes[uo] = part.box(owner);
      have_box[uo] = 1;
    }
    if (owner == me) {
      self_.emplace_back(block.halo_cells()[h], padded_index_in(boxes[uo], g));
      continue;
    }
    ghosts[uo].push_back(block.halo_cells()[h]);
    asks[uo].push_back(padded_index_in(boxes[uo], g));
  }
  recv_counts_.resize(static_cast<std::size_t>(size));
  std::vector<std::int64_t> ask_flat;
  for (int r = 0; r < size; ++r) {
    const auto ur = static_cast<std::size_t>(r);
    recv_counts_[ur] = static_cast<int>(asks[ur].size());
    ask_flat.insert(ask_flat.end(), asks[ur].begin(), asks[ur].end());
    recv_cells_.insert(recv_cells_.end(), ghosts[ur].begin(), ghosts[ur].end());
  }
  recv_displs_ = displacements(recv_counts_);
  send_counts_.resize(static_cast<std::size_t>(size));
  MPI_Alltoall(recv_counts_.data(), 1, MPI_INT, send_counts_.data(), 1, MPI_INT, comm);
  send_displs_ = displacements(send_counts_);
  const int total = size > 0 ? send_displs_.back() + send_counts_.back() : 0;
  std::vector<std::int64_t> asked(static_cast<std::size_t>(total));
  MPI_Alltoallv(ask_flat.data(), recv_counts_.data(), recv_displs_.data(), MPI_INT64_T, asked.data(),
                send_counts_.data(), send_displs_.data(), MPI_INT64_T, comm);
  send_cells_.assign(asked.begin(), asked.end());
}

template <class T>
void HaloExchange::exchange_impl(std::vector<T>& padded, MPI_Datatype type) const {
  std::vector<T> out(send_cells_.size()), in(recv_cells_.size());
  for (std::size_t i = 0; i < send_cells_.size(); ++i)
    out[i] = padded[static_cast<std::size_t>(send_cells_[i])];
  MPI_Alltoallv(out.data(), send_counts_.data(), send_displs_.data(), type, in.data(), recv_counts_.data(),
                recv_displs_.data(), type, comm_);
  for (std::size_t i = 0; i < recv_cells_.size(); ++i)
    padded[static_cast<std::size_t>(recv_cells_[i])] = in[i];
  for (const auto& [ghost, own] : self_)
    padded[static_cast<std::size_t>(ghost)] = padded[static_cast<std::size_t>(own)];
}

void HaloExchange::exchange(std::vector<std::int64_t>& padded) const { exchange_impl(padded, MPI_INT64_T); }
void HaloExchange::exchange(std::vector<double>& padded) const { exchange_impl(padded, MPI_DOUBLE); }

}  // namespace hfgrid::distributed
