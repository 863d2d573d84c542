// One rank's block of the grid: the cell kinds of its own box plus a ghost layer one cell deep on
// every face, so that the rank can build its own rows of the Laplace system (the 2n-point stencil
// of Connolly & Grupen 1993, eq. (3)) without asking anyone for cell kinds.
#pragma once

#include <cstdint>
#include <vector>

#include "hfgrid/core/grid.h"
#include "hfgrid/distributed/block_partition.h"

namespace hfgrid::distributed {

/// Padded-box codes beyond the cell kinds of cell_kind.h.
inline constexpr std::uint8_t kRingCode = 0xFE;    ///< the ghost ring outside a non-periodic axis
inline constexpr std::uint8_t kUnusedCode = 0xFF;  ///< a padded-box corner (not a face neighbour)

class LocalBlock {
 public:
  /// Rank `rank`'s block of `grid` (which every rank holds).
  LocalBlock(const BlockPartition& partition, int rank, const Grid& grid);

  const BlockPartition& partition() const { return partition_; }
  const GridShape& shape() const { return partition_.shape(); }
  int rank() const { return rank_; }
  const Box& box() const { return box_; }

  /// The padded box is the own box grown by one cell on every side, indexed x fastest.
  Index padded_size() const { return padded_size_; }
  Index padded_stride(int axis) const { return padded_strides_[static_cast<std::size_t>(axis)]; }
  /// The padded box as a grid of its own (no periodic axis): its indices are the padded indices,
  /// and every face neighbour of an own cell lies inside it.
  GridShape padded_shape() const;
  /// Padded index of every own cell, in box order (axis 0 fastest).
  const std::vector<Index>& own_cells() const { return own_cells_; }
  /// Padded index and global coordinate (periodic axes wrapped) of every face ghost cell that is
  /// a grid cell (not the ring); the order is fixed at construction.
  const std::vector<Index>& halo_cells() const { return halo_cells_; }
  const std::vector<Coord>& halo_coords() const { return halo_coords_; }

  std::uint8_t code(Index padded) const { return codes_[static_cast<std::size_t>(padded)]; }
  /// Cell kinds over the padded box (kRingCode, kUnusedCode outside the grid's cells).
  const std::vector<std::uint8_t>& codes() const { return codes_; }

  /// Every obstacle (Dirichlet or Neumann) becomes `obstacle` (the `--bc` option), own and ghost.
  void set_obstacle_kind(CellKind obstacle);

 private:
  BlockPartition partition_;
  int rank_ = 0;
  Box box_;
  std::vector<Index> padded_strides_;
  Index padded_size_ = 0;
  std::vector<Index> own_cells_;
  std::vector<Index> halo_cells_;
  std::vector<Coord> halo_coords_;
  std::vector<std::uint8_t> codes_;
};

}  // namespace hfgrid::distributed
