// Grid algorithms of the core (grid_algorithms.h, hash.h) against independent references: a
// union-find over explicit neighbour pairs for components, the components for reachability,
// relaxation to a fixed point for distances and the nearest target, the rules' definitions
// evaluated cell by cell in floating point for the downscalers, and the published FNV-1a 64 test
// vectors.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "hfgrid/core/error.h"
#include "hfgrid/core/grid_algorithms.h"
#include "hfgrid/core/hash.h"
#include "hfgrid/core/map_generator.h"

namespace hfgrid {
namespace {

// Union-find over the cells of `g`, joining each free cell with its free neighbour one step up
// each axis, wrapped by hand on periodic axes (written from the coordinates, not GridShape::neighbor).
std::vector<Index> union_find_roots(const Grid& g) {
  const GridShape& s = g.shape();
  std::vector<Index> parent(static_cast<std::size_t>(g.size()));
  std::iota(parent.begin(), parent.end(), Index{0});
  auto find = [&](Index a) {
    while (parent[static_cast<std::size_t>(a)] != a)
      a = parent[static_cast<std::size_t>(a)] =
          parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(a)])];
    return a;
  };
  for (Index c = 0; c < g.size(); ++c) {
    if (is_blocked(g[c])) continue;
    for (int axis = 0; axis < s.dims(); ++axis) {
      Coord x = s.coord(c);
      x[static_cast<std::size_t>(axis)] += 1;
      if (x[static_cast<std::size_t>(axis)] == s.extent(axis)) {
        if (!s.periodic(axis)) continue;
        x[static_cast<std::size_t>(axis)] = 0;
      }
      const Index nb = s.index(x);
      if (!is_blocked(g[nb])) parent[static_cast<std::size_t>(find(c))] = find(nb);
    }
  }
  std::vector<Index> root(static_cast<std::size_t>(g.size()), -1);
  for (Index c = 0; c < g.size(); ++c)
    if (!is_blocked(g[c])) root[static_cast<std::size_t>(c)] = find(c);
  return root;
}

void expect_same_partition(const Grid& g) {
  const ComponentLabels lab = free_components(g);
  const std::vector<Index> root = union_find_roots(g);
  std::vector<Index> size(static_cast<std::size_t>(lab.count()), 0);
  for (Index a = 0; a < g.size(); ++a) {
    ASSERT_EQ(lab.of(a) < 0, root[static_cast<std::size_t>(a)] < 0) << a;
    if (lab.of(a) >= 0) ++size[static_cast<std::size_t>(lab.of(a))];
  }
  EXPECT_EQ(size, lab.size);
  // same partition: equal labels exactly where the roots are equal (checked against one
  // representative cell per label)
  std::vector<Index> rep(static_cast<std::size_t>(lab.count()), -1);
  for (Index a = 0; a < g.size(); ++a) {
    if (lab.of(a) < 0) continue;
    Index& r = rep[static_cast<std::size_t>(lab.of(a))];
    if (r < 0) r = a;
    EXPECT_EQ(root[static_cast<std::size_t>(a)], root[static_cast<std::size_t>(r)]);
  }
  for (std::size_t i = 0; i < rep.size(); ++i)
    for (std::size_t j = i + 1; j < rep.size(); ++j)
      EXPECT_NE(root[static_cast<std::size_t>(rep[i])], root[static_cast<std::size_t>(rep[j])]);
}

TEST(GridAlgorithms, ComponentsMatchUnionFindIn2DAnd3DWithPeriodicAxes) {
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    Grid g = generate_random({23, 17}, 0.42, seed);
    expect_same_partition(g);
    g.shape().set_periodic(0, true);
    expect_same_partition(g);
    g.shape().set_periodic(1, true);
    expect_same_partition(g);
  }
  Grid g3 = generate_random({7, 6, 5}, 0.45, 9);
  g3.shape().set_periodic(2, true);
  expect_same_partition(g3);
}

TEST(GridAlgorithms, ReachableFromSeedsIsTheUnionOfTheSeedsComponents) {
  const Grid g = generate_random({31, 29}, 0.35, 4);
  const ComponentLabels lab = free_components(g);
  std::vector<Index> seeds;
  for (Index c = 0; c < g.size() && seeds.size() < 3; c += 97)
    if (!is_blocked(g[c])) seeds.push_back(c);
  ASSERT_FALSE(seeds.empty());
  std::vector<Index> order;
  const std::vector<char> reach = reachable_from(
      g.shape(), seeds, [&](Index c) { return !is_blocked(g[c]); }, &order);
  for (Index c = 0; c < g.size(); ++c) {
    bool in = false;
    for (Index s : seeds) in |= lab.of(c) >= 0 && lab.of(c) == lab.of(s);
    EXPECT_EQ(reach[static_cast<std::size_t>(c)] != 0, in) << c;
  }
  EXPECT_EQ(order.front(), seeds.front());
  EXPECT_EQ(static_cast<Index>(order.size()), std::count(reach.begin(), reach.end(), 1));
  EXPECT_EQ(reachable_from(g, seeds), reach);
}

