// The wide-exponent field: arithmetic, agreement with double-precision CHOLMOD where double is
// accurate, and the analytic corridor decay where double underflows.
#include <gtest/gtest.h>

#include <Eigen/CholmodSupport>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>

#include "hfgrid/core/error.h"
#include "hfgrid/core/grid_algorithms.h"
#include "hfgrid/core/laplace_system.h"
#include "hfgrid/core/map_generator.h"
#include "hfgrid/core/map_io.h"
#include "hfgrid/planner/planning_field.h"
#include "hfgrid/planner/wide.h"
#include "hfgrid/planner/wide_field.h"
#include "hfgrid/planner/wide_multigrid.h"

namespace hfgrid {
namespace {

TEST(Wide, SumsAndOrderAgreeWithLogArithmetic) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> lg(-5000.0, 5000.0), c(0.0, 4.0);
  for (int i = 0; i < 2000; ++i) {
    const double la = lg(rng), lb = lg(rng) * (i % 3 == 0 ? 1e-3 : 1.0), cc = c(rng);
    Wide a = Wide::from_log(la);
    const Wide b = Wide::from_log(lb);
    EXPECT_NEAR(a.log(), la, 1e-12 * std::max(1.0, std::abs(la)));
    add_scaled(a, cc, b);
    // log(e^la + c e^lb) by log-sum-exp
    const double hi = std::max(la, std::log(cc) + lb), lo = std::min(la, std::log(cc) + lb);
    const double ref = hi + std::log1p(std::exp(lo - hi));
    EXPECT_NEAR(a.log(), ref, 1e-12 * std::max(1.0, std::abs(ref)));
    EXPECT_EQ(Wide::from_log(la) < Wide::from_log(lb), la < lb);
  }
  EXPECT_TRUE(Wide{}.is_zero());
  EXPECT_EQ(Wide::from_double(0.75).to_double(), 0.75);
  EXPECT_EQ(Wide::from_double(4.9e-324).to_double(), 4.9e-324);  // subnormal
  EXPECT_TRUE(std::isinf(Wide{}.log()));
}

TEST(Wide, FromDoubleSplitsEveryDoubleAsFrexpDoes) {
  // m in [1, 2) and e with x = m 2^e, against std::frexp (x = f 2^k, f in [0.5, 1)): normal
  // values from the bits, subnormal ones by frexp; both exact.
  auto expect_split = [](double x) {
    int k = 0;
    const double f = std::frexp(x, &k);
    const Wide w = Wide::from_double(x);
    EXPECT_EQ(w.m, 2.0 * f) << x;
    EXPECT_EQ(w.e, std::int64_t{k} - 1) << x;
  };
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> lg(-1074.0, 1023.0);
  for (int i = 0; i < 4000; ++i) expect_split(std::exp2(lg(rng)) * (1.0 + 1e-3 * (i % 7)));
  for (const double x :
       {std::numeric_limits<double>::min(), std::nextafter(std::numeric_limits<double>::min(), 0.0),
        std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::max(), 1.0,
        std::nextafter(2.0, 0.0), 0.5, 3.0})
    expect_split(x);
  EXPECT_TRUE(Wide::from_double(0.0).is_zero());
  EXPECT_TRUE(Wide::from_double(-1.0).is_zero());
  EXPECT_TRUE(Wide::from_double(std::nan("")).is_zero());
}

// Random obstacle maps where the field stays in double range: the wide solve against CHOLMOD in
// double, called through Eigen directly.
void expect_matches_double(const Grid& g) {
  const LaplaceSystem sys = assemble_laplace(g);
  if (sys.unknowns() == 0) return;
  Eigen::CholmodSupernodalLLT<SparseMatrix, Eigen::Lower> llt(sys.a);
  const Eigen::VectorXd ref = llt.solve(sys.b);
  const WideField w = solve_wide(g, nullptr, 7);  // small bands: many constraint sets
  double worst = 0.0;
  for (Index i = 0; i < sys.unknowns(); ++i) {
    const double r = ref[i];
    const Wide& x = w.u[static_cast<std::size_t>(sys.cell_of_unknown[static_cast<std::size_t>(i)])];
    if (r > 1e-200) worst = std::max(worst, std::abs(x.to_double() / r - 1.0));
  }
  EXPECT_LT(worst, 1e-9) << g.shape().to_string();
}

TEST(WideField, MatchesDoubleCholmodOnRandomMaps) {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    Grid g2 = generate_random({41, 37}, 0.25, seed);
    g2[17] = CellKind::Goal;
    g2[900] = CellKind::Goal;
    expect_matches_double(g2);
    Grid n2 = g2;
    n2.set_obstacle_kind(CellKind::NeumannObstacle);
    expect_matches_double(n2);  // Neumann: nearly singular blocks, linear decay
    Grid p3 = generate_random({13, 11, 9}, 0.2, seed + 10);
    p3.shape().set_periodic(0, true);
    p3.shape().set_periodic(2, true);
    p3[5] = CellKind::Goal;
    expect_matches_double(p3);
    p3.set_obstacle_kind(CellKind::NeumannObstacle);
    expect_matches_double(p3);
  }
}

