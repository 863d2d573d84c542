// The map generator: random density within statistical bounds and reproducible from the
// documented rule; mazes checked by breadth-first search (connected; a serpentine's path as long
// as its corridors make it, derived by hand; a perfect maze is a tree).
#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <random>

#include "hfgrid/core/map_generator.h"
#include "io_test_util.h"

namespace hfgrid {
namespace {

using test::expect_input_error;

/// BFS distances (2n-neighbourhood, no wrap) over the free cells from `start`; -1 unreachable.
std::vector<Index> bfs(const Grid& g, Index start) {
  std::vector<Index> d(static_cast<std::size_t>(g.size()), -1);
  std::deque<Index> q{start};
  d[static_cast<std::size_t>(start)] = 0;
  while (!q.empty()) {
    const Index c = q.front();
    q.pop_front();
    const Coord x = g.shape().coord(c);
    for (int a = 0; a < g.dims(); ++a)
      for (int dir : {-1, 1}) {
        Coord y = x;
        y[static_cast<std::size_t>(a)] += dir;
        if (!g.shape().contains(y)) continue;
        const Index n = g.shape().index(y);
        if (g[n] != CellKind::Free || d[static_cast<std::size_t>(n)] >= 0) continue;
        d[static_cast<std::size_t>(n)] = d[static_cast<std::size_t>(c)] + 1;
        q.push_back(n);
      }
  }
  return d;
}

struct MazeStats {
  Index free = 0, reached = 0, max_distance = 0, edges = 0, max_degree = 0;
};

MazeStats stats(const Grid& g) {
  MazeStats s;
  s.free = g.count(CellKind::Free);
  EXPECT_EQ(g[0], CellKind::Free);
  const auto d = bfs(g, 0);
  for (Index i = 0; i < g.size(); ++i) {
    if (g[i] != CellKind::Free) continue;
    if (d[static_cast<std::size_t>(i)] >= 0) ++s.reached;
    s.max_distance = std::max(s.max_distance, d[static_cast<std::size_t>(i)]);
    Index degree = 0;
    const Coord x = g.shape().coord(i);
    for (int a = 0; a < g.dims(); ++a)
      for (int dir : {-1, 1}) {
        Coord y = x;
        y[static_cast<std::size_t>(a)] += dir;
        if (g.shape().contains(y) && g.at(y) == CellKind::Free) ++degree;
      }
    s.edges += degree;
    s.max_degree = std::max(s.max_degree, degree);
  }
  s.edges /= 2;
  return s;
}

TEST(MapGenerator, Empty) {
  const Grid g = generate_empty({4, 3, 2});
  EXPECT_EQ(g.shape().extents(), (std::vector<Index>{4, 3, 2}));
  EXPECT_EQ(g.count(CellKind::Free), 24);
  EXPECT_FALSE(g.shape().periodic(0));
  expect_input_error([] { (void)generate_empty({4, 0}); }, {"positive"});
}

TEST(MapGenerator, RandomDensityWithinBounds) {
  for (const auto& [ext, density] : {std::pair{std::vector<Index>{200, 200}, 0.2},
                                     {{30, 30, 30}, 0.35},
                                     {{1000}, 0.5},
                                     {{6, 6, 6, 6, 6}, 0.1}}) {
    const Grid g = generate_random(ext, density, 42);
    const double n = static_cast<double>(g.size());
    const double blocked = static_cast<double>(g.count(CellKind::DirichletObstacle));
    // Binomial(n, p): 5 standard deviations.
    const double sd = std::sqrt(n * density * (1 - density));
    EXPECT_NEAR(blocked, n * density, 5 * sd) << g.shape().to_string();
    EXPECT_EQ(g.count(CellKind::Free) + g.count(CellKind::DirichletObstacle), g.size());
  }
  EXPECT_EQ(generate_random({50, 50}, 0.0, 1).count(CellKind::DirichletObstacle), 0);
  EXPECT_EQ(generate_random({50, 50}, 1.0, 1).count(CellKind::DirichletObstacle), 2500);
}

TEST(MapGenerator, RandomStreamIsTheDocumentedOne) {
  // Recomputed from the rule in map_generator.h with the standard engine alone.
  const Grid g = generate_random({64, 32}, 0.3, 12345);
  std::mt19937_64 rng(12345);
  for (Index i = 0; i < g.size(); ++i) {
    const double u = static_cast<double>(rng() >> 11) * std::ldexp(1.0, -53);
    ASSERT_EQ(g[i], u < 0.3 ? CellKind::DirichletObstacle : CellKind::Free) << i;
  }
  EXPECT_EQ(generate_random({64, 32}, 0.3, 12345), g);
  EXPECT_NE(generate_random({64, 32}, 0.3, 12346), g);
  // The engine itself is the standard's: its 10000th output from the default seed ([rand.predef]).
  std::mt19937_64 standard;
  standard.discard(9999);
  EXPECT_EQ(standard(), 9981545732273789042ULL);
}

TEST(MapGenerator, RandomRejectsBadArguments) {
  expect_input_error([] { (void)generate_random({4, 4}, -0.1, 1); }, {"density"});
  expect_input_error([] { (void)generate_random({4, 4}, 1.5, 1); }, {"density"});
  expect_input_error([] { (void)generate_random({4, 4}, std::nan(""), 1); }, {"density"});
  expect_input_error([] { (void)generate_random({}, 0.5, 1); }, {"no axes"});
}

TEST(MapGenerator, SerpentineWidthOneIsOneHamiltonianPath) {
  // 11 x 9: 6 x 5 rooms, 29 passages: every free cell on one path from (0,0).
  const Grid g = generate_maze({11, 9}, 1);
  const MazeStats s = stats(g);
  EXPECT_EQ(s.free, 30 + 29);
  EXPECT_EQ(s.reached, s.free);
  EXPECT_EQ(s.max_distance, s.free - 1);
  EXPECT_LE(s.max_degree, 2);
  EXPECT_EQ(s.edges, s.free - 1);
  // 3-D: 7^3 with 4^3 rooms.
  const Grid h = generate_maze({7, 7, 7}, 1);
  const MazeStats t = stats(h);
  EXPECT_EQ(t.free, 64 + 63);
  EXPECT_EQ(t.reached, t.free);
  EXPECT_EQ(t.max_distance, t.free - 1);
  EXPECT_LE(t.max_degree, 2);
}

TEST(MapGenerator, SerpentineCorridorsAndPathLength) {
  // 23 x 17, width 3: 6 x 4 rooms; corridors of rows [4k, 4k + 3), walls at rows 3, 7, 11 with
  // 3-wide openings alternately at the right (x 20..22) and left (x 0..2) end; rows 15, 16 are
  // left over and blocked.
  const Index W = 23, H = 17, w = 3;
  const Grid g = generate_maze({W, H}, w);
  for (Index y = 0; y < H; ++y)
    for (Index x = 0; x < W; ++x) {
      CellKind want = CellKind::Free;
      if (y >= 15) {
        want = CellKind::DirichletObstacle;
      } else if (y % 4 == 3) {
        const Index wall = y / 4;
        const bool opening = wall % 2 == 0 ? x >= W - w : x < w;
        want = opening ? CellKind::Free : CellKind::DirichletObstacle;
      }
      ASSERT_EQ(g.at(Coord{x, y}), want) << x << "," << y;
    }
  // The geodesic from (0,0) to the far end (0, 14): to the first opening (W - w, w) takes W
  // steps; each wall-to-wall leg (W - 2w + 1) across plus (w + 1) down; from the last opening
  // to (0, 14) W again: W + 2 (W - w + 2) + W = 90.
  const MazeStats s = stats(g);
  EXPECT_EQ(s.reached, s.free);
  EXPECT_EQ(s.max_distance, W + 2 * (W - w + 2) + W);
  EXPECT_EQ(bfs(g, 0)[static_cast<std::size_t>(g.shape().index(Coord{0, 14}))], 90);
}

TEST(MapGenerator, RandomMazeIsASpanningTree) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const Grid g = generate_maze({21, 15}, 1, seed, MazeStyle::Random);
    const MazeStats s = stats(g);
    EXPECT_EQ(s.free, 88 + 87);  // 11 x 8 rooms and a spanning tree's 87 passages
    EXPECT_EQ(s.reached, s.free);
    EXPECT_EQ(s.edges, s.free - 1);  // a tree: one path between any two cells
    EXPECT_EQ(generate_maze({21, 15}, 1, seed, MazeStyle::Random), g);
  }
  EXPECT_NE(generate_maze({21, 15}, 1, 1, MazeStyle::Random),
            generate_maze({21, 15}, 1, 2, MazeStyle::Random));
  const Grid h = generate_maze({9, 9, 9}, 1, 7, MazeStyle::Random);
  const MazeStats t = stats(h);
  EXPECT_EQ(t.reached, t.free);
  EXPECT_EQ(t.edges, t.free - 1);
  const Grid wide = generate_maze({40, 30}, 4, 9, MazeStyle::Random);
  const MazeStats u = stats(wide);
  EXPECT_EQ(u.reached, u.free);
  EXPECT_EQ(u.free, 8 * 6 * 16 + 47 * 4);  // 8 x 6 rooms of 16 cells, 47 passages of 4 cells
}