// The 2n face neighbours of `c`, written from the coordinates (periodic axes wrapped by hand).
std::vector<Index> hand_neighbours(const GridShape& s, Index c) {
  std::vector<Index> out;
  for (int axis = 0; axis < s.dims(); ++axis)
    for (Index step : {Index{-1}, Index{1}}) {
      Coord x = s.coord(c);
      Index& v = x[static_cast<std::size_t>(axis)];
      v += step;
      if (v < 0 || v == s.extent(axis)) {
        if (!s.periodic(axis)) continue;
        v = (v + s.extent(axis)) % s.extent(axis);
      }
      out.push_back(s.index(x));
    }
  return out;
}

// Distances by relaxation until nothing changes (Bellman-Ford, no queue): 0 at the seeds, and a
// passable cell one more than its nearest reached neighbour.
template <class Passable>
std::vector<Index> relaxed_distances(const GridShape& s, const std::vector<Index>& seeds, Passable passable) {
  std::vector<Index> dist(static_cast<std::size_t>(s.size()), -1);
  for (Index c : seeds) dist[static_cast<std::size_t>(c)] = 0;
  for (bool changed = true; changed;) {
    changed = false;
    for (Index c = 0; c < s.size(); ++c) {
      Index& d = dist[static_cast<std::size_t>(c)];
      if (d == 0 || !passable(c)) continue;
      for (Index nb : hand_neighbours(s, c)) {
        const Index dn = dist[static_cast<std::size_t>(nb)];
        if (dn >= 0 && (d < 0 || dn + 1 < d)) {
          d = dn + 1;
          changed = true;
        }
      }
    }
  }
  return dist;
}

TEST(GridAlgorithms, DistancesFromSeedsMatchRelaxation) {
  Grid g2 = generate_random({27, 19}, 0.3, 5);
  g2.shape().set_periodic(1, true);
  Grid g3 = generate_random({8, 7, 6}, 0.3, 2);
  g3.shape().set_periodic(0, true);
  for (const Grid* g : {&g2, &g3}) {
    auto open = [g](Index c) { return !is_blocked((*g)[c]); };
    std::vector<Index> seeds;
    for (Index c = 0; c < g->size() && seeds.size() < 2; c += 53)
      if (open(c)) seeds.push_back(c);
    for (Index c = 0; c < g->size(); ++c)
      if (!open(c)) {
        seeds.push_back(c);  // a blocked seed: the search steps out of it all the same
        break;
      }
    ASSERT_EQ(seeds.size(), 3u);
    EXPECT_EQ(distances_from(g->shape(), seeds, open), relaxed_distances(g->shape(), seeds, open));
  }
}

TEST(GridAlgorithms, NearestTargetTakesAShortestRoute) {
  Grid g = generate_random({33, 21}, 0.3, 11);
  g.shape().set_periodic(0, true);
  for (Index c = 5; c < g.size(); c += 61) g[c] = CellKind::Goal;
  auto passable = [&](Index c) { return g[c] == CellKind::Free; };
  auto target = [&](Index c) { return g[c] == CellKind::Goal; };
  Index checked = 0;
  for (Index seed = 0; seed < g.size(); seed += 37) {
    if (!passable(seed)) continue;
    // the route's length: one step past the nearest passable cell (or the seed) next to a target
    const std::vector<Index> dist = relaxed_distances(g.shape(), {seed}, passable);
    Index want = -1;
    for (Index t = 0; t < g.size(); ++t) {
      if (!target(t)) continue;
      for (Index nb : hand_neighbours(g.shape(), t)) {
        const Index d = dist[static_cast<std::size_t>(nb)];
        if (d >= 0 && (want < 0 || d + 1 < want)) want = d + 1;
      }
    }
    const NearestTarget r = nearest_target(g.shape(), seed, passable, target, g.size());
    if (want < 0) {
      EXPECT_EQ(r.cell, -1) << seed;
      EXPECT_TRUE(r.route.empty());
      EXPECT_EQ(r.expanded, std::count_if(dist.begin(), dist.end(), [](Index d) { return d >= 0; }));
      continue;
    }
    ++checked;
    ASSERT_GE(r.cell, 0) << seed;
    EXPECT_TRUE(target(r.cell));
    ASSERT_EQ(static_cast<Index>(r.route.size()), want) << seed;
    EXPECT_EQ(r.route.back(), r.cell);
    Index prev = seed;
    for (std::size_t i = 0; i < r.route.size(); ++i) {
      const std::vector<Index> nbs = hand_neighbours(g.shape(), prev);
      EXPECT_NE(std::find(nbs.begin(), nbs.end(), r.route[i]), nbs.end()) << seed << " step " << i;
      if (i + 1 < r.route.size()) {
        EXPECT_TRUE(passable(r.route[i]));
      }
      prev = r.route[i];
    }
  }
  EXPECT_GT(checked, 5);
}

