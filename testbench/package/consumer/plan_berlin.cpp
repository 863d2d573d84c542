// A user's program against the installed hfgrid (testbench/package): plans MovingAI scenarios on a
// shipped street map through hfgrid::plan_paths and checks every answer against the map read here,
// without hfgrid: the path starts at the start, ends in the goal cell, stays in free cells, moves
// less than a cell per step, and is at least as long as the straight line; a scenario hfgrid calls
// unreachable must be unreachable by this file's own breadth-first search.
//   plan_berlin MAP SCEN COUNT     exit 0 when every check holds
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <queue>
#include <sstream>
#include <string>
#include <vector>

#include "hfgrid/core/map_io.h"
#include "hfgrid/planner/plan_request.h"

namespace {

// The MovingAI map format (Sturtevant 2012): header lines, then `height` rows of `width` glyphs;
// '.', 'G' and 'S' are passable.
struct TextMap {
  long width = 0, height = 0;
  std::vector<std::string> rows;
  bool free(long x, long y) const {
    if (x < 0 || y < 0 || x >= width || y >= height) return false;
    const char c = rows[static_cast<std::size_t>(y)][static_cast<std::size_t>(x)];
    return c == '.' || c == 'G' || c == 'S';
  }
};

TextMap read_text_map(const std::string& path) {
  std::ifstream in(path);
  TextMap m;
  std::string word;
  while (in >> word && word != "map") {
    if (word == "height") in >> m.height;
    if (word == "width") in >> m.width;
  }
  std::string row;
  std::getline(in, row);
  while (static_cast<long>(m.rows.size()) < m.height && std::getline(in, row)) m.rows.push_back(row);
  if (m.width <= 0 || static_cast<long>(m.rows.size()) != m.height)
    throw std::runtime_error("bad map " + path);
  return m;
}

// 4-connected reachability (a harmonic field's cells are 4-neighbours).
bool connected(const TextMap& m, long sx, long sy, long gx, long gy) {
  std::vector<char> seen(static_cast<std::size_t>(m.width * m.height), 0);
  std::queue<std::pair<long, long>> q;
  q.push({sx, sy});
  seen[static_cast<std::size_t>(sy * m.width + sx)] = 1;
  while (!q.empty()) {
    const auto [x, y] = q.front();
    q.pop();
    if (x == gx && y == gy) return true;
    const long dx[] = {1, -1, 0, 0}, dy[] = {0, 0, 1, -1};
    for (int d = 0; d < 4; ++d) {
      const long nx = x + dx[d], ny = y + dy[d];
      if (!m.free(nx, ny) || seen[static_cast<std::size_t>(ny * m.width + nx)]) continue;
      seen[static_cast<std::size_t>(ny * m.width + nx)] = 1;
      q.push({nx, ny});
    }
  }
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::cerr << "usage: plan_berlin MAP SCEN COUNT\n";
    return 2;
  }
  const std::string map_path = argv[1], scen_path = argv[2];
  const long count = std::stol(argv[3]);
  const TextMap text = read_text_map(map_path);
  const auto scenarios = hfgrid::read_scenarios_for(scen_path, map_path);
  hfgrid::PlanRequest req;
  req.grid = hfgrid::load_map(map_path);
  const long n = std::min<long>(count, static_cast<long>(scenarios.size()));
  // Every scenario of the one goal the first names, so one field serves them all (one request).
  req.goals = {scenarios.front().goal};
  for (long i = 0; i < n; ++i) req.starts.push_back(scenarios[static_cast<std::size_t>(i)].start);
  const hfgrid::PlanResponse res = hfgrid::plan_paths(req);
  const long gx = req.goals[0][0], gy = req.goals[0][1];
  int bad = 0;
  for (long i = 0; i < n; ++i) {
    const auto& r = res.results[static_cast<std::size_t>(i)];
    const long sx = req.starts[static_cast<std::size_t>(i)][0],
               sy = req.starts[static_cast<std::size_t>(i)][1];
    const bool reachable = connected(text, sx, sy, gx, gy);
    std::ostringstream why;
    if (r.reachable != reachable) why << "reachable " << r.reachable << " but BFS says " << reachable;
    if (reachable && !r.reached) why << "not reached: " << r.reason;
    if (reachable && r.reached) {
      const auto& p = r.path.points;
      const std::size_t pts = p.size() / 2;
      if (pts < 1 || p[0] != static_cast<double>(sx) || p[1] != static_cast<double>(sy))
        why << "does not start at the start; ";
      // cell centres at integers: a point is in cell round(x), round(y)
      const auto cell = [](double v) { return static_cast<long>(std::lround(v)); };
      if (pts >= 1 && (cell(p[2 * pts - 2]) != gx || cell(p[2 * pts - 1]) != gy))
        why << "does not end in the goal cell; ";
      for (std::size_t k = 0; k < pts; ++k)
        if (!text.free(cell(p[2 * k]), cell(p[2 * k + 1]))) {
          why << "point " << k << " in a blocked cell; ";
          break;
        }
      for (std::size_t k = 1; k < pts; ++k)
        if (std::hypot(p[2 * k] - p[2 * k - 2], p[2 * k + 1] - p[2 * k - 1]) > 1.0) {
          why << "step " << k << " longer than a cell; ";
          break;
        }
      const double straight = std::hypot(static_cast<double>(gx - sx), static_cast<double>(gy - sy));
      if (r.path.length_cells + 1e-9 < straight - 1.0) why << "shorter than the straight line; ";
    }
    if (!why.str().empty()) {
      std::cerr << "scenario " << i << " (" << sx << "," << sy << "): " << why.str() << "\n";
      ++bad;
    }
  }
  std::printf("plan_berlin: %ld starts to goal %ld,%ld, %d failed checks\n", n, gx, gy, bad);
  return bad == 0 ? 0 : 1;
}