TEST(MapGenerator, MazeRejectsBadArguments) {
  expect_input_error([] { (void)generate_maze({10, 10}, 0); }, {"corridor width 0"});
  expect_input_error([] { (void)generate_maze({10, 4}, 5); }, {"does not fit axis 1"});
  expect_input_error([] { (void)generate_maze({3, 3}, 3); }, {"at least two"});
  expect_input_error([] { (void)generate_maze({10, 0}, 1); }, {"positive"});
}

TEST(MapEdit, BoxesChangeExactlyTheCellsInsideThem) {
  Grid g = generate_random({9, 7, 3}, 0.4, 5);
  g[0] = CellKind::Goal;
  g[1] = CellKind::Source;
  const Grid before = g;
  const GridBox box = parse_grid_box("0:4,2:6,1:2", g.shape(), "--clear-box");
  const Index cleared = fill_grid_box(g, box, CellKind::Free);
  Index expect = 0;
  for (Index c = 0; c < g.size(); ++c) {
    const Coord q = g.shape().coord(c);
    const bool inside = q[0] <= 4 && q[1] >= 2 && q[1] <= 6 && q[2] >= 1 && q[2] <= 2;
    const bool changes = inside && is_blocked(before[c]) && before[c] != CellKind::Source;
    expect += changes;
    EXPECT_EQ(g[c], changes ? CellKind::Free : before[c]) << format_coord(q);
  }
  EXPECT_EQ(cleared, expect);
  const Index blocked =
      fill_grid_box(g, parse_grid_box("0:8,0:0,0:0", g.shape(), "--block-box"), CellKind::DirichletObstacle);
  for (Index x = 1; x < 9; ++x) EXPECT_TRUE(is_blocked(g.at(Coord{x, 0, 0})));
  EXPECT_EQ(g.at(Coord{0, 0, 0}), CellKind::Goal);  // goals stay
  EXPECT_GT(blocked, 0);
  expect_input_error([&] { (void)parse_grid_box("0:4,2:6", g.shape(), "--clear-box"); },
                     {"--clear-box", "2 ranges"});
  expect_input_error([&] { (void)parse_grid_box("0:9,0:1,0:1", g.shape(), "--clear-box"); },
                     {"outside 0..8"});
  expect_input_error([&] { (void)parse_grid_box("a:b,0:1,0:1", g.shape(), "--clear-box"); }, {"integers"});
}

}  // namespace
}  // namespace hfgrid