// The pair solve (one ordering and symbolic analysis for both components) against CHOLMOD in
// double on each component's own system, including a pocket of free cells walled in by
// obstacles: an unknown of the Dirichlet system, a no-flow component (u = 0) of the Neumann one.
void expect_pair_matches_double(const Grid& g) {
  const WideFieldPair pair = solve_wide_pair(g, 7);
  for (CellKind kind : {CellKind::DirichletObstacle, CellKind::NeumannObstacle}) {
    Grid gk = g;
    gk.set_obstacle_kind(kind);
    const WideField& w = kind == CellKind::DirichletObstacle ? pair.dirichlet : pair.neumann;
    const LaplaceSystem sys = assemble_laplace(gk);
    Eigen::CholmodSupernodalLLT<SparseMatrix, Eigen::Lower> llt(sys.a);
    const Eigen::VectorXd ref = llt.solve(sys.b);
    double worst = 0.0;
    for (Index c = 0; c < gk.size(); ++c) {
      const Index i = sys.unknown_of_cell[static_cast<std::size_t>(c)];
      const double x = w.u[static_cast<std::size_t>(c)].to_double();
      if (i < 0) {
        EXPECT_EQ(x, gk[c] == CellKind::Goal ? 1.0 : 0.0) << "cell " << c;
        continue;
      }
      if (ref[i] > 1e-200) worst = std::max(worst, std::abs(x / ref[i] - 1.0));
    }
    EXPECT_LT(worst, 1e-9) << gk.shape().to_string() << " kind " << static_cast<int>(kind);
  }
}

TEST(WideField, PairSolveMatchesDoubleCholmodPerComponent) {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    Grid g = generate_random({41, 37}, 0.25, seed);
    // a walled 3x3 pocket at (30..34, 20..24): its inner free cells touch only obstacles
    for (Index y = 20; y <= 24; ++y)
      for (Index x = 30; x <= 34; ++x) {
        const bool wall = x == 30 || x == 34 || y == 20 || y == 24;
        g.set(std::vector<Index>{x, y}, wall ? CellKind::DirichletObstacle : CellKind::Free);
      }
    g[17] = CellKind::Goal;
    g[900] = CellKind::Goal;
    expect_pair_matches_double(g);
    Grid p3 = generate_random({13, 11, 9}, 0.2, seed + 10);
    p3.shape().set_periodic(0, true);
    p3[5] = CellKind::Goal;
    expect_pair_matches_double(p3);
  }
}

