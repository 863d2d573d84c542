// Grid algorithms shared by every layer: connected components, reachability and breadth-first
// distances from a set of cells, the nearest target of a plateau search, and the two rules by
// which a map is made coarser. Connectivity is the grid's own (the 2n
// Manhattan neighbours of GridShape::neighbor, periodic axes wrapped; Connolly & Grupen 1993,
// §3.1): two cells are connected when a chain of such steps through passable cells joins them.
#pragma once

#include <algorithm>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "hfgrid/core/grid.h"

namespace hfgrid {

/// Component labels of a grid: label[c] in [0, count) for a passable cell, -1 otherwise; labels
/// are numbered in the order of each component's lowest cell index.
struct ComponentLabels {
  std::vector<Index> label;
  std::vector<Index> size;  ///< cells per component
  Index count() const { return static_cast<Index>(size.size()); }
  Index of(Index cell) const { return label[static_cast<std::size_t>(cell)]; }
};

/// The connected components of the cells where passable(c) is true.
template <class Passable>
ComponentLabels label_components(const GridShape& shape, Passable&& passable) {
  ComponentLabels out;
  out.label.assign(static_cast<std::size_t>(shape.size()), -1);
  std::vector<Index> stack;
  for (Index s = 0; s < shape.size(); ++s) {
    if (out.label[static_cast<std::size_t>(s)] >= 0 || !passable(s)) continue;
    const Index id = out.count();
    out.size.push_back(0);
    out.label[static_cast<std::size_t>(s)] = id;
    stack.push_back(s);
    while (!stack.empty()) {
      const Index c = stack.back();
      stack.pop_back();
      ++out.size.back();
      for (int axis = 0; axis < shape.dims(); ++axis)
        for (int dir = -1; dir <= 1; dir += 2) {
          const Index nb = shape.neighbor(c, axis, dir);
          if (nb < 0 || out.label[static_cast<std::size_t>(nb)] >= 0 || !passable(nb)) continue;
          out.label[static_cast<std::size_t>(nb)] = id;
          stack.push_back(nb);
        }
    }
  }
  return out;
}

/// The components of the free (not blocked, is_blocked) cells of a grid.
ComponentLabels free_components(const Grid& grid);

namespace detail {

/// Breadth-first search from `seeds` by steps into cells where passable(c) is true:
/// claim(c, from) takes a cell (from: the cell it was stepped into from, -1 for a seed) and returns
/// false when the cell was taken before; `queue` receives the taken cells in the order taken.
template <class Passable, class Claim>
void breadth_first(const GridShape& shape, std::span<const Index> seeds, Passable& passable, Claim&& claim,
                   std::vector<Index>& queue) {
  queue.clear();
  for (Index s : seeds)
    if (claim(s, Index{-1})) queue.push_back(s);
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const Index c = queue[head];
    for (int axis = 0; axis < shape.dims(); ++axis)
      for (int dir = -1; dir <= 1; dir += 2) {
        const Index nb = shape.neighbor(c, axis, dir);
        if (nb >= 0 && passable(nb) && claim(nb, c)) queue.push_back(nb);
      }
  }
}

}  // namespace detail

/// The cells reached from `seeds` by steps into cells where passable(c) is true (the seeds count
/// as reached whatever they hold): mask[c] = 1. Breadth-first; `order`, when given, receives the
/// reached cells in the order they were reached (seeds first).
template <class Passable>
std::vector<char> reachable_from(const GridShape& shape, std::span<const Index> seeds, Passable&& passable,
                                 std::vector<Index>* order = nullptr) {
  std::vector<char> seen(static_cast<std::size_t>(shape.size()), 0);
  std::vector<Index> local;
  detail::breadth_first(
      shape, seeds, passable,
      [&seen](Index c, Index) {
        char& s = seen[static_cast<std::size_t>(c)];
        if (s) return false;
        s = 1;
        return true;
      },
      order ? *order : local);
  return seen;
}

