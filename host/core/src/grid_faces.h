// The faces of a grid's cells as the Laplace system sees them (private to hfgrid::core): which
// free cells carry flow, and each cell's count of non-Neumann faces and of goal faces, a line of
// axis 0 at a time. Shared by assemble_laplace (laplace_system.cpp) and the multigrid's fine level
// read straight off a grid (multigrid/fine_level.cpp), so both give the system of laplace_system.h.
#pragma once

#include <array>
#include <type_traits>
#include <vector>

#include "hfgrid/core/grid.h"

namespace hfgrid::detail {

/// Which free cells carry flow: their component (through non-Neumann links) touches a clamped
/// cell or the ghost ring. Other free cells carry no flow (paper §3.2).
struct Flow {
  enum class Mode { EveryFree, None, Marked } mode = Mode::EveryFree;
  std::vector<char> marks;  ///< Marked: 1 on the free cells that flow
};

/// The flow of `grid`'s free cells (laplace_system.cpp). InputError for a grid of more than
/// 2^32 - 1 cells with Neumann obstacles (the union-find's 32-bit indices).
Flow flowing_free_cells(const Grid& grid);

/// visit(flows) with flows(c) true for the cells of `kinds` that flow (Mode::None: no cell).
template <class Visit>
void with_flow(const Flow& flow, const CellKind* kinds, Visit&& visit) {
  switch (flow.mode) {
    case Flow::Mode::EveryFree: visit([kinds](Index c) { return kinds[c] == CellKind::Free; }); return;
    case Flow::Mode::None: visit([](Index) { return false; }); return;
    case Flow::Mode::Marked: {
      const char* marks = flow.marks.data();
      visit([marks](Index c) { return marks[c] != 0; });
      return;
    }
  }
}

/// The faces of the cells of one line of axis 0 that lead off the line (along the axes a >= 1):
/// the steps to the neighbouring lines' cells, and the number of faces that are the ghost ring.
/// A periodic axis of extent 1 has no such face (its link leads to the cell itself and carries
/// nothing); one of extent 2 has two faces to the same cell.
struct LineFaces {
  std::array<Index, 2 * kMaxDims> step{};
  int steps = 0;
  int ghosts = 0;
};

/// The faces off the line `line` of axis 0 (laplace_system.cpp).
LineFaces line_faces(const GridShape& shape, Index line);

/// sink(x, diag, rhs) for every cell x of the line of axis 0 at cells base .. base + e0 - 1:
/// diag counts its faces that are not Neumann (the ring included), rhs its goal faces, as a free
/// cell's a_ii and b_i (laplace_system.h). No branch depends on the cells' kinds (a map's
/// obstacles are not predictable); the inner cells of a line with one or two faces off it (2-D
/// grids) run with that count fixed at compile time.
template <class Sink>
void for_line_faces(const CellKind* kinds, Index base, Index e0, bool periodic0, bool wrap0,
                    const LineFaces& off, Sink&& sink) {
  auto face = [](CellKind k, int& diag, int& rhs) {
    diag += k != CellKind::NeumannObstacle;
    rhs += k == CellKind::Goal;
  };
  // cell x, given its faces along axis 0; `fixed` >= 0: the number of faces off the line
  auto cell = [&](Index x, int diag, int rhs, auto fixed) {
    constexpr int kFixed = decltype(fixed)::value;
    const Index c = base + x;
    const int steps = kFixed >= 0 ? kFixed : off.steps;
    for (int k = 0; k < steps; ++k) face(kinds[c + off.step[static_cast<std::size_t>(k)]], diag, rhs);
    sink(x, diag + off.ghosts, rhs);
  };
  using Any = std::integral_constant<int, -1>;
  // the ends of the line: neighbours on the line, the far end of a periodic line, or the ring
  auto end_cell = [&](Index x) {
    int diag = 0, rhs = 0;
    for (int d = -1; d <= 1; d += 2) {
      const Index nx = x + d;
      if (nx >= 0 && nx < e0)
        face(kinds[base + nx], diag, rhs);
      else if (wrap0)
        face(kinds[base + (d > 0 ? 0 : e0 - 1)], diag, rhs);
      else if (!periodic0)
        ++diag;
    }
    cell(x, diag, rhs, Any{});
  };
  auto inner = [&](auto fixed) {
    for (Index x = 1; x + 1 < e0; ++x) {
      int diag = 0, rhs = 0;
      face(kinds[base + x - 1], diag, rhs);
      face(kinds[base + x + 1], diag, rhs);
      cell(x, diag, rhs, fixed);
    }
  };
  end_cell(0);
  if (off.steps == 1)
    inner(std::integral_constant<int, 1>{});
  else if (off.steps == 2)
    inner(std::integral_constant<int, 2>{});
  else
    inner(Any{});
  if (e0 > 1) end_cell(e0 - 1);
}

}  // namespace hfgrid::detail