// A straight corridor of width w and length L: goal cells fill column x = 0, the ghost ring
// closes the other three sides. Separation of variables gives the exact discrete solution
//   u(x, y) = sum_m c_m s_m(y) sinh(a_m (L - x)) / sinh(a_m L),
//   s_m(y) = sin(m pi (y + 1) / (w + 1)), c_m = 2 / (w + 1) sum_y s_m(y),
//   cosh a_m = 2 - cos(m pi / (w + 1))   (the 5-point stencil's dispersion relation),
// evaluated here in log form: log u = -a_1 x + log(sum_m c_m s_m(y) g_m(x) e^{-(a_m - a_1) x}).
double corridor_log_u(Index w, Index len, Index x, Index y) {
  const double pi = std::numbers::pi;
  const double a1 = std::acosh(2.0 - std::cos(pi / static_cast<double>(w + 1)));
  double sum = 0.0;
  for (Index m = 1; m <= w; ++m) {
    const double th = static_cast<double>(m) * pi / static_cast<double>(w + 1);
    const double am = std::acosh(2.0 - std::cos(th));
    double cm = 0.0;
    for (Index yy = 0; yy < w; ++yy) cm += std::sin(th * static_cast<double>(yy + 1));
    cm *= 2.0 / static_cast<double>(w + 1);
    const double sm = std::sin(th * static_cast<double>(y + 1));
    const double gm = -std::expm1(-2.0 * am * static_cast<double>(len - x)) /
                      -std::expm1(-2.0 * am * static_cast<double>(len));
    sum += cm * sm * gm * std::exp(-(am - a1) * static_cast<double>(x));
  }
  return -a1 * static_cast<double>(x) + std::log(sum);
}

TEST(WideField, StraightCorridorFollowsTheAnalyticDecayWhereDoubleUnderflows) {
  for (Index w : {1, 2, 4}) {
    const Index len = 3000;
    Grid g{GridShape({len, w})};
    for (Index y = 0; y < w; ++y) g.set(std::vector<Index>{0, y}, CellKind::Goal);
    const WideField f = solve_wide(g);
    double worst = 0.0;
    for (Index x = 1; x < len; ++x)
      for (Index y = 0; y < w; ++y) {
        const double ref = corridor_log_u(w, len, x, y);
        const double got = f.u[static_cast<std::size_t>(g.shape().index(std::vector<Index>{x, y}))].log();
        worst = std::max(worst, std::abs(got - ref) / std::max(1.0, std::abs(ref)));
      }
    EXPECT_LT(worst, 1e-12) << "w = " << w;
    // the premise: double precision has lost the far end (u below the smallest double)
    EXPECT_LT(corridor_log_u(w, len, len - 1, 0), std::log(4.9e-324)) << "w = " << w;
  }
}

TEST(WideField, SerpentineMazeKeepsEveryReachableCellPositiveWithTheCorridorRate) {
  // 512^2, 4-cell corridors: 1 - phi at the far end is about 10^-8600 (docs/planner.md).
  Grid g = generate_maze({512, 512}, 4);
  g.set(std::vector<Index>{0, 0}, CellKind::Goal);
  const WideField f = solve_wide(g);
  const auto dist = goal_distance(g);
  double lowest = 0.0;
  for (Index c = 0; c < g.size(); ++c) {
    if (g[c] != CellKind::Free) continue;
    ASSERT_GE(dist[static_cast<std::size_t>(c)], 0);
    ASSERT_FALSE(f.u[static_cast<std::size_t>(c)].is_zero()) << "cell " << c;
    lowest = std::min(lowest, f.u[static_cast<std::size_t>(c)].log());
  }
  EXPECT_LT(lowest / std::log(10.0), -8000.0);
  // In the middle of a long straight corridor the field decays at the analytic rate a(4).
  const double a4 = std::acosh(2.0 - std::cos(std::numbers::pi / 5.0));
  const Index y = 5 * 40 + 1;  // a corridor row, far from the goal
  double rate_sum = 0.0;
  int n = 0;
  for (Index x = 200; x < 300; ++x) {
    const double l0 = f.u[static_cast<std::size_t>(g.shape().index(std::vector<Index>{x, y}))].log();
    const double l1 = f.u[static_cast<std::size_t>(g.shape().index(std::vector<Index>{x + 1, y}))].log();
    rate_sum += std::abs(l1 - l0);
    ++n;
  }
  EXPECT_NEAR(rate_sum / n, a4, 1e-6);
}

// ---- the layered multigrid field (wide_multigrid.h) ----