/// Breadth-first distances (steps) from `seeds` through cells where passable(c) is true: 0 at a
/// seed (whatever it holds), -1 where not reached.
template <class Passable>
std::vector<Index> distances_from(const GridShape& shape, std::span<const Index> seeds, Passable&& passable) {
  std::vector<Index> dist(static_cast<std::size_t>(shape.size()), -1);
  std::vector<Index> queue;
  detail::breadth_first(
      shape, seeds, passable,
      [&dist](Index c, Index from) {
        Index& d = dist[static_cast<std::size_t>(c)];
        if (d >= 0) return false;
        d = from < 0 ? 0 : dist[static_cast<std::size_t>(from)] + 1;
        return true;
      },
      queue);
  return dist;
}

/// What nearest_target found.
struct NearestTarget {
  Index cell = -1;           ///< the target found, -1 when none within the budget
  Index expanded = 0;        ///< cells whose neighbours were examined (the seed first)
  std::vector<Index> route;  ///< the steps seed -> cell (the seed excluded, `cell` last)
};

/// The neighbourhood search of a plateau (Connolly & Grupen 1993, §3): breadth-first from `seed`
/// for the nearest cell where target(c) is true. Expanded are the seed and then the cells where
/// passable(c) is true, at most `max_expanded` cells in all; every unseen neighbour of an expanded
/// cell is tested for target first, and the first target found ends the search (fewest steps;
/// among equals, the first in the grid's neighbour order).
template <class Passable, class Target>
NearestTarget nearest_target(const GridShape& shape, Index seed, Passable&& passable, Target&& target,
                             Index max_expanded) {
  NearestTarget out;
  std::vector<Index> from(static_cast<std::size_t>(shape.size()), -2);  // -2: unseen, -1: the seed
  std::vector<Index> queue{seed};
  from[static_cast<std::size_t>(seed)] = -1;
  for (std::size_t head = 0; head < queue.size() && out.expanded < max_expanded; ++head) {
    const Index c = queue[head];
    ++out.expanded;
    for (int axis = 0; axis < shape.dims(); ++axis)
      for (int dir = -1; dir <= 1; dir += 2) {
        const Index nb = shape.neighbor(c, axis, dir);
        if (nb < 0 || from[static_cast<std::size_t>(nb)] != -2) continue;
        if (target(nb)) {
          from[static_cast<std::size_t>(nb)] = c;
          out.cell = nb;
          for (Index x = nb; x != seed; x = from[static_cast<std::size_t>(x)]) out.route.push_back(x);
          std::reverse(out.route.begin(), out.route.end());
          return out;
        }
        if (passable(nb)) {
          from[static_cast<std::size_t>(nb)] = c;
          queue.push_back(nb);
        }
      }
  }
  return out;
}

/// The cells reached from `seeds` through free (not blocked) cells.
std::vector<char> reachable_from(const Grid& grid, std::span<const Index> seeds);

/// The indices of the cells of kind `kind`, ascending.
std::vector<Index> cells_of_kind(const Grid& grid, CellKind kind);

/// Downscale rule "any blocked" (2-D): the coarse cell (x, y) covers the fine cells
/// [x f, (x+1) f) x [y f, (y+1) f) (the coarse grid is ceil(W / f) x ceil(H / f); fine cells past
/// the edge count as Dirichlet obstacles) and is blocked when any of them is, a Dirichlet obstacle
/// when any blocked one is, else Neumann: no coarse free cell hides an obstacle, so a coarse path
/// never crosses a fine wall (passages narrower than f close). Goals and sources become free.
/// InputError (naming `what`) for a map that is not 2-D or f < 1.
Grid downscale_any_blocked(const Grid& map, Index factor, std::string_view what = "--scale");
/// The fine coordinate's coarse cell under downscale_any_blocked: c / f on every axis.
Coord downscale_coord(const Coord& c, Index factor);

/// Downscale rule "majority" (2-D): the map resampled onto a W' x H' grid, each target cell
/// covering a W / W' x H / H' box of the source (fractional, exact in integer units of
/// 1 / (W' H') source cells) and a Dirichlet obstacle when at least half of the box's area is not
/// Free. Keeps the map's overall obstacle density; thin walls may open.
Grid resample_majority(const Grid& map, Index width, Index height);

}  // namespace hfgrid
