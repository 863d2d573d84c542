#include "hfgrid/distributed/distributed_system.h"

#include <algorithm>
#include <unordered_map>

#include "hfgrid/core/error.h"
#include "hfgrid/core/grid_algorithms.h"
#include "hfgrid/distributed/mpi_session.h"

namespace hfgrid::distributed {

namespace {

bool is_free(std::uint8_t code) { return code == cell_kind_code(CellKind::Free); }

// A code that holds phi = 1 or 0 next to a free cell, or is the ring: a flow seed (paper §3.2).
bool is_seed(std::uint8_t code) {
  if (code == kRingCode) return true;
  if (code >= kCellKindCount) return false;
  return is_clamped(static_cast<CellKind>(code));
}

// Union-find over global labels (path halving).
class LabelSets {
 public:
  std::int64_t find(std::int64_t x) {
    auto it = parent_.try_emplace(x, x).first;
    while (it->second != x) {
      auto up = parent_.find(it->second);
      it->second = up->second;  // halve the path
      x = it->second;
      it = parent_.find(x);
    }
    return x;
  }
  void join(std::int64_t a, std::int64_t b) {
    a = find(a);
    b = find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }

 private:
  std::unordered_map<std::int64_t, std::int64_t> parent_;
};

template <class T>
std::vector<T> allgatherv(MPI_Comm comm, const std::vector<T>& mine, MPI_Datatype type) {
  const int size = comm_size(comm);
  int count = static_cast<int>(mine.size());
  std::vector<int> counts(static_cast<std::size_t>(size)), displs(static_cast<std::size_t>(size), 0);
  MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, comm);
  for (std::size_t i = 1; i < counts.size(); ++i) displs[i] = displs[i - 1] + counts[i - 1];
  std::vector<T> all(static_cast<std::size_t>(displs.back() + counts.back()));
  MPI_Allgatherv(mine.data(), count, type, all.data(), counts.data(), displs.data(), type, comm);
  return all;
}

}  // namespace