TEST(GridAlgorithms, NearestTargetKeepsItsBudget) {
  // A corridor 0 .. 11 with the target at 7: the seed and the six cells between are expanded.
  Grid g(GridShape({12, 1}));
  g[7] = CellKind::Goal;
  auto passable = [&](Index c) { return g[c] == CellKind::Free; };
  auto target = [&](Index c) { return g[c] == CellKind::Goal; };
  const NearestTarget hit = nearest_target(g.shape(), 0, passable, target, 7);
  EXPECT_EQ(hit.cell, 7);
  EXPECT_EQ(hit.expanded, 7);
  EXPECT_EQ(hit.route, (std::vector<Index>{1, 2, 3, 4, 5, 6, 7}));
  const NearestTarget miss = nearest_target(g.shape(), 0, passable, target, 6);
  EXPECT_EQ(miss.cell, -1);
  EXPECT_EQ(miss.expanded, 6);
  EXPECT_TRUE(miss.route.empty());
  EXPECT_EQ(nearest_target(g.shape(), 0, passable, target, 0).expanded, 0);
}

TEST(GridAlgorithms, DownscaleAnyBlockedFollowsItsDefinition) {
  Grid g = generate_random({37, 22}, 0.08, 3);
  g[5] = CellKind::NeumannObstacle;
  g[40] = CellKind::Goal;
  for (Index f : {1, 2, 3, 5}) {
    const Grid c = downscale_any_blocked(g, f);
    ASSERT_EQ(c.shape().extent(0), (37 + f - 1) / f);
    ASSERT_EQ(c.shape().extent(1), (22 + f - 1) / f);
    for (Index y = 0; y < c.shape().extent(1); ++y)
      for (Index x = 0; x < c.shape().extent(0); ++x) {
        bool any = false, dirichlet = false;
        for (Index fy = y * f; fy < y * f + f; ++fy)
          for (Index fx = x * f; fx < x * f + f; ++fx) {
            const bool outside = fx >= 37 || fy >= 22;
            const CellKind k = outside ? CellKind::DirichletObstacle : g.at(Coord{fx, fy});
            any |= is_blocked(k);
            dirichlet |= k == CellKind::DirichletObstacle;
          }
        const CellKind want = !any        ? CellKind::Free
                              : dirichlet ? CellKind::DirichletObstacle
                                          : CellKind::NeumannObstacle;
        EXPECT_EQ(c.at(Coord{x, y}), want) << f << " " << x << "," << y;
      }
  }
  EXPECT_EQ(downscale_coord({36, 21}, 5), (Coord{7, 4}));
  EXPECT_THROW(downscale_any_blocked(g, 0), InputError);
  EXPECT_THROW(downscale_any_blocked(generate_empty({4, 4, 4}), 2), InputError);
}

TEST(GridAlgorithms, ResampleMajorityFollowsTheAreaRule) {
  const Grid g = generate_random({50, 30}, 0.5, 8);
  for (auto [w, h] : {std::pair<Index, Index>{16, 16}, {25, 15}, {7, 11}, {50, 30}}) {
    const Grid c = resample_majority(g, w, h);
    for (Index y = 0; y < h; ++y)
      for (Index x = 0; x < w; ++x) {
        // blocked area of the box [x 50/w, (x+1) 50/w) x [y 30/h, (y+1) 30/h) in source cells
        const double x0 = 50.0 * static_cast<double>(x) / static_cast<double>(w),
                     x1 = 50.0 * static_cast<double>(x + 1) / static_cast<double>(w);
        const double y0 = 30.0 * static_cast<double>(y) / static_cast<double>(h),
                     y1 = 30.0 * static_cast<double>(y + 1) / static_cast<double>(h);
        double blocked = 0.0;
        for (Index sy = 0; sy < 30; ++sy)
          for (Index sx = 0; sx < 50; ++sx) {
            if (g.at(Coord{sx, sy}) == CellKind::Free) continue;
            const double ox = std::max(
                0.0, std::min(x1, static_cast<double>(sx + 1)) - std::max(x0, static_cast<double>(sx)));
            const double oy = std::max(
                0.0, std::min(y1, static_cast<double>(sy + 1)) - std::max(y0, static_cast<double>(sy)));
            blocked += ox * oy;
          }
        const double area = (x1 - x0) * (y1 - y0);
        // the exact integer rule and the float area agree away from the tie (within rounding)
        if (std::abs(blocked - 0.5 * area) < 1e-9 * area) continue;
        EXPECT_EQ(c.at(Coord{x, y}) == CellKind::DirichletObstacle, blocked > 0.5 * area)
            << w << "x" << h << " " << x << "," << y;
      }
  }
  EXPECT_EQ(resample_majority(g, 50, 30).count(CellKind::DirichletObstacle),
            g.size() - g.count(CellKind::Free));
}

TEST(Hash, Fnv1a64MatchesThePublishedTestVectors) {
  // Test vectors of the FNV reference (Noll, "FNV hash" test suite; IETF draft-eastlake-fnv).
  EXPECT_EQ(fnv1a64(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(fnv1a64("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(fnv1a64("foobar"), 0x85944171f73967e8ULL);
  // continuing a hash equals hashing the concatenation
  EXPECT_EQ(fnv1a64("bar", fnv1a64("foo")), fnv1a64("foobar"));
  static_assert(fnv1a64("a") == 0xaf63dc4c8601ec8cULL);
}

}  // namespace
}  // namespace hfgrid
