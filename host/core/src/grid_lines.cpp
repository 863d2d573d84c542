#include "hfgrid/core/grid_lines.h"

#include <algorithm>

namespace hfgrid {

namespace {
std::size_t uz(Index i) { return static_cast<std::size_t>(i); }
}  // namespace

GridLines GridLines::make(int n, const std::array<Index, kMaxDims>& e,
                          const std::array<bool, kMaxDims>& per) {
  GridLines g;
  g.n = n;
  Index size = 1;
  for (int a = 0; a < n; ++a) {
    g.s[uz(a)] = size;
    size *= e[uz(a)];
  }
  g.cells = size;
  g.e0 = e[0];
  g.lines = size / g.e0;
  const std::size_t na = uz(std::max(n - 1, 0));
  g.plus.assign(uz(g.lines) * na, kNone);
  g.minus.assign(uz(g.lines) * na, kNone);
  g.parity.assign(uz(g.lines), 0);
  g.odd_seam.assign(uz(g.lines), 0);
  for (Index L = 0; L < g.lines; ++L) {
    const Index base = L * g.e0;
    Index parity = 0;
    for (int a = 1; a < n; ++a) {
      const Index ea = e[uz(a)], sa = g.s[uz(a)], xa = (base / sa) % ea;
      parity += xa;
      if (per[uz(a)] && ea > 1 && ea % 2 == 1 && xa == ea - 1) g.odd_seam[uz(L)] = 1;
      Index plus = kNone, minus = kNone;
      if (ea > 1) {
        if (xa + 1 < ea)
          plus = base + sa;
        else if (per[uz(a)])
          plus = base - (ea - 1) * sa;
        if (xa >= 1)
          minus = base - sa;
        else if (per[uz(a)])
          minus = base + (ea - 1) * sa;
      }
      g.plus[uz(L) * na + uz(a - 1)] = plus;
      g.minus[uz(L) * na + uz(a - 1)] = minus;
    }
    g.parity[uz(L)] = static_cast<std::uint8_t>(parity & 1);
    g.any_odd_seam = g.any_odd_seam || g.odd_seam[uz(L)];
  }
  return g;
}

}  // namespace hfgrid