/// Relative error of log u of the layered multigrid field against the wide Cholesky field, at
/// every cell where either is nonzero: |log u - log u_ref| / |log u_ref| (0 at goals, log u = 0
/// exactly in both). Also asserts that both vanish at the same cells.
double layered_vs_cholesky(const Grid& g, WideMultigridStats* stats = nullptr) {
  const WideField ref = solve_wide(g);
  const WideField got = solve_wide_multigrid(g, stats);
  double worst = 0.0;
  for (Index c = 0; c < g.size(); ++c) {
    const Wide& r = ref.u[static_cast<std::size_t>(c)];
    const Wide& x = got.u[static_cast<std::size_t>(c)];
    EXPECT_EQ(r.is_zero(), x.is_zero()) << g.shape().to_string() << " cell " << c;
    if (r.is_zero() || x.is_zero()) continue;
    const double lr = r.log(), lx = x.log();
    worst = std::max(worst, lr == 0.0 ? std::abs(lx) : std::abs(lx - lr) / std::abs(lr));
  }
  return worst;
}

TEST(WideMultigrid, MatchesTheWideCholeskyFieldOnTheStreetMaps) {
  // the four shared MovingAI maps, each with a goal at a scenario's goal, both conditions; the
  // goals of Denver's and Milan's last scenarios make the layers widen cut windows to every
  // pending cell (WideMultigridStats::widened), which the others do not
  const std::pair<const char*, std::vector<Index>> maps[] = {
      {"Berlin_1_256.map", {231, 224}}, {"Boston_2_256.map", {20, 200}}, {"Denver_2_256.map", {128, 128}},
      {"Denver_2_256.map", {35, 1}},    {"Milan_2_256.map", {128, 128}}, {"Milan_2_256.map", {231, 246}}};
  Index widened = 0;
  for (const auto& [name, goal] : maps) {
    Grid g = read_movingai_map(std::string(HFGRID_MOVINGAI_DIR) + "/" + name);
    std::vector<Index> at = goal;
    // the nearest free cell along the row, should the given one be blocked
    while (g.at(at) != CellKind::Free) at[0] = (at[0] + 1) % 256;
    g.set(at, CellKind::Goal);
    for (CellKind kind : {CellKind::DirichletObstacle, CellKind::NeumannObstacle}) {
      Grid gk = g;
      gk.set_obstacle_kind(kind);
      WideMultigridStats st;
      EXPECT_LT(layered_vs_cholesky(gk, &st), 1e-6) << name << " kind " << static_cast<int>(kind);
      EXPECT_GE(st.layers, 1);
      EXPECT_LE(st.worst_residual, 1e-11);
      widened += st.widened;
    }
  }
  EXPECT_GT(widened, 0);
}

TEST(WideMultigrid, MatchesTheWideCholeskyFieldIn3DAnd4DWithPeriodicAxes) {
  for (std::uint64_t seed = 1; seed <= 2; ++seed) {
    Grid g3 = generate_random({26, 22, 18}, 0.3, seed);
    g3.shape().set_periodic(0, true);  // a revolute joint
    g3[77] = CellKind::Goal;
    EXPECT_LT(layered_vs_cholesky(g3), 1e-6);
    g3.set_obstacle_kind(CellKind::NeumannObstacle);
    EXPECT_LT(layered_vs_cholesky(g3), 1e-6);
    Grid g4 = generate_random({9, 8, 7, 6}, 0.25, seed + 5);
    g4.shape().set_periodic(3, true);
    g4[11] = CellKind::Goal;
    EXPECT_LT(layered_vs_cholesky(g4), 1e-6);
  }
}

TEST(WideMultigrid, StraightCorridorFollowsTheAnalyticDecayThroughManyLayers) {
  for (Index w : {1, 2, 4}) {
    const Index len = 3000;
    Grid g{GridShape({len, w})};
    for (Index y = 0; y < w; ++y) g.set(std::vector<Index>{0, y}, CellKind::Goal);
    WideMultigridStats st;
    const WideField f = solve_wide_multigrid(g, &st);
    double worst = 0.0;
    for (Index x = 1; x < len; ++x)
      for (Index y = 0; y < w; ++y) {
        const double ref = corridor_log_u(w, len, x, y);
        const double got = f.u[static_cast<std::size_t>(g.shape().index(std::vector<Index>{x, y}))].log();
        worst = std::max(worst, std::abs(got - ref) / std::abs(ref));
      }
    EXPECT_LT(worst, 1e-6) << "w = " << w;
    EXPECT_GT(st.layers, 50) << "w = " << w;  // far beyond one double range: many layers
    // the cut windows keep the work linear in the corridor's length
    EXPECT_LT(static_cast<double>(st.cells_solved), 40.0 * static_cast<double>(len * w)) << "w = " << w;
  }
}

