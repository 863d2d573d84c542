#include <gtest/gtest.h>

#include "hfgrid/core/error.h"
#include "hfgrid/core/field.h"
#include "test_util.h"

namespace hfgrid {
namespace {

TEST(Goals, OutsideIsAnErrorInsideAnObstacleIsDropped) {
  Grid g{GridShape({5, 4})};
  g.set(Coord{1, 1}, CellKind::DirichletObstacle);
  std::vector<std::string> warnings;
  EXPECT_THROW(place_goals(g, {Coord{5, 0}}, warnings), InputError);
  EXPECT_THROW(place_goals(g, {Coord{-1, 0}}, warnings), InputError);
  EXPECT_THROW(place_goals(g, {Coord{1, 1, 0}}, warnings), InputError);
  EXPECT_THROW(place_goals(g, {Coord{1, 1}}, warnings), InputError);  // nothing remains
  warnings.clear();
  EXPECT_EQ(place_goals(g, {Coord{1, 1}, Coord{3, 2}}, warnings), 1u);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("1,1"), std::string::npos);
  EXPECT_EQ(g.at(Coord{3, 2}), CellKind::Goal);
  EXPECT_EQ(g.at(Coord{1, 1}), CellKind::DirichletObstacle);
}

TEST(Superposition, IsEquationNineOfTwoIndependentSolves) {
  auto g = test::random_grid({33, 29}, {}, 0.2, 11);
  const double k = 0.3;
  const auto mixed = compute_field(g, BoundaryMix::Mixed, k, Method::Cholmod);
  ASSERT_TRUE(mixed.report);
  Grid gd = g, gn = g;
  gd.set_obstacle_kind(CellKind::DirichletObstacle);
  gn.set_obstacle_kind(CellKind::NeumannObstacle);
  const auto sd = assemble_laplace(gd), sn = assemble_laplace(gn);
  const auto ud = scatter_field(gd, sd, test::cholmod_reference(sd));
  const auto un = scatter_field(gn, sn, test::cholmod_reference(sn));
  for (Index c = 0; c < g.size(); ++c) {
    const double phi = k * (1.0 - ud[std::size_t(c)]) + (1.0 - k) * (1.0 - un[std::size_t(c)]);  // eq. (9)
    EXPECT_NEAR(mixed.field.phi(c), phi, 1e-12);
  }
  const auto d = compute_field(g, BoundaryMix::Mixed, 1.0, Method::Cholmod);
  for (Index c = 0; c < g.size(); ++c) EXPECT_NEAR(d.field.u[std::size_t(c)], ud[std::size_t(c)], 1e-14);
  EXPECT_THROW(compute_field(g, BoundaryMix::Mixed, 1.5, Method::Cholmod), InputError);
}

TEST(Field, NeumannFieldIsFlatInADeadEnd) {
  // A dead-end pocket behind a one-cell mouth carries no flow: its phi equals that of its mouth.
  Grid g{GridShape({9, 9})};
  for (Index x = 2; x <= 6; ++x) {
    g.set(Coord{x, 2}, CellKind::DirichletObstacle);
    g.set(Coord{x, 6}, CellKind::DirichletObstacle);
  }
  for (Index y = 2; y <= 6; ++y) g.set(Coord{6, y}, CellKind::DirichletObstacle);
  g.set(Coord{2, 3}, CellKind::DirichletObstacle);  // the pocket's mouth is one cell, (2,4):
  g.set(Coord{2, 5}, CellKind::DirichletObstacle);  // beyond it no flux, so phi is exactly flat
  g.set(Coord{8, 8}, CellKind::Goal);
  const auto r = compute_field(g, BoundaryMix::Neumann, 0.0, Method::Cholmod);
  ASSERT_TRUE(r.report);
  const double inner = r.field.phi(g.shape().index(Coord{2, 4}));
  EXPECT_LT(inner, 1.0 - 1e-6);  // not the no-flow constant of a cut-off region
  for (Index x = 3; x <= 5; ++x)
    for (Index y = 3; y <= 5; ++y) EXPECT_NEAR(r.field.phi(g.shape().index(Coord{x, y})), inner, 1e-12);
}

TEST(Field, ParsesBoundaryMix) {
  EXPECT_EQ(parse_boundary_mix("neumann"), BoundaryMix::Neumann);
  EXPECT_THROW(parse_boundary_mix("robin"), InputError);
}

}  // namespace
}  // namespace hfgrid
