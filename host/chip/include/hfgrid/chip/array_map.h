// Maps onto the chip's array: placement, padding, and the conservative downscaling of large maps
// (docs/chip-driver.md, "Maps and the array").
//
// Placement: a 2-D map of W_m x H_m <= W x H cells sits at the array's origin; every array cell
// outside it is programmed as a Source (clamped to V_high, blocked). The map's border then sees
// V_high through one channel, exactly what the fixed ring gives a map that fills the array (the
// ghost ring of grid.h, held at 1), for Dirichlet and Neumann fields alike; with finite clamp
// switches the padding is held through r_switch rather than hard-wired (a small difference the
// co-simulation shows). No tiling: a harmonic field is global (each tile's boundary values depend
// on all the others), and the chip can only clamp to V_high and ground, so it cannot impose the
// intermediate boundary values a Schwarz iteration over tiles needs. A larger map is an
// InputError that says so and points to downscaling.
//
// Downscaling (downscale_any_blocked in hfgrid/core/grid_algorithms.h) by an integer factor f: coarse cell
// (X, Y) covers fine cells [f X, f X + f) x [f Y, f Y + f); it is blocked if any of them is blocked or lies
// outside the map (conservative: a coarse path is a fine path). A passage narrower than 2 f - 1 fine cells
// can close (a 1-cell gap closes unless it falls within one coarse cell); a passage of width >= 2 f - 1 keeps
// at least one coarse cell open across it. A scenario whose scaled endpoints fall on blocked coarse cells, on
// the same cell, or in different components is not scalable (report it, do not plan it).
#pragma once

#include <vector>

#include "hfgrid/core/grid.h"
#include "hfgrid/core/grid_algorithms.h"  // downscale_any_blocked, downscale_coord: the maps the chip takes

namespace hfgrid {

/// The array image of a map: W*H kinds, x fastest.
std::vector<CellKind> place_on_array(const Grid& map, unsigned width, unsigned height);
/// The array node (x + W y) of a map cell.
Index array_node(const Grid& map, Index cell, unsigned width);
/// Throws InputError when `map` cannot go on a W x H array (not 2-D, periodic axis, too large).
void check_fits_array(const Grid& map, unsigned width, unsigned height, const std::string& what);

}  // namespace hfgrid