DistributedSystem build_distributed_system(MPI_Comm comm, const LocalBlock& block, const HaloExchange& halo) {
  const int dims = block.shape().dims();
  const auto& own = block.own_cells();
  std::vector<char> own_free(static_cast<std::size_t>(block.padded_size()), 0);
  for (Index p : own)
    if (is_free(block.code(p))) own_free[static_cast<std::size_t>(p)] = 1;

  // 1. Components of the own free cells through links inside the box.
  const ComponentLabels local = label_components(
      block.padded_shape(), [&own_free](Index p) { return own_free[static_cast<std::size_t>(p)] != 0; });
  std::int64_t components = local.count();

  // 2. Their flow seeds.
  std::vector<char> flowing(static_cast<std::size_t>(components), 0);
  for (Index p : own) {
    if (local.of(p) < 0) continue;
    for (int a = 0; a < dims; ++a)
      for (int d = -1; d <= 1; d += 2)
        if (is_seed(block.code(p + d * block.padded_stride(a))))
          flowing[static_cast<std::size_t>(local.of(p))] = 1;
  }

  // 3. Global labels, and the free-free links that leave the box (to another rank or, across a
  //    periodic wrap, back to this one).
  std::int64_t label_offset = 0;
  MPI_Exscan(&components, &label_offset, 1, MPI_INT64_T, MPI_SUM, comm);
  if (comm_rank(comm) == 0) label_offset = 0;  // MPI_Exscan leaves rank 0's result undefined
  std::vector<std::int64_t> global(static_cast<std::size_t>(block.padded_size()), -1);
  for (Index p : own)
    if (local.of(p) >= 0) global[static_cast<std::size_t>(p)] = label_offset + local.of(p);
  halo.exchange(global);
  std::vector<std::pair<std::int64_t, std::int64_t>> links;
  for (Index p : own) {
    const std::int64_t mine = global[static_cast<std::size_t>(p)];
    if (mine < 0) continue;
    for (int a = 0; a < dims; ++a)
      for (int d = -1; d <= 1; d += 2) {
        const Index nb = p + d * block.padded_stride(a);
        // nb a ghost holding a free cell's label (of another box, or of this one across a wrap)
        if (local.of(nb) < 0 && global[static_cast<std::size_t>(nb)] >= 0)
          links.emplace_back(mine, global[static_cast<std::size_t>(nb)]);
      }
  }
  std::sort(links.begin(), links.end());
  links.erase(std::unique(links.begin(), links.end()), links.end());

  // 4. Join the face components on every rank. Each link is reported by the owners of both
  //    ends, so every label in a link appears as the first entry of some rank's report, and the
  //    flowing labels among the first entries are all the flags the union needs.
  std::vector<std::int64_t> flat, seeds;
  for (const auto& [x, y] : links) {
    flat.push_back(x);
    flat.push_back(y);
    if (flowing[static_cast<std::size_t>(x - label_offset)] && (seeds.empty() || seeds.back() != x))
      seeds.push_back(x);
  }
  const auto all_links = allgatherv(comm, flat, MPI_INT64_T);
  const auto all_seeds = allgatherv(comm, seeds, MPI_INT64_T);
  if (!all_links.empty()) {
    LabelSets sets;
    for (std::size_t i = 0; i + 1 < all_links.size(); i += 2) sets.join(all_links[i], all_links[i + 1]);
    std::unordered_map<std::int64_t, char> root_flowing;
    for (std::int64_t s : all_seeds) root_flowing[sets.find(s)] = 1;
    for (const auto& [x, y] : links) {
      (void)y;
      if (root_flowing.count(sets.find(x))) flowing[static_cast<std::size_t>(x - label_offset)] = 1;
    }
  }

  // Number the unknowns rank by rank, in box order inside a rank.
  DistributedSystem sys;
  for (Index p : own) {
    const Index c = local.of(p);
    if (c < 0) continue;
    if (flowing[static_cast<std::size_t>(c)])
      sys.cell_of_unknown.push_back(p);
    else
      ++sys.local_floating;
  }
  std::int64_t m = sys.local_unknowns(), first = 0, total = 0, floating = sys.local_floating,
               all_floating = 0;
  MPI_Exscan(&m, &first, 1, MPI_INT64_T, MPI_SUM, comm);
  if (comm_rank(comm) == 0) first = 0;
  MPI_Allreduce(&m, &total, 1, MPI_INT64_T, MPI_SUM, comm);
  MPI_Allreduce(&floating, &all_floating, 1, MPI_INT64_T, MPI_SUM, comm);
  sys.first_unknown = first;
  sys.global_unknowns = total;
  sys.global_floating = all_floating;
  sys.unknown_id.assign(static_cast<std::size_t>(block.padded_size()), -1);
  for (std::size_t i = 0; i < sys.cell_of_unknown.size(); ++i)
    sys.unknown_id[static_cast<std::size_t>(sys.cell_of_unknown[i])] = first + static_cast<std::int64_t>(i);
  halo.exchange(sys.unknown_id);
  return sys;
}

void system_row(const LocalBlock& block, const DistributedSystem& sys, Index cell, SystemRow& row) {
  row.diag = 0.0;
  row.rhs = 0.0;
  row.cols.clear();
  row.vals.clear();
  const GridShape& shape = block.shape();
  for (int a = 0; a < shape.dims(); ++a) {
    if (shape.periodic(a) && shape.extent(a) == 1) continue;  // a link to itself carries nothing
    for (int d = -1; d <= 1; d += 2) {
      const Index nb = cell + d * block.padded_stride(a);
      const std::uint8_t code = block.code(nb);
      if (code == kRingCode) {  // the ghost ring, held at phi = 1 (u = 0)
        row.diag += 1.0;
        continue;
      }
      switch (static_cast<CellKind>(code)) {
        case CellKind::NeumannObstacle: break;  // no flux across this face
        case CellKind::Free: {
          row.diag += 1.0;
          const std::int64_t j = sys.unknown_id[static_cast<std::size_t>(nb)];
          if (j < 0) throw Error("distributed assembly: a free neighbour of an unknown is not an unknown");
          const auto it = std::find(row.cols.begin(), row.cols.end(), j);
          if (it == row.cols.end()) {
            row.cols.push_back(j);
            row.vals.push_back(-1.0);
          } else {
            row.vals[static_cast<std::size_t>(it - row.cols.begin())] -= 1.0;
          }
          break;
        }
        case CellKind::Goal:
          row.diag += 1.0;
          row.rhs += 1.0;  // u = 1 at a goal
          break;
        case CellKind::DirichletObstacle:
        case CellKind::Source: row.diag += 1.0; break;  // u = 0
      }
    }
  }
}

}  // namespace hfgrid::distributed
