#include "hfgrid/chip/field_source.h"

#include <cmath>

#include "hfgrid/chip/array_map.h"
#include "hfgrid/core/error.h"
#include "hfgrid/core/grid_algorithms.h"

namespace hfgrid {

Streamline ChipDescentPath::as_streamline(const GridShape& shape) const {
  Streamline s;
  s.reached = reached;
  s.reason = reason;
  s.escapes = escapes;
  s.steps = steps;
  s.length_cells = length_cells;
  s.dims = 2;
  for (Index c : cells) {
    const Coord p = shape.coord(c);
    s.points.push_back(static_cast<double>(p[0]));
    s.points.push_back(static_cast<double>(p[1]));
  }
  return s;
}

ChipFieldSource::ChipFieldSource(ChipDriver& driver, ChipFieldParams params)
    : driver_(driver), params_(params) {
  if (!(params_.settle_margin >= 1.0)) throw InputError("chip field: settle_margin must be >= 1");
}

ChipReadout ChipFieldSource::settle_and_read(const Grid& grid, CellKind obstacle) {
  const ChipInfo& info = driver_.info();
  check_fits_array(grid, info.width, info.height, "chip");
  if (grid.count(CellKind::Goal) == 0) throw InputError("chip: no goal cell (a settle needs one)");
  if (obstacle == CellKind::NeumannObstacle && !info.neumann)
    throw InputError("chip: this chip has no Neumann cells (CAPS_FEATURES.NEUMANN = 0)");
  Grid g = grid;
  g.set_obstacle_kind(obstacle);
  const std::vector<CellKind> cells = place_on_array(g, info.width, info.height);
  ChipReadout r;
  r.obstacle = obstacle;
  r.bound = settle_bound(cells, info.width, info.height, params_.spec, info.adc_bits, params_.error_lsb);
  r.settle_cycles = settle_cycles_for(r.bound, params_.settle_cycles, params_.settle_margin);
  driver_.program(cells);
  driver_.settle(r.settle_cycles);
  const auto mw = static_cast<unsigned>(grid.shape().extent(0)),
             mh = static_cast<unsigned>(grid.shape().extent(1));
  r.codes = driver_.burst(0, 0, mw - 1, mh - 1);
  return r;
}

std::vector<Wide> ChipFieldSource::codes_to_u(const Grid& grid, const std::vector<std::uint32_t>& codes,
                                              unsigned adc_bits) {
  if (static_cast<Index>(codes.size()) != grid.size())
    throw InputError("chip field: " + std::to_string(codes.size()) + " codes for " +
                     std::to_string(grid.size()) + " cells");
  const double full = std::ldexp(1.0, static_cast<int>(adc_bits));
  std::vector<Wide> u(codes.size());
  for (Index c = 0; c < grid.size(); ++c) {
    const CellKind k = grid[c];
    if (k == CellKind::Goal)
      u[static_cast<std::size_t>(c)] = Wide::from_double(1.0);
    else if (!is_blocked(k))  // the code's midpoint: phi in [c, c + 1) / 2^B
      u[static_cast<std::size_t>(c)] =
          Wide::from_double(1.0 - (static_cast<double>(codes[static_cast<std::size_t>(c)]) + 0.5) / full);
  }
  return u;
}

Index ChipFieldSource::top_plateau_cells(const Grid& grid, const std::vector<std::uint32_t>& codes,
                                         Index cell, unsigned adc_bits, Index limit) {
  const std::uint32_t top = (1u << adc_bits) - 1u;
  auto at_top = [&](Index c) {
    return grid[c] != CellKind::Goal && codes[static_cast<std::size_t>(c)] >= top;
  };
  if (!at_top(cell)) return 0;
  const NearestTarget r = nearest_target(
      grid.shape(), cell, [&](Index c) { return !is_blocked(grid[c]) && at_top(c); },
      [&](Index c) { return !is_blocked(grid[c]) && !at_top(c); }, limit);
  return r.cell >= 0 ? r.expanded : limit + 1;
}

PlanningField ChipFieldSource::make_field(const Grid& grid, BoundaryMix mix, double k,
                                          const std::vector<ChipReadout>& rd, unsigned adc_bits) {
  if (mix == BoundaryMix::Mixed) {
    if (rd.size() != 2 || rd[0].obstacle != CellKind::DirichletObstacle ||
        rd[1].obstacle != CellKind::NeumannObstacle)
      throw Error("chip field: a mixed field needs a Dirichlet and a Neumann readout");
    return PlanningField::from_components(grid, codes_to_u(grid, rd[0].codes, adc_bits),
                                          codes_to_u(grid, rd[1].codes, adc_bits), k);
  }
  if (rd.size() != 1) throw Error("chip field: one readout expected");
  return PlanningField::from_values(grid, codes_to_u(grid, rd[0].codes, adc_bits),
                                    rd[0].obstacle == CellKind::NeumannObstacle);
}

PlanningField ChipFieldSource::field(const Grid& grid, BoundaryMix mix, double k) {
  readouts_.clear();
  if (mix == BoundaryMix::Given)
    throw InputError("chip: --bc given is not supported (one obstacle kind per settle)");
  if (!(k >= 0.0 && k <= 1.0)) throw InputError("--k: must lie in [0, 1], got " + std::to_string(k));
  if (mix != BoundaryMix::Neumann) readouts_.push_back(settle_and_read(grid, CellKind::DirichletObstacle));
  if (mix != BoundaryMix::Dirichlet) readouts_.push_back(settle_and_read(grid, CellKind::NeumannObstacle));
  return make_field(grid, mix, k, readouts_, driver_.info().adc_bits);
}

ChipDescentPath ChipFieldSource::follow_descent(const Grid& grid, const ChipReadout& readout,
                                                const Coord& start, Index max_steps) {
  const ChipInfo& info = driver_.info();
  check_fits_array(grid, info.width, info.height, "chip");
  if (!grid.shape().contains(start))
    throw InputError("--start " + format_coord(start) + ": outside the grid " + grid.shape().to_string());
  const Index s0 = grid.shape().index(start);
  if (is_blocked(grid[s0])) throw InputError("--start " + format_coord(start) + ": in an obstacle");
  const Index mw = grid.shape().extent(0);
  const std::uint32_t top = info.top_code();
  if (max_steps <= 0) max_steps = 4 * grid.size();
  ChipDescentPath p;
  p.cells.push_back(s0);
  Index cur = s0;
  auto add = [&](Index c) {
    p.cells.push_back(c);
    p.length_cells += 1.0;  // face neighbours: one cell apart
  };
  auto code = [&](Index c) { return readout.codes[static_cast<std::size_t>(c)]; };
  while (true) {
    if (p.steps >= max_steps) {
      p.reason = "no goal within " + std::to_string(max_steps) + " descent steps";
      return p;
    }
    const DescentStep st = driver_.descend(array_node(grid, cur, info.width));
    ++p.steps;
    if (st.at_goal) {
      p.reached = true;
      p.reason = "reached";
      return p;
    }
    if (st.lower) {
      const Index nx = st.next % info.width, ny = st.next / info.width;
      if (nx >= mw || ny >= grid.shape().extent(1))
        throw ChipBusError(
            "chip: the descent unit chose node " + std::to_string(st.next) + " outside the map", 0, 0);
      cur = nx + mw * ny;
      add(cur);
      continue;
    }
    if (st.none) {
      p.reason = "the descent unit finds no enterable neighbour at " + format_coord(grid.shape().coord(cur));
      return p;
    }
    // a plateau: no neighbour strictly lower. At the top code the field carries no information:
    // the search may cross at most plateau_search_cells cells there (header comment).
    const bool top_plateau = st.centre_code >= top;
    const Index limit = top_plateau ? params_.plateau_search_cells : grid.size();
    // neighbourhood search (paper §3): BFS over the plateau of the centre's code for a lower cell
    // or a goal, expanding the start and at most `limit` plateau cells beyond it
    ++p.escapes;
    const std::uint32_t level = st.centre_code;
    const NearestTarget r = nearest_target(
        grid.shape(), cur, [&](Index c) { return !is_blocked(grid[c]) && code(c) == level; },
        [&](Index c) { return !is_blocked(grid[c]) && (grid[c] == CellKind::Goal || code(c) < level); },
        limit + 1);
    const Index found = r.cell;
    if (found < 0 && top_plateau) {
      p.saturated = true;
      p.reason = "1 - phi below one LSB at " + format_coord(grid.shape().coord(cur)) + " (top code " +
                 std::to_string(top) + " over more than " + std::to_string(limit) + " cells): no descent";
      return p;
    }
    if (found < 0) {
      p.reason = "plateau of code " + std::to_string(level) + " at " + format_coord(grid.shape().coord(cur)) +
                 " has no lower cell around it";
      return p;
    }
    for (Index c : r.route) add(c);
    cur = found;
    if (grid[cur] == CellKind::Goal) {
      p.reached = true;
      p.reason = "reached";
      return p;
    }
  }
}

}  // namespace hfgrid
