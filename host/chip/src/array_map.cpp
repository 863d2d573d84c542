#include "hfgrid/chip/array_map.h"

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
}  // namespace hfgrid