TEST(WideMultigrid, EveryReachableCellHasAPositiveValueAndARisingNeighbour) {
  // wide-range completeness (docs/planner.md): u > 0 wherever a goal is reachable, 0 elsewhere,
  // and in the Dirichlet field every such cell that is not a goal has a neighbour above it
  // (so a descent leads to the goal); checked against the breadth-first goal distance.
  Grid g = generate_maze({96, 96}, 3);  // serpentine corridors: u falls to about 1e-700
  g.set_obstacle_kind(CellKind::DirichletObstacle);
  g.set(std::vector<Index>{0, 0}, CellKind::Goal);
  for (Index c = 5000; c < 5200; ++c)
    if (g[c] == CellKind::Free && c % 3 == 0) g[c] = CellKind::DirichletObstacle;  // cut some off
  const WideField f = solve_wide_multigrid(g);
  const auto dist = goal_distance(g);
  double lowest = 0.0;
  for (Index c = 0; c < g.size(); ++c) {
    if (g[c] != CellKind::Free) continue;
    const Wide& u = f.u[static_cast<std::size_t>(c)];
    ASSERT_EQ(u.is_zero(), dist[static_cast<std::size_t>(c)] < 0) << "cell " << c;
    if (u.is_zero()) continue;
    lowest = std::min(lowest, u.log());
    Wide best{};
    for (int a = 0; a < 2; ++a)
      for (int d = -1; d <= 1; d += 2) {
        const Index nb = g.shape().neighbor(c, a, d);
        if (nb >= 0 && best < f.u[static_cast<std::size_t>(nb)]) best = f.u[static_cast<std::size_t>(nb)];
      }
    ASSERT_TRUE(u < best) << "cell " << c;
  }
  EXPECT_LT(lowest / std::log(10.0), -300.0);  // the premise: far below the double range
}

TEST(WideMultigrid, GivesUpPastItsWorkLimitAndRejectsBadParameters) {
  Grid g = generate_maze({128, 128}, 3, 1);
  g.set_obstacle_kind(CellKind::DirichletObstacle);
  g.set(std::vector<Index>{0, 0}, CellKind::Goal);
  WideMultigridStats whole;
  (void)solve_wide_multigrid(g, &whole);
  // the premise: 3-cell corridors take a layer per 20 cells or so, well over 8 cells solved per cell
  ASSERT_GT(static_cast<double>(whole.cells_solved) + kSolveCost * static_cast<double>(whole.solves),
            8.0 * static_cast<double>(whole.unknowns));
  WideMultigridParams p;
  p.max_work = 4.0;
  WideMultigridStats st;
  const WideField f = solve_wide_multigrid(g, &st, p);
  EXPECT_TRUE(st.abandoned);
  EXPECT_TRUE(f.u.empty());
  // the planner gives up at 8 in 2-D and factors: the same field as the wide Cholesky solve (a
  // 512^2 maze: smaller 2-D grids are factored from the start)
  Grid big = generate_maze({512, 512}, 3, 1);
  big.set_obstacle_kind(CellKind::DirichletObstacle);
  big.set(std::vector<Index>{0, 0}, CellKind::Goal);
  PlanningFieldStats ps;
  const PlanningField pf = PlanningField::compute(big, BoundaryMix::Dirichlet, 1.0, &ps);
  EXPECT_EQ(ps.solver, WideSolver::Cholesky);
  EXPECT_EQ(ps.layers, 0);
  const WideField ref = solve_wide(big);
  for (Index c = 0; c < big.size(); ++c) ASSERT_TRUE(pf.value(c) == ref.u[static_cast<std::size_t>(c)]);
  // a 2-D map below 512^2 is factored, one at 512^2 with few layers is not
  PlanningFieldStats small, street;
  (void)PlanningField::compute(g, BoundaryMix::Dirichlet, 1.0, &small);
  EXPECT_EQ(small.solver, WideSolver::Cholesky);
  Grid open{GridShape({512, 512})};
  open.set(std::vector<Index>{100, 100}, CellKind::Goal);
  (void)PlanningField::compute(open, BoundaryMix::Dirichlet, 1.0, &street);
  EXPECT_EQ(street.solver, WideSolver::Multigrid);
  EXPECT_GE(street.layers, 1);
  for (auto bad : {WideMultigridParams{0.0}, WideMultigridParams{1e-12, 0.0}, WideMultigridParams{1e-12, 0.1},
                   WideMultigridParams{1e-12, 1e-8, -1}})
    EXPECT_THROW((void)solve_wide_multigrid(g, nullptr, bad), InputError);
}

