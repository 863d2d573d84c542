#include "hfgrid/host/chip_map.h"

#include <deque>
#include <string>

#include "hfgrid/core/error.h"

namespace hfgrid {

void check_fits_array(const Grid& map, unsigned width, unsigned height, const std::string& what) {
  if (map.dims() != 2)
    throw InputError(what + ": the chip's array is 2-D, the map has " + std::to_string(map.dims()) + " axes");
  if (map.shape().periodic(0) || map.shape().periodic(1))
    throw InputError(what + ": the chip's border is a fixed ring; a periodic axis cannot be mapped onto it");
  if (map.shape().extent(0) > Index{width} || map.shape().extent(1) > Index{height})
    throw InputError(what + ": the map is " + std::to_string(map.shape().extent(0)) + "x" +
                     std::to_string(map.shape().extent(1)) + " cells, the chip's array " +
                     std::to_string(width) + "x" + std::to_string(height) +
                     "; the driver does not tile (a harmonic field is global), downscale the map "
                     "(--scale F: a coarse cell is blocked if any of its F x F cells is)");
}

std::vector<CellKind> place_on_array(const Grid& map, unsigned width, unsigned height) {
  check_fits_array(map, width, height, "chip");
  const Index mw = map.shape().extent(0), mh = map.shape().extent(1);
  std::vector<CellKind> out(std::size_t{width} * height, CellKind::Source);
  for (Index y = 0; y < mh; ++y)
    for (Index x = 0; x < mw; ++x) out[static_cast<std::size_t>(x + Index{width} * y)] = map[x + mw * y];
  return out;
}

Index array_node(const Grid& map, Index cell, unsigned width) {
  const Index mw = map.shape().extent(0);
  return cell % mw + Index{width} * (cell / mw);
}

Grid downscale_blocked_any(const Grid& map, Index factor) {
  if (map.dims() != 2) throw InputError("--scale: 2-D maps only");
  if (factor < 1) throw InputError("--scale: the factor must be at least 1, got " + std::to_string(factor));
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

std::vector<Index> free_components(const Grid& grid) {
  std::vector<Index> label(static_cast<std::size_t>(grid.size()), -1);
  Index next = 0;
  const auto& s = grid.shape();
  for (Index c = 0; c < grid.size(); ++c) {
    if (is_blocked(grid[c]) || label[static_cast<std::size_t>(c)] >= 0) continue;
    std::deque<Index> q{c};
    label[static_cast<std::size_t>(c)] = next;
    while (!q.empty()) {
      const Index a = q.front();
      q.pop_front();
      for (int ax = 0; ax < s.dims(); ++ax)
        for (int d = -1; d <= 1; d += 2) {
          const Index b = s.neighbor(a, ax, d);
          if (b < 0 || is_blocked(grid[b]) || label[static_cast<std::size_t>(b)] >= 0) continue;
          label[static_cast<std::size_t>(b)] = next;
          q.push_back(b);
        }
    }
    ++next;
  }
  return label;
}

}  // namespace hfgrid
