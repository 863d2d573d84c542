// Grid algorithms of the core (grid_algorithms.h, hash.h) against independent references: a
// union-find over explicit neighbour pairs for components, the components for reachability, the
// rules' definitions evaluated cell by cell in floating point for the downscalers, and the
// published FNV-1a 64 test vectors.
#include <gtest/gtest.h>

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
    while (parent[static_cast<std::size_t>(a)] != a) a = parent[static_cast<std::size_t>(a)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(a)])];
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
  const std::vector<char> reach = reachable_from(g.shape(), seeds, [&](Index c) { return !is_blocked(g[c]); }, &order);
  for (Index c = 0; c < g.size(); ++c) {
    bool in = false;
    for (Index s : seeds) in |= lab.of(c) >= 0 && lab.of(c) == lab.of(s);
    EXPECT_EQ(reach[static_cast<std::size_t>(c)] != 0, in) << c;
  }
  EXPECT_EQ(order.front(), seeds.front());
  EXPECT_EQ(static_cast<Index>(order.size()), std::count(reach.begin(), reach.end(), 1));
  EXPECT_EQ(reachable_from(g, seeds), reach);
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
        const CellKind want = !any ? CellKind::Free : dirichlet ? CellKind::DirichletObstacle : CellKind::NeumannObstacle;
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
        const double x0 = 50.0 * static_cast<double>(x) / static_cast<double>(w), x1 = 50.0 * static_cast<double>(x + 1) / static_cast<double>(w);
        const double y0 = 30.0 * static_cast<double>(y) / static_cast<double>(h), y1 = 30.0 * static_cast<double>(y + 1) / static_cast<double>(h);
        double blocked = 0.0;
        for (Index sy = 0; sy < 30; ++sy)
          for (Index sx = 0; sx < 50; ++sx) {
            if (g.at(Coord{sx, sy}) == CellKind::Free) continue;
            const double ox = std::max(0.0, std::min(x1, static_cast<double>(sx + 1)) - std::max(x0, static_cast<double>(sx)));
            const double oy = std::max(0.0, std::min(y1, static_cast<double>(sy + 1)) - std::max(y0, static_cast<double>(sy)));
            blocked += ox * oy;
          }
        const double area = (x1 - x0) * (y1 - y0);
        // the exact integer rule and the float area agree away from the tie (within rounding)
        if (std::abs(blocked - 0.5 * area) < 1e-9 * area) continue;
        EXPECT_EQ(c.at(Coord{x, y}) == CellKind::DirichletObstacle, blocked > 0.5 * area) << w << "x" << h << " " << x << "," << y;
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
