// Successive goal expansion through the chip's operations (complete.h).
#include "hfgrid/chip/complete.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "hfgrid/chip/array_map.h"
#include "hfgrid/core/error.h"
#include "hfgrid/core/grid_algorithms.h"

namespace hfgrid {

namespace {

std::size_t uz(Index i) { return static_cast<std::size_t>(i); }

/// The settle of an array image: the fixed length, or the driver's bound times the margin.
std::uint64_t image_settle_cycles(const std::vector<CellKind>& cells, const ChipInfo& info,
                                  const ChipFieldParams& fp) {
  if (fp.settle_cycles) return fp.settle_cycles;
  return settle_cycles_for(settle_bound(cells, info.width, info.height, fp.spec, info.adc_bits, fp.error_lsb),
                           0, fp.settle_margin);
}

}  // namespace

std::vector<Index> CompleteResult::path(Index cell) const {
  std::vector<Index> out;
  if (cell < 0 || uz(cell) >= round_of_cell.size() || round_of_cell[uz(cell)] < 0) return out;
  // At most every cell once: the steps cannot cycle (complete.h), the bound only guards a
  // result that was edited by hand.
  for (Index c = cell; c >= 0 && out.size() <= round_of_cell.size(); c = next_cell[uz(c)]) out.push_back(c);
  return out;
}

CompleteResult complete_field(ChipDriver& drv, const Grid& map, const CompleteParams& p) {
  const ChipInfo& info = drv.info();
  check_fits_array(map, info.width, info.height, "--map");
  if (!(p.field.settle_margin >= 1.0)) throw InputError("--settle-margin: must be >= 1");
  for (Index c = 0; c < map.size(); ++c)
    if (map[c] == CellKind::NeumannObstacle)
      throw InputError(
          "--complete: needs Dirichlet obstacles (a Neumann dead end is flat: one code over the "
          "whole pocket, so a round resolves one layer of it; docs/chip-driver.md)");
  const std::vector<Index> goals = cells_of_kind(map, CellKind::Goal);
  if (goals.empty()) throw InputError("--complete: the map has no goal");
  const Index w = map.shape().extent(0), h = map.shape().extent(1), n = map.size();
  const auto clock = [&] { return p.clock_cycles ? p.clock_cycles() : std::uint64_t{0}; };

  CompleteResult res;
  res.round_of_cell.assign(uz(n), -1);
  res.next_cell.assign(uz(n), -1);
  for (Index g : goals) res.round_of_cell[uz(g)] = 0;
  const std::vector<char> reach = reachable_from(map, goals);
  std::vector<Index> open;  // reachable free cells not resolved yet
  for (Index c = 0; c < n; ++c)
    if (reach[uz(c)] && map[c] != CellKind::Goal) open.push_back(c);
  res.reachable = static_cast<Index>(open.size());

  Grid image_map = map;  // the map with every resolved cell a Goal cell
  const std::uint64_t t_start = clock();
  const std::uint32_t top = info.top_code();
  std::vector<std::uint32_t> code(uz(n), top);
  for (int round = 1; !open.empty(); ++round) {
    CompleteRound rr;
    const std::uint64_t t0 = clock();
    const std::vector<CellKind> cells = place_on_array(image_map, info.width, info.height);
    rr.words_written = drv.program(cells);
    rr.program_cycles = clock() - t0;
    rr.settle_cycles = image_settle_cycles(cells, info, p.field);
    drv.settle(rr.settle_cycles);
    // The band: the bounding box of the cells still open (their steps need only their own codes
    // and those of open neighbours; a resolved neighbour is a goal of this round).
    Index x0 = w, y0 = h, x1 = -1, y1 = -1;
    for (Index c : open) {
      x0 = std::min(x0, c % w), x1 = std::max(x1, c % w);
      y0 = std::min(y0, c / w), y1 = std::max(y1, c / w);
    }
    rr.band_x0 = static_cast<unsigned>(x0), rr.band_y0 = static_cast<unsigned>(y0);
    rr.band_x1 = static_cast<unsigned>(x1), rr.band_y1 = static_cast<unsigned>(y1);
    const std::uint64_t t1 = clock();
    const std::vector<std::uint32_t> band = drv.burst(rr.band_x0, rr.band_y0, rr.band_x1, rr.band_y1);
    rr.readout_cycles = clock() - t1;
    std::size_t k = 0;
    for (Index y = y0; y <= y1; ++y)
      for (Index x = x0; x <= x1; ++x) code[uz(x + w * y)] = band[k++];

    // The steps of this snapshot, lowest code first: a step goes to a strictly lower code, so
    // its target has been decided before the cell itself.
    std::vector<Index> order = open;
    std::stable_sort(order.begin(), order.end(), [&](Index a, Index b) { return code[uz(a)] < code[uz(b)]; });
    std::vector<char> now(uz(n), 0);  // resolved in this round
    for (Index c : order) {
      Index step = -1;
      std::uint32_t best = code[uz(c)];
      bool to_goal = false;
      for (int a = 0; a < 2 && !to_goal; ++a)
        for (int d = -1; d <= 1 && !to_goal; d += 2) {
          const Index nb = map.shape().neighbor(c, a, d);
          if (nb < 0 || is_blocked(map[nb])) continue;
          if (res.round_of_cell[uz(nb)] >= 0) {
            step = nb, to_goal = true;  // a goal of this round's image
          } else if (code[uz(nb)] < best) {
            best = code[uz(nb)], step = nb;
          }
        }
      if (step >= 0 && (to_goal || now[uz(step)])) {
        now[uz(c)] = 1;
        res.next_cell[uz(c)] = step;
      }
    }
    std::vector<Index> still;
    for (Index c : open) {
      if (now[uz(c)]) {
        res.round_of_cell[uz(c)] = round;
        image_map[c] = CellKind::Goal;
        ++rr.resolved;
      } else {
        still.push_back(c);
      }
    }
    res.rounds.push_back(rr);
    res.settle_cycles += rr.settle_cycles;
    res.words_written += rr.words_written;
    if (rr.resolved == 0) break;  // cannot happen while cells are open (complete.h); a guard
    open = std::move(still);
  }
  res.resolved = res.reachable - static_cast<Index>(open.size());
  res.validity_percent = res.reachable == 0
                             ? 100.0
                             : 100.0 * static_cast<double>(res.resolved) / static_cast<double>(res.reachable);
  res.chip_cycles = clock() - t_start;
  res.chip_time_s = static_cast<double>(res.chip_cycles) / p.field.spec.clock_hz;
  return res;
}

std::vector<CompleteDescent> descend_complete(ChipDriver& drv, const Grid& map, const CompleteResult& res,
                                              const CompleteParams& p, const std::vector<Index>& starts) {
  const ChipInfo& info = drv.info();
  check_fits_array(map, info.width, info.height, "--map");
  const Index n = map.size(), w = map.shape().extent(0), h = map.shape().extent(1);
  if (res.round_of_cell.size() != uz(n)) throw InputError("descend_complete: the result is of another map");
  std::vector<CompleteDescent> out(starts.size());
  for (std::size_t i = 0; i < starts.size(); ++i) {
    const Index s0 = starts[i];
    if (s0 < 0 || s0 >= n || res.round_of_cell[uz(s0)] < 0)
      throw InputError("--start: cell " + std::to_string(s0) + " is not resolved by the complete field");
    out[i].cells.push_back(s0);
  }
  const auto round_of = [&](Index c) { return res.round_of_cell[uz(c)]; };
  for (int r = static_cast<int>(res.rounds.size()); r >= 1; --r) {
    bool any = false;
    for (const auto& d : out) any = any || round_of(d.cells.back()) == r;
    if (!any) continue;
    Grid image = map;
    for (Index c = 0; c < n; ++c)
      if (round_of(c) >= 0 && round_of(c) < r) image[c] = CellKind::Goal;
    const std::vector<CellKind> cells = place_on_array(image, info.width, info.height);
    drv.program(cells);
    const std::uint64_t settle = image_settle_cycles(cells, info, p.field);
    drv.settle(settle);
    for (auto& d : out) {
      std::vector<char> seen(uz(n), 0);
      bool unit = true;
      while (round_of(d.cells.back()) == r) {
        const Index cur = d.cells.back();
        seen[uz(cur)] = 1;
        Index next = -1;
        if (unit) {
          const DescentStep st = drv.descend(array_node(map, cur, info.width));
          if (st.lower) {
            const Index nx = static_cast<Index>(st.next % info.width),
                        ny = static_cast<Index>(st.next / info.width);
            if (nx < w && ny < h) {
              const Index c = nx + w * ny;
              if (!is_blocked(map[c]) && round_of(c) >= 0 && round_of(c) <= r && !seen[uz(c)]) next = c;
            }
          }
          if (next >= 0)
            ++d.unit_steps;
          else
            unit = false;
        }
        if (next < 0) {
          next = res.next_cell[uz(cur)];
          ++d.snapshot_steps;
        }
        d.cells.push_back(next);
      }
    }
  }
  return out;
}

}  // namespace hfgrid
