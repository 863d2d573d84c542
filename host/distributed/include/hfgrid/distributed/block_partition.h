// The n-D grid split across ranks by blocks: a process grid P_0 x P_1 x ... x P_{n-1} = ranks,
// block boundaries along axis a at floor(e_a i / P_a) (sizes differ by at most one cell), ranks
// numbered with axis 0 fastest, like the cells (grid.h).
#pragma once

#include <span>
#include <vector>

#include "hfgrid/core/grid.h"

namespace hfgrid::distributed {

/// A box of cells [lo, hi) per axis.
struct Box {
  std::vector<Index> lo, hi;

  int dims() const { return static_cast<int>(lo.size()); }
  Index extent(int axis) const {
    return hi[static_cast<std::size_t>(axis)] - lo[static_cast<std::size_t>(axis)];
  }
  Index size() const;
  bool contains(std::span<const Index> coord) const;
};

class BlockPartition {
 public:
  /// Chooses the process grid that minimises the cells on block faces (the halo traffic); among
  /// equals it splits the slowest axes first (long contiguous rows for the file I/O). Throws
  /// InputError when `ranks` cannot be factored into at most one rank per cell along every axis.
  BlockPartition(const GridShape& shape, int ranks);

  const GridShape& shape() const { return shape_; }
  int ranks() const { return ranks_; }
  /// Ranks along each axis.
  const std::vector<int>& procs() const { return procs_; }
  Box box(int rank) const;
  int owner(std::span<const Index> coord) const;

 private:
  Index lower(int axis, Index part) const;

  GridShape shape_;
  int ranks_ = 1;
  std::vector<int> procs_;
};

}  // namespace hfgrid::distributed
