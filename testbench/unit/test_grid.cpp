#include <gtest/gtest.h>

#include "expect_error.h"
#include "hfgrid/core/error.h"
#include "hfgrid/core/grid.h"

namespace hfgrid {
namespace {

TEST(GridShape, IndexIsXFastestAndRoundTrips) {
  GridShape s({4, 3, 2});
  EXPECT_EQ(s.size(), 24);
  EXPECT_EQ(s.index(Coord{1, 0, 0}), 1);
  EXPECT_EQ(s.index(Coord{0, 1, 0}), 4);
  EXPECT_EQ(s.index(Coord{0, 0, 1}), 12);
  for (Index i = 0; i < s.size(); ++i) EXPECT_EQ(s.index(s.coord(i)), i);
}

TEST(GridShape, NeighboursStopAtTheRingOrWrap) {
  GridShape s({5, 3}, {true, false});
  const Index c = s.index(Coord{0, 0});
  EXPECT_EQ(s.neighbor(c, 0, -1), s.index(Coord{4, 0}));  // periodic x wraps
  EXPECT_EQ(s.neighbor(c, 0, +1), s.index(Coord{1, 0}));
  EXPECT_EQ(s.neighbor(c, 1, -1), -1);  // the ghost ring
  EXPECT_EQ(s.neighbor(s.index(Coord{4, 2}), 0, +1), s.index(Coord{0, 2}));
  EXPECT_EQ(s.neighbor(s.index(Coord{4, 2}), 1, +1), -1);
}

TEST(GridShape, SixDimensionsWork) {
  GridShape s({2, 3, 2, 3, 2, 3}, std::vector<bool>(6, true));
  EXPECT_EQ(s.size(), 216);
  for (Index i = 0; i < s.size(); ++i)
    for (int a = 0; a < 6; ++a) {
      const Index n = s.neighbor(i, a, +1);
      ASSERT_GE(n, 0);
      EXPECT_EQ(s.neighbor(n, a, -1), i);
    }
}

TEST(GridShape, BadShapesAreInputErrors) {
  EXPECT_THROW(GridShape(std::vector<Index>{}), InputError);
  EXPECT_THROW(GridShape({3, 0}), InputError);
  EXPECT_THROW(GridShape({3, -2}), InputError);
  EXPECT_THROW(GridShape({1, 1, 1, 1, 1, 1, 1, 1, 1}), InputError);
  EXPECT_THROW(GridShape({Index{1} << 20, Index{1} << 20}), InputError);  // too large for memory
  EXPECT_THROW(GridShape({3, 3}, {true}), InputError);
}

TEST(Grid, ParsesCoordinatesAndRejectsGarbage) {
  EXPECT_EQ(parse_coord("3,4", "--goal"), (Coord{3, 4}));
  EXPECT_EQ(parse_coord("1,2,3", "--goal"), (Coord{1, 2, 3}));
  EXPECT_THROW(parse_coord("3,x", "--goal"), InputError);
  EXPECT_THROW(parse_coord("", "--goal"), InputError);
  EXPECT_THROW(parse_coord("3,", "--goal"), InputError);
  EXPECT_THROW(parse_extents("3,0", "--size"), InputError);
  test::expect_input_error([] { parse_coord("1;2", "--start"); }, {"--start"});
  EXPECT_EQ(parse_axes("0,2", 3, "--periodic"), (std::vector<int>{0, 2}));
  EXPECT_THROW(parse_axes("3", 3, "--periodic"), InputError);
}

TEST(Grid, ObstacleKindIsSetEverywhere) {
  Grid g{GridShape({3, 1})};
  g[0] = CellKind::DirichletObstacle;
  g[1] = CellKind::NeumannObstacle;
  g[2] = CellKind::Goal;
  g.set_obstacle_kind(CellKind::NeumannObstacle);
  EXPECT_EQ(g[0], CellKind::NeumannObstacle);
  EXPECT_EQ(g[1], CellKind::NeumannObstacle);
  EXPECT_EQ(g[2], CellKind::Goal);
}

TEST(CellKind, CodesAreTheDocumentedTable) {
  // docs/maps.md documents these codes; the .npy format and the chip use them.
  EXPECT_EQ(cell_kind_code(CellKind::Free), 0);
  EXPECT_EQ(cell_kind_code(CellKind::DirichletObstacle), 1);
  EXPECT_EQ(cell_kind_code(CellKind::NeumannObstacle), 2);
  EXPECT_EQ(cell_kind_code(CellKind::Goal), 3);
  EXPECT_EQ(cell_kind_code(CellKind::Source), 4);
  EXPECT_FALSE(cell_kind_from_code(5).has_value());
}

}  // namespace
}  // namespace hfgrid

namespace hfgrid {
namespace {

// CellCursor's neighbour steps against GridShape::neighbor (which finds coordinates by division)
// on every cell and face of shapes with periodic axes of extents 1, 2 and more.
TEST(CellCursor, StepsAgreeWithGridShapeNeighbor) {
  for (const GridShape& s : {GridShape({5, 4}), GridShape({5, 4}, {true, false}),
                             GridShape({3, 2, 1, 4}, {true, true, true, false}), GridShape({1}, {true}),
                             GridShape({2, 7}, {true, true})}) {
    Index visited = 0;
    for (CellCursor cur(s); cur.valid(); cur.next(), ++visited) {
      ASSERT_EQ(cur.cell(), visited);
      const Coord c = s.coord(cur.cell());
      for (int a = 0; a < s.dims(); ++a) {
        ASSERT_EQ(cur.coord(a), c[static_cast<std::size_t>(a)]);
        for (int d = -1; d <= 1; d += 2)
          ASSERT_EQ(cur.neighbor(a, d), s.neighbor(cur.cell(), a, d)) << s.to_string();
      }
    }
    EXPECT_EQ(visited, s.size());
  }
}

}  // namespace
}  // namespace hfgrid
