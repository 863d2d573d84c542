// The host side of the chip driver without a chip: the settle-time bound against independent
// eigenvalues (the analytic empty array, a dense symmetric eigensolver on small maps), the
// placement on the array against the digital solve of the map alone, and the downscaling rule
// against a brute-force reading of its definition.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <numbers>
#include <random>

#include "hfgrid/chip/array_map.h"
#include "hfgrid/chip/settle.h"
#include "hfgrid/core/error.h"
#include "hfgrid/core/field.h"
#include "hfgrid/core/map_io.h"

namespace hfgrid {
namespace {

// The smallest eigenvalue of the network's Laplacian (units 1/R) by a dense eigensolver, built
// here from the rule "a channel is on unless an end is Neumann; the ring is held; clamped cells
// are held (ideal) or tied through g_switch": written independently of host/chip/src/settle.cpp.
double dense_lambda_min(const std::vector<CellKind>& cells, int w, int h, double g_switch) {
  const bool ideal = g_switch == 0.0;
  std::vector<int> id(cells.size(), -1);
  int m = 0;
  for (std::size_t c = 0; c < cells.size(); ++c)
    if (cells[c] != CellKind::NeumannObstacle && (!ideal || !is_clamped(cells[c]))) id[c] = m++;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(m, m);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int c = x + w * y;
      if (id[static_cast<std::size_t>(c)] < 0) continue;
      const int i = id[static_cast<std::size_t>(c)];
      if (is_clamped(cells[static_cast<std::size_t>(c)])) a(i, i) += g_switch;
      const int dx[4] = {0, -1, 1, 0}, dy[4] = {-1, 0, 0, 1};
      for (int d = 0; d < 4; ++d) {
        const int nx = x + dx[d], ny = y + dy[d];
        if (nx < 0 || ny < 0 || nx >= w || ny >= h) {
          a(i, i) += 1.0;  // the ring
          continue;
        }
        const int b = nx + w * ny;
        if (cells[static_cast<std::size_t>(b)] == CellKind::NeumannObstacle) continue;
        a(i, i) += 1.0;
        if (id[static_cast<std::size_t>(b)] >= 0) a(i, id[static_cast<std::size_t>(b)]) -= 1.0;
      }
    }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(a);
  return es.eigenvalues().minCoeff();
}

TEST(ChipSettle, EmptyArrayMatchesTheAnalyticSlowestMode) {
  ChipAnalogSpec spec;  // 10 kOhm, 50 fF, ideal clamps
  for (unsigned n : {16u, 64u}) {
    std::vector<CellKind> cells(std::size_t{n} * n, CellKind::Free);
    cells[n / 2 + n * (n / 2)] = CellKind::Goal;  // a settle needs a goal; it is clamped
    const SettleBound b = settle_bound(cells, n, n, spec, 12);
    // the goal lowers nothing: a clamped cell only adds Dirichlet constraints, so lambda_min rises
    const double tau_empty = empty_array_tau_s(n, spec);
    EXPECT_LE(b.tau_s, tau_empty * (1.0 + 1e-9));
    // the truly empty array (no goal) would never start a settle, but its bound is exact:
    std::vector<CellKind> empty(std::size_t{n} * n, CellKind::Free);
    const SettleBound e = settle_bound(empty, n, n, spec, 12);
    const double s = std::sin(std::numbers::pi / (2.0 * (n + 1.0)));
    EXPECT_GE(e.tau_s, tau_empty * (1.0 - 1e-12)) << "the bound is an upper bound of tau_1";
    EXPECT_LE(e.tau_s, tau_empty * 1.001) << "and tight";
    EXPECT_NEAR(e.lambda_min, 8.0 * s * s, 8.0 * s * s * 1e-3);
    // t = tau ln(sqrt(n) 2^B / (1/2))
    EXPECT_NEAR(e.settle_s, e.tau_s * std::log(std::sqrt(double(n) * n) * 4096.0 * 2.0), 1e-15);
  }
}

TEST(ChipSettle, BoundIsNeverBelowTheTrueSlowestModeOnRandomMaps) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 24; ++trial) {
    const int w = 8 + trial % 5, h = 16 - trial % 4;
    std::vector<CellKind> cells(static_cast<std::size_t>(w * h), CellKind::Free);
    std::bernoulli_distribution blocked(0.2 + 0.02 * (trial % 10));
    const CellKind obstacle = trial % 2 ? CellKind::NeumannObstacle : CellKind::DirichletObstacle;
    for (auto& c : cells) c = blocked(rng) ? obstacle : CellKind::Free;
    cells[static_cast<std::size_t>(rng() % cells.size())] = CellKind::Goal;
    ChipAnalogSpec spec;
    spec.r_switch_ohm = trial % 3 == 0 ? 2e3 : 0.0;
    const double g_sw = spec.r_switch_ohm > 0 ? spec.r_on_ohm / spec.r_switch_ohm : 0.0;
    // floating components (no clamp, no ring) are excluded by settle_bound; on these maps with a
    // fixed ring they are pockets enclosed by Neumann cells: drop them from the dense reference too
    std::vector<CellKind> ref = cells;
    Grid g(GridShape({Index{w}, Index{h}}));
    g.cells() = cells;
    const std::vector<Index> comp = free_components(g).label;
    std::vector<char> grounded(cells.size(), 0);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const auto c = static_cast<std::size_t>(x + w * y);
        if (comp[c] < 0 && cells[c] != CellKind::Goal) continue;
        const bool border = x == 0 || y == 0 || x == w - 1 || y == h - 1;
        if (border || cells[c] == CellKind::Goal) grounded[static_cast<std::size_t>(comp[c])] = 1;
        if (obstacle == CellKind::DirichletObstacle)
          grounded[static_cast<std::size_t>(comp[c])] = 1;  // clamps
      }
    for (std::size_t c = 0; c < cells.size(); ++c)
      if (comp[c] >= 0 && !grounded[static_cast<std::size_t>(comp[c])]) ref[c] = CellKind::NeumannObstacle;
    const double lam = dense_lambda_min(ref, w, h, g_sw);
    const SettleBound b = settle_bound(cells, static_cast<unsigned>(w), static_cast<unsigned>(h), spec, 10);
    EXPECT_LE(b.lambda_min, lam * (1.0 + 1e-9)) << "trial " << trial << ": the bound must not be early";
    EXPECT_GE(b.lambda_min, lam * 0.99) << "trial " << trial << ": and it is within 1% of the slowest mode";
    EXPECT_GE(b.lambda_ray, lam * (1.0 - 1e-9)) << "trial " << trial;
  }
}

