#include "hfgrid/core/map_generator.h"

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "hfgrid/core/error.h"

namespace hfgrid {

namespace {

/// A uniform draw in [0, 1) from the top 53 bits of one mt19937_64 output (exact in a double).
double unit_draw(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

/// A uniform integer in [0, n) by rejection (no modulo bias, independent of the std library).
std::uint64_t below(std::mt19937_64& rng, std::uint64_t n) {
  const std::uint64_t limit = ~std::uint64_t{0} - (~std::uint64_t{0} % n);
  std::uint64_t r;
  do r = rng();
  while (r >= limit);
  return r % n;
}

}  // namespace

Grid generate_empty(const std::vector<Index>& extents) { return Grid(GridShape(extents), CellKind::Free); }

Grid generate_random(const std::vector<Index>& extents, double density, std::uint64_t seed) {
  if (!(density >= 0 && density <= 1))
    throw InputError("random map: density " + std::to_string(density) + " is outside [0, 1]");
  Grid grid{GridShape(extents)};
  std::mt19937_64 rng(seed);
  for (auto& c : grid.cells()) c = unit_draw(rng) < density ? CellKind::DirichletObstacle : CellKind::Free;
  return grid;
}

Grid generate_maze(const std::vector<Index>& extents, Index corridor_width, std::uint64_t seed,
                   MazeStyle style) {
  if (corridor_width < 1)
    throw InputError("maze: corridor width " + std::to_string(corridor_width) + " must be at least 1");
  Grid grid(GridShape(extents), CellKind::DirichletObstacle);
  const int n = grid.dims();
  const Index w = corridor_width, pitch = w + 1;
  // Rooms of w^n cells at pitch w + 1 along every axis.
  std::vector<Index> rooms(static_cast<std::size_t>(n));
  Index room_count = 1;
  for (int a = 0; a < n; ++a) {
    const Index e = grid.shape().extent(a);
    if (w > e)
      throw InputError("maze: corridor width " + std::to_string(w) + " does not fit axis " +
                       std::to_string(a) + " of extent " + std::to_string(e));
    rooms[static_cast<std::size_t>(a)] = (e + 1) / pitch;
    room_count *= rooms[static_cast<std::size_t>(a)];
  }
  if (room_count < 2)
    throw InputError("maze: extents " + grid.shape().to_string() + " hold a single corridor cell of width " +
                     std::to_string(w) + "; need room for at least two");

  auto room_coord = [&](Index r) {
    Coord q(static_cast<std::size_t>(n));
    for (int a = 0; a < n; ++a) {
      q[static_cast<std::size_t>(a)] = r % rooms[static_cast<std::size_t>(a)];
      r /= rooms[static_cast<std::size_t>(a)];
    }
    return q;
  };
  // Frees the box [lo, hi) (per axis) of cells.
  auto free_box = [&](const Coord& lo, const Coord& hi) {
    Coord c = lo;
    while (true) {
      grid.set(c, CellKind::Free);
      int a = 0;
      for (; a < n; ++a) {
        auto& ca = c[static_cast<std::size_t>(a)];
        if (++ca < hi[static_cast<std::size_t>(a)]) break;
        ca = lo[static_cast<std::size_t>(a)];
      }
      if (a == n) break;
    }
  };
  for (Index r = 0; r < room_count; ++r) {
    Coord lo = room_coord(r), hi(static_cast<std::size_t>(n));
    for (std::size_t a = 0; a < lo.size(); ++a) {
      lo[a] *= pitch;
      hi[a] = lo[a] + w;
    }
    free_box(lo, hi);
  }
  // Opens the wall between room q and its neighbour q + e_axis.
  auto open = [&](const Coord& q, int axis) {
    Coord lo(static_cast<std::size_t>(n)), hi(static_cast<std::size_t>(n));
    for (int a = 0; a < n; ++a) {
      const auto s = static_cast<std::size_t>(a);
      lo[s] = q[s] * pitch;
      hi[s] = lo[s] + w;
      if (a == axis) {
        lo[s] += w;
        hi[s] = lo[s] + 1;
      }
    }
    free_box(lo, hi);
  };
  auto connect = [&](const Coord& p, const Coord& q) {
    for (int a = 0; a < n; ++a) {
      const auto s = static_cast<std::size_t>(a);
      if (p[s] != q[s]) open(p[s] < q[s] ? p : q, a);
    }
  };

  if (style == MazeStyle::Serpentine) {
    // Boustrophedon order: the rooms of axes 0..a-1 are traversed forwards for even coordinates
    // of axis a and backwards for odd ones (a reflected mixed-radix Gray code), so consecutive
    // rooms are neighbours.
    auto snake = [&](Index k) {
      Coord q(static_cast<std::size_t>(n));
      Index block = room_count;
      for (int a = n - 1; a >= 0; --a) {
        block /= rooms[static_cast<std::size_t>(a)];
        const Index top = k / block;
        k %= block;
        q[static_cast<std::size_t>(a)] = top;
        if (top % 2 == 1) k = block - 1 - k;
      }
      return q;
    };
    Coord prev = snake(0);
    for (Index k = 1; k < room_count; ++k) {
      Coord next = snake(k);
      connect(prev, next);
      prev = std::move(next);
    }
  } else {
    // Randomised depth-first search (recursive backtracker) over the rooms.
    std::mt19937_64 rng(seed);
    std::vector<char> visited(static_cast<std::size_t>(room_count), 0);
    std::vector<Index> stack{0};
    visited[0] = 1;
    std::vector<Index> stride(static_cast<std::size_t>(n), 1);
    for (int a = 1; a < n; ++a)
      stride[static_cast<std::size_t>(a)] =
          stride[static_cast<std::size_t>(a - 1)] * rooms[static_cast<std::size_t>(a - 1)];
    std::vector<Index> options;
    while (!stack.empty()) {
      const Index r = stack.back();
      const Coord q = room_coord(r);
      options.clear();
      for (int a = 0; a < n; ++a) {
        const auto s = static_cast<std::size_t>(a);
        if (q[s] > 0 && !visited[static_cast<std::size_t>(r - stride[s])]) options.push_back(r - stride[s]);
        if (q[s] + 1 < rooms[s] && !visited[static_cast<std::size_t>(r + stride[s])])
          options.push_back(r + stride[s]);
      }
      if (options.empty()) {
        stack.pop_back();
        continue;
      }
      const Index next = options[static_cast<std::size_t>(below(rng, options.size()))];
      visited[static_cast<std::size_t>(next)] = 1;
      connect(q, room_coord(next));
      stack.push_back(next);
    }
  }
  return grid;
}

GridBox parse_grid_box(const std::string& text, const GridShape& shape, const std::string& what) {
  GridBox b;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t comma = std::min(text.find(',', pos), text.size());
    const std::string item = text.substr(pos, comma - pos);
    const std::size_t colon = item.find(':');
    const auto axis = static_cast<int>(b.lo.size());
    if (colon == std::string::npos)
      throw InputError(what + " '" + text + "': axis " + std::to_string(axis) + " needs LO:HI, got '" + item +
                       "'");
    Index lo = 0, hi = 0;
    try {
      std::size_t used_lo = 0, used_hi = 0;
      lo = std::stoll(item.substr(0, colon), &used_lo);
      hi = std::stoll(item.substr(colon + 1), &used_hi);
      if (used_lo != colon || used_hi != item.size() - colon - 1) throw std::invalid_argument("trailing");
    } catch (const std::logic_error&) {
      throw InputError(what + " '" + text + "': axis " + std::to_string(axis) + " is not LO:HI in integers");
    }
    if (axis >= shape.dims())
      throw InputError(what + " '" + text + "': more ranges than the map's " + std::to_string(shape.dims()) +
                       " axes");
    if (lo > hi || lo < 0 || hi >= shape.extent(axis))
      throw InputError(what + " '" + text + "': axis " + std::to_string(axis) + " range " + item +
                       " is empty or outside 0.." + std::to_string(shape.extent(axis) - 1));
    b.lo.push_back(lo);
    b.hi.push_back(hi);
    pos = comma + 1;
  }
  if (static_cast<int>(b.lo.size()) != shape.dims())
    throw InputError(what + " '" + text + "': " + std::to_string(b.lo.size()) + " ranges for a map with " +
                     std::to_string(shape.dims()) + " axes");
  return b;
}

// Sets every cell of the box that is not a goal or source to `kind`; returns the cells changed.
Index fill_grid_box(Grid& g, const GridBox& b, CellKind kind) {
  Index changed = 0;
  for (Index c = 0; c < g.size(); ++c) {
    const Coord q = g.shape().coord(c);
    bool inside = true;
    for (int a = 0; a < g.dims() && inside; ++a)
      inside = q[static_cast<std::size_t>(a)] >= b.lo[static_cast<std::size_t>(a)] &&
               q[static_cast<std::size_t>(a)] <= b.hi[static_cast<std::size_t>(a)];
    if (!inside || g[c] == kind || g[c] == CellKind::Goal || g[c] == CellKind::Source) continue;
    if (kind == CellKind::Free ? !is_blocked(g[c]) : is_blocked(g[c])) continue;
    g[c] = kind;
    ++changed;
  }
  return changed;
}

}  // namespace hfgrid
