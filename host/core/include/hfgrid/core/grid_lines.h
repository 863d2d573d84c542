// The x-line decomposition of a structured n-D grid that the line-relaxation multigrid kernels
// share (the core's multigrid solver and the emulator's W-cycle preconditioner, through
// multigrid_parts.h's LevelLines, which adds the smoother's colouring): cell strides, and
// per line of constant (x1, ..., x_{n-1}) its neighbour lines along axes 1..n-1 (periodic axes
// wrapped) and its red-black parity. Cells are numbered x fastest: cell = sum_a x_a s_a.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "hfgrid/core/grid.h"

namespace hfgrid {

struct GridLines {
  static constexpr Index kNone = -1;  ///< no neighbour line (a non-periodic edge, or extent 1)

  int n = 0;                           ///< dimensions
  std::array<Index, kMaxDims> s{};     ///< cell strides (s_0 = 1)
  Index cells = 0, e0 = 0, lines = 0;  ///< cell count, x extent, lines = cells / e0
  /// First cell of the neighbour line of line L along axis a (1..n-1): index L (n-1) + a - 1;
  /// kNone where there is none.
  std::vector<Index> plus, minus;
  std::vector<std::uint8_t> parity;  ///< (x1 + ... + x_{n-1}) mod 2 per line
  /// Per line: it is the last line of a periodic axis of odd extent > 1, where the wrap joins
  /// two lines of the same parity (red-black ordering is not a colouring there).
  std::vector<std::uint8_t> odd_seam;
  bool any_odd_seam = false;

  /// Throws nothing; extents must be >= 1.
  static GridLines make(int n, const std::array<Index, kMaxDims>& e, const std::array<bool, kMaxDims>& per);
};

}  // namespace hfgrid