TEST(ChipSettle, CorridorsSettleSlowerThanTheEmptyArray) {
  // a serpentine of 1-wide Neumann-walled corridors with the goal at one end: a path graph of
  // length L held at one end (and at the ring through its ends), lambda ~ (pi / 2L)^2
  const unsigned n = 16;
  std::vector<CellKind> cells(std::size_t{n} * n, CellKind::NeumannObstacle);
  for (unsigned y = 1; y < n; y += 2)
    for (unsigned x = 1; x + 1 < n; ++x) cells[x + n * y] = CellKind::Free;
  for (unsigned y = 1; y + 2 < n; y += 2) cells[(y % 4 == 1 ? n - 2 : 1) + n * (y + 1)] = CellKind::Free;
  cells[1 + n * 1] = CellKind::Goal;
  ChipAnalogSpec spec;
  const SettleBound b = settle_bound(cells, n, n, spec, 12);
  EXPECT_GT(b.tau_s, 20.0 * empty_array_tau_s(n, spec));
  EXPECT_NEAR(b.lambda_min, dense_lambda_min(cells, n, n, 0.0), 1e-3 * b.lambda_min);
}

TEST(ChipSettle, BadSpecIsAnInputError) {
  std::vector<CellKind> cells(64, CellKind::Free);
  ChipAnalogSpec spec;
  spec.c_node_farad = 0.0;
  EXPECT_THROW(settle_bound(cells, 8, 8, spec, 12), InputError);
  EXPECT_THROW(settle_bound(cells, 8, 7, ChipAnalogSpec{}, 12), InputError);
}

