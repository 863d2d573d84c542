// Map generators for users and tests (`hfgrid map --random | --maze | --empty`).
//
// The random stream is std::mt19937_64 (its output sequence is fixed by the C++ standard,
// [rand.predef]) consumed through hfgrid's own integer arithmetic rather than the
// implementation-defined std distributions, so a seed gives the same map with every compiler
// and standard library. Generated grids are not periodic; set periodic axes afterwards.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "hfgrid/core/grid.h"

namespace hfgrid {

/// Every cell Free.
Grid generate_empty(const std::vector<Index>& extents);

/// Each cell independently a DirichletObstacle with probability `density` in [0, 1]: the cell
/// of linear index i (x fastest) is blocked when the i-th 53-bit draw u_i = (r_i >> 11) 2^-53 of
/// std::mt19937_64(seed) is below `density`.
Grid generate_random(const std::vector<Index>& extents, double density, std::uint64_t seed);

enum class MazeStyle {
  Serpentine,  ///< one long corridor: parallel corridors joined at alternating ends
  Random,      ///< a perfect maze (randomised depth-first search): one path between any two cells
};

/// A maze of corridors `corridor_width` cells wide separated by 1-cell walls, in 2-D or 3-D.
///
/// The grid is divided into rooms of corridor_width^n cells at pitch corridor_width + 1 along
/// every axis (rooms per axis: (extent + 1) / (corridor_width + 1)); the cells between rooms
/// are walls, and the cells past the last room (the remainder of that division) are blocked.
/// A passage opens the wall between two neighbouring rooms.
///  - Serpentine: the rooms in boustrophedon order (along x, then back along the next row in y,
///    then the next layer in z) each joined to the next: in 2-D, parallel corridors along x
///    separated by walls with openings at alternating ends. The seed is not used. Its path
///    from (0,0[,0]) to the far end is as long as a maze of this size can make it.
///  - Random: a spanning tree of the rooms by randomised depth-first search from room 0.
/// Throws InputError when corridor_width < 1 or the extents hold fewer than two rooms.
Grid generate_maze(const std::vector<Index>& extents, Index corridor_width, std::uint64_t seed = 0,
                   MazeStyle style = MazeStyle::Serpentine);

/// A box of cells, inclusive corners, one range per axis (`hfgrid map --clear-box/--block-box`).
struct GridBox {
  std::vector<Index> lo, hi;
};
/// Parses "LO:HI,LO:HI[,...]" (cell indices, inclusive, one range per axis of `shape`).
/// InputError naming `what` and the text for a malformed range, an empty one, one outside the
/// map, or the wrong number of ranges.
GridBox parse_grid_box(const std::string& text, const GridShape& shape, const std::string& what);
/// Sets every cell of the box that is not a goal or source to `kind` (Free clears obstacles, an
/// obstacle kind blocks free cells); returns the number of cells changed.
Index fill_grid_box(Grid& grid, const GridBox& box, CellKind kind);

}  // namespace hfgrid
