// Grid algorithms (grid_algorithms.h).
#include "hfgrid/core/grid_algorithms.h"

#include <algorithm>
#include <string>

#include "hfgrid/core/error.h"

namespace hfgrid {

ComponentLabels free_components(const Grid& grid) {
  return label_components(grid.shape(), [&grid](Index c) { return !is_blocked(grid[c]); });
}

std::vector<char> reachable_from(const Grid& grid, std::span<const Index> seeds) {
  return reachable_from(grid.shape(), seeds, [&grid](Index c) { return !is_blocked(grid[c]); });
}

std::vector<Index> cells_of_kind(const Grid& grid, CellKind kind) {
  std::vector<Index> out;
  for (Index c = 0; c < grid.size(); ++c)
    if (grid[c] == kind) out.push_back(c);
  return out;
}

Grid downscale_any_blocked(const Grid& map, Index factor, std::string_view what) {
  if (map.dims() != 2) throw InputError(std::string(what) + ": 2-D maps only");
  if (factor < 1)
    throw InputError(std::string(what) + ": the factor must be at least 1, got " + std::to_string(factor));
  const Index w = map.shape().extent(0), h = map.shape().extent(1);
  const Index cw = (w + factor - 1) / factor, ch = (h + factor - 1) / factor;
  Grid out(GridShape({cw, ch}));
  for (Index y = 0; y < ch; ++y)
    for (Index x = 0; x < cw; ++x) {
      CellKind k = CellKind::Free;
      for (Index fy = y * factor; fy < (y + 1) * factor; ++fy)
        for (Index fx = x * factor; fx < (x + 1) * factor; ++fx) {
          const CellKind f = fx < w && fy < h ? map[fx + w * fy] : CellKind::DirichletObstacle;
          if (is_blocked(f) && (k == CellKind::Free || f == CellKind::DirichletObstacle)) k = f;
        }
      out[x + cw * y] = k;
    }
  return out;
}

Coord downscale_coord(const Coord& c, Index factor) {
  Coord out = c;
  for (Index& v : out) v /= factor;
  return out;
}

Grid resample_majority(const Grid& src, Index width, Index height) {
  if (src.dims() != 2) throw InputError("resample_majority: 2-D maps only");
  if (width < 1 || height < 1) throw InputError("resample_majority: the target extents must be positive");
  const Index w = src.shape().extent(0), h = src.shape().extent(1);
  Grid out(GridShape({width, height}));
  // In units of 1/width source columns, target column x covers [x w, (x+1) w) and source column
  // sx covers [sx width, (sx+1) width) (rows alike): every overlap is an integer, the majority
  // test exact.
  for (Index y = 0; y < height; ++y) {
    const Index y0 = y * h, y1 = (y + 1) * h;
    for (Index x = 0; x < width; ++x) {
      const Index x0 = x * w, x1 = (x + 1) * w;
      Index blocked = 0;
      for (Index sy = y0 / height; sy * height < y1; ++sy) {
        const Index oy = std::min(y1, (sy + 1) * height) - std::max(y0, sy * height);
        for (Index sx = x0 / width; sx * width < x1; ++sx) {
          const Index ox = std::min(x1, (sx + 1) * width) - std::max(x0, sx * width);
          if (src[sx + w * sy] != CellKind::Free) blocked += ox * oy;
        }
      }
      // blocked area >= half of the box's area w h (in the same units)
      if (2 * blocked >= w * h) out[x + width * y] = CellKind::DirichletObstacle;
    }
  }
  return out;
}

}  // namespace hfgrid