TEST(ChipMap, PaddingWithSourcesEqualsTheRing) {
  // the digital solve of the map alone (ghost ring at phi = 1) equals the solve of its padded
  // array image, for Dirichlet and Neumann obstacles
  for (CellKind obstacle : {CellKind::DirichletObstacle, CellKind::NeumannObstacle}) {
    Grid map(GridShape({Index{21}, Index{13}}));
    std::mt19937_64 rng(5);
    for (Index c = 0; c < map.size(); ++c) map[c] = rng() % 4 == 0 ? obstacle : CellKind::Free;
    map.set(std::vector<Index>{10, 6}, CellKind::Goal);
    const Field alone = compute_field(map, BoundaryMix::Given, 1.0, Method::Cholmod).field;
    Grid arr(GridShape({Index{32}, Index{32}}));
    arr.cells() = place_on_array(map, 32, 32);
    const Field padded = compute_field(arr, BoundaryMix::Given, 1.0, Method::Cholmod).field;
    for (Index c = 0; c < map.size(); ++c) {
      if (is_blocked(map[c])) continue;
      EXPECT_NEAR(alone.phi(c), padded.phi(array_node(map, c, 32)), 1e-12) << "cell " << c;
    }
  }
}

TEST(ChipMap, TooLargeOrPeriodicMapsAreRejected) {
  EXPECT_THROW(check_fits_array(Grid(GridShape({Index{65}, Index{10}})), 64, 64, "m"), InputError);
  EXPECT_THROW(check_fits_array(Grid(GridShape({Index{4}, Index{4}, Index{4}})), 64, 64, "m"), InputError);
  EXPECT_THROW(check_fits_array(Grid(GridShape({Index{8}, Index{8}}, {true, false})), 64, 64, "m"),
               InputError);
  EXPECT_NO_THROW(check_fits_array(Grid(GridShape({Index{64}, Index{64}})), 64, 64, "m"));
}

TEST(ChipMap, DownscaleBlocksACoarseCellIfAnyFineCellIsBlocked) {
  const Grid fine = read_movingai_map(std::string(HFGRID_MOVINGAI_DIR) + "/Berlin_1_256.map");
  const Grid coarse = downscale_any_blocked(fine, 4);
  ASSERT_EQ(coarse.shape().extent(0), 64);
  for (Index y = 0; y < 64; ++y)
    for (Index x = 0; x < 64; ++x) {
      bool any = false;
      for (Index j = 0; j < 16; ++j)
        any |= is_blocked(fine.at(std::vector<Index>{4 * x + j % 4, 4 * y + j / 4}));
      EXPECT_EQ(is_blocked(coarse.at(std::vector<Index>{x, y})), any) << x << "," << y;
    }
  // a size that is not a multiple: the cells beyond the map count as blocked
  Grid odd(GridShape({Index{5}, Index{3}}));
  const Grid c2 = downscale_any_blocked(odd, 2);
  EXPECT_EQ(c2.shape().extent(0), 3);
  EXPECT_FALSE(is_blocked(c2[0]));
  EXPECT_TRUE(is_blocked(c2[2]));  // covers x = 4..5, x = 5 outside
  EXPECT_TRUE(is_blocked(c2[3]));  // covers y = 2..3, y = 3 outside
  EXPECT_THROW(downscale_any_blocked(odd, 0), InputError);
}

}  // namespace
}  // namespace hfgrid