TEST(WideMultigrid, FinishesAFieldNearlyDonePastItsWorkLimit) {
  // A street map's Dirichlet field: its total work W without a limit. With the limit just below
  // W the work passes it only in the last layers, when nearly every reachable cell is accepted:
  // the field is finished, the same as without a limit. With the limit below W / 2 the work
  // passes twice the limit, and the solve gives up whatever its progress.
  Grid g = read_movingai_map(std::string(HFGRID_MOVINGAI_DIR) + "/Berlin_1_256.map");
  std::vector<Index> at{231, 224};
  while (g.at(at) != CellKind::Free) at[0] = (at[0] + 1) % 256;
  g.set(at, CellKind::Goal);
  WideMultigridStats whole;
  const WideField ref = solve_wide_multigrid(g, &whole);
  const double work =
      (static_cast<double>(whole.cells_solved) + kSolveCost * static_cast<double>(whole.solves)) /
      static_cast<double>(whole.unknowns);
  ASSERT_GT(whole.layers, 3);
  WideMultigridParams near;
  near.max_work = 0.95 * work;
  WideMultigridStats st;
  const WideField f = solve_wide_multigrid(g, &st, near);
  EXPECT_FALSE(st.abandoned) << "work " << work;
  ASSERT_EQ(f.u.size(), ref.u.size());
  for (std::size_t c = 0; c < f.u.size(); ++c) ASSERT_TRUE(f.u[c] == ref.u[c]) << "cell " << c;
  WideMultigridParams far;
  far.max_work = 0.45 * work;
  WideMultigridStats gave_up;
  EXPECT_TRUE(solve_wide_multigrid(g, &gave_up, far).u.empty());
  EXPECT_TRUE(gave_up.abandoned);
}

TEST(PlanningField, MixedDirectionFollowsDirichletWhereNeumannIsFlat) {
  // A corridor along x with a 1-wide dead end hanging down at x = 20: in the dead end phi_N is
  // exactly constant (no flow), so only phi_D's gradient says where to go.
  Grid g{GridShape({40, 12})};
  for (auto& c : g.cells()) c = CellKind::DirichletObstacle;
  for (Index x = 0; x < 40; ++x) g.set(std::vector<Index>{x, 1}, CellKind::Free);
  for (Index y = 2; y < 11; ++y) g.set(std::vector<Index>{20, y}, CellKind::Free);
  g.set(std::vector<Index>{0, 1}, CellKind::Goal);
  const PlanningField mixed = PlanningField::compute(g, BoundaryMix::Mixed, 0.5);
  std::vector<double> p{20.0, 9.0}, d(2);
  ASSERT_EQ(mixed.direction(p, d), DirectionStatus::Ok);
  EXPECT_LT(d[1], -0.5);  // up the dead end, towards the corridor (x: away from the wall corner at 21,9)
  const PlanningField neumann = PlanningField::compute(g, BoundaryMix::Neumann, 0.0);
  EXPECT_EQ(neumann.direction(p, d), DirectionStatus::Flat);
}

}  // namespace
}  // namespace hfgrid
