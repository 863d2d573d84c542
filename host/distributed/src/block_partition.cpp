#include "hfgrid/distributed/block_partition.h"

#include <limits>
#include <string>

#include "hfgrid/core/error.h"

namespace hfgrid::distributed {

Index Box::size() const {
  Index n = 1;
  for (int a = 0; a < dims(); ++a) n *= extent(a);
  return n;
}

bool Box::contains(std::span<const Index> coord) const {
  if (coord.size() != lo.size()) return false;
  for (std::size_t a = 0; a < coord.size(); ++a)
    if (coord[a] < lo[a] || coord[a] >= hi[a]) return false;
  return true;
}

namespace {

// Cells on the faces of one block that have a neighbour block (the halo a rank receives).
double face_cells(const GridShape& shape, const std::vector<int>& procs) {
  double block = 1.0;
  for (int a = 0; a < shape.dims(); ++a)
    block *= static_cast<double>(shape.extent(a)) / procs[static_cast<std::size_t>(a)];
  double faces = 0.0;
  for (int a = 0; a < shape.dims(); ++a) {
    const int p = procs[static_cast<std::size_t>(a)];
    if (p == 1) continue;  // a whole (possibly periodic) axis: its wrap is local
    faces += 2.0 * block * p / static_cast<double>(shape.extent(a));
  }
  return faces;
}

void search(const GridShape& shape, int axis, int remaining, std::vector<int>& procs, std::vector<int>& best,
            double& best_cost) {
  if (axis < 0) {
    if (remaining != 1) return;
    const double cost = face_cells(shape, procs);
    // Searching from the slowest axis down with descending factors, the first of equal costs
    // found keeps the larger factors on the slower axes.
    if (cost < best_cost * (1.0 - 1e-12)) {
      best_cost = cost;
      best = procs;
    }
    return;
  }
  for (int d = remaining; d >= 1; --d) {
    if (remaining % d != 0 || d > shape.extent(axis)) continue;
    procs[static_cast<std::size_t>(axis)] = d;
    search(shape, axis - 1, remaining / d, procs, best, best_cost);
  }
}

}  // namespace

BlockPartition::BlockPartition(const GridShape& shape, int ranks) : shape_(shape), ranks_(ranks) {
  if (ranks < 1) throw InputError("block partition: " + std::to_string(ranks) + " ranks");
  std::vector<int> procs(static_cast<std::size_t>(shape.dims()), 1);
  double best_cost = std::numeric_limits<double>::infinity();
  search(shape, shape.dims() - 1, ranks, procs, procs_, best_cost);
  if (procs_.empty())
    throw InputError("grid " + shape.to_string() + ": cannot be split into " + std::to_string(ranks) +
                     " blocks (the rank count must factor into at most one rank per cell along each axis)");
}

Index BlockPartition::lower(int axis, Index part) const {
  return shape_.extent(axis) * part / procs_[static_cast<std::size_t>(axis)];
}

Box BlockPartition::box(int rank) const {
  Box b;
  Index r = rank;
  for (int a = 0; a < shape_.dims(); ++a) {
    const Index p = procs_[static_cast<std::size_t>(a)];
    const Index part = r % p;
    r /= p;
    b.lo.push_back(lower(a, part));
    b.hi.push_back(lower(a, part + 1));
  }
  return b;
}

int BlockPartition::owner(std::span<const Index> coord) const {
  Index rank = 0, scale = 1;
  for (int a = 0; a < shape_.dims(); ++a) {
    const Index p = procs_[static_cast<std::size_t>(a)];
    const Index x = coord[static_cast<std::size_t>(a)];
    Index part = x * p / shape_.extent(a);
    while (part + 1 < p && lower(a, part + 1) <= x) ++part;
    while (part > 0 && lower(a, part) > x) --part;
    rank += part * scale;
    scale *= p;
  }
  return static_cast<int>(rank);
}

}  // namespace hfgrid::distributed
