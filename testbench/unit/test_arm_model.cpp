// Arm kinematics, parsing, workspaces and clearance bounds, against hand-computed values and brute force.
#include <gtest/gtest.h>

#include <fstream>
#include <limits>
#include <random>

#include "expect_error.h"
#include "hfgrid/arm/cspace.h"
#include "hfgrid/core/error.h"
#include "private_temp.h"
#include "test_arm_helpers.h"

namespace hfgrid {
namespace {

TEST(ArmKinematics, PlanarTwoLinkHandComputed) {
  PlanarArm arm{{1.0, 0.5}, {0, 0}, {1.0, 2.0}, {JointRange{}, JointRange{}}};
  // q = (90 deg, -90 deg): link 1 straight up, link 2 back to +x.
  auto p = arm.joint_positions({kPi / 2, -kPi / 2});
  ASSERT_EQ(p.size(), 3u);
  EXPECT_NEAR(p[1][0], 1.0, 1e-12);
  EXPECT_NEAR(p[1][1], 3.0, 1e-12);
  EXPECT_NEAR(p[2][0], 1.5, 1e-12);
  EXPECT_NEAR(p[2][1], 3.0, 1e-12);
  // q = (30 deg, 60 deg): (cos 30, sin 30) + 0.5 (0, 1).
  const auto e = arm.end_effector({kPi / 6, kPi / 3});
  EXPECT_NEAR(e[0], 1.0 + std::sqrt(3.0) / 2, 1e-12);
  EXPECT_NEAR(e[1], 2.0 + 0.5 + 0.5, 1e-12);
}

TEST(ArmKinematics, PlanarThreeLinkHandComputed) {
  PlanarArm arm{{1.0, 1.0, 1.0}, {0, 0, 0}, {0, 0}, {JointRange{}, JointRange{}, JointRange{}}};
  const auto p = arm.joint_positions({0, kPi / 2, kPi / 2});
  EXPECT_NEAR(p[1][0], 1, 1e-12);
  EXPECT_NEAR(p[1][1], 0, 1e-12);
  EXPECT_NEAR(p[2][0], 1, 1e-12);
  EXPECT_NEAR(p[2][1], 1, 1e-12);
  EXPECT_NEAR(p[3][0], 0, 1e-12);
  EXPECT_NEAR(p[3][1], 1, 1e-12);
}

TEST(ArmKinematics, SpatialHandComputed) {
  SpatialArm arm;
  arm.column_m = 0.5;
  arm.lengths_m = {1.0, 1.0};
  arm.base_m = {1, 2, 0};
  // Yaw 90 deg (towards +y), upper arm horizontal, forearm straight up.
  auto p = arm.joint_positions({kPi / 2, 0, kPi / 2});
  EXPECT_NEAR(p[1][2], 0.5, 1e-12);
  EXPECT_NEAR(p[2][0], 1, 1e-12);
  EXPECT_NEAR(p[2][1], 3, 1e-12);
  EXPECT_NEAR(p[2][2], 0.5, 1e-12);
  EXPECT_NEAR(p[3][0], 1, 1e-12);
  EXPECT_NEAR(p[3][1], 3, 1e-12);
  EXPECT_NEAR(p[3][2], 1.5, 1e-12);
  // Yaw 0, upper arm at 45 deg elevation, forearm back to horizontal.
  const auto w = arm.end_effector({0, kPi / 4, -kPi / 4});
  EXPECT_NEAR(w[0], 1 + std::sqrt(0.5) + 1, 1e-12);
  EXPECT_NEAR(w[1], 2, 1e-12);
  EXPECT_NEAR(w[2], 0.5 + std::sqrt(0.5), 1e-12);
}

TEST(ArmModel, AnglesAndAxes) {
  EXPECT_NEAR(wrap_angle(3 * kPi / 2), -kPi / 2, 1e-12);
  EXPECT_NEAR(wrap_angle(-3 * kPi / 2), kPi / 2, 1e-12);
  EXPECT_NEAR(wrap_angle(kPi), -kPi, 1e-12);
  CSpaceAxis ax{JointRange{}, 4};
  EXPECT_NEAR(ax.angle(0), -3 * kPi / 4, 1e-12);
  EXPECT_NEAR(ax.angle(3), 3 * kPi / 4, 1e-12);
  EXPECT_NEAR(ax.angle(3.5), -kPi, 1e-12);  // the wrap
  EXPECT_EQ(ax.cell(0.1), 2);
  EXPECT_EQ(ax.cell(kPi + 0.1), 0);  // wrapped to -pi + 0.1
  CSpaceAxis lim{JointRange::limited(-1, 1), 10};
  EXPECT_EQ(lim.cell(-1), 0);
  EXPECT_EQ(lim.cell(1), 9);
  EXPECT_EQ(lim.cell(1.2), -1);
  EXPECT_NEAR(lim.angle(0), -0.9, 1e-12);
}

TEST(ArmModel, BadInputIsAnError) {
  EXPECT_THROW(parse_number_list("1,x", "--links"), InputError);
  EXPECT_THROW(parse_number_list("1,", "--links"), InputError);
  EXPECT_THROW(parse_number_list("", "--links"), InputError);
  EXPECT_THROW(parse_joint_ranges("full", 2, "--limits"), InputError);
  EXPECT_THROW(parse_joint_ranges("full,2:1", 2, "--limits"), InputError);
  EXPECT_THROW(parse_joint_ranges("full,a:1", 2, "--limits"), InputError);
  const auto r = parse_joint_ranges("full,-2.5:2.5", 2, "--limits");
  EXPECT_TRUE(r[0].full);
  EXPECT_FALSE(r[1].full);
  PlanarArm arm{{1.0}, {0}, {0, 0}, {JointRange{}}};
  EXPECT_THROW(arm.validate(), InputError);
  PlanarArm neg{{1.0, -1.0}, {0, 0}, {0, 0}, {JointRange{}, JointRange{}}};
  EXPECT_THROW(neg.validate(), InputError);
}

TEST(ArmWorkspace, DistanceTransformMatchesBruteForce) {
  std::mt19937 rng(7);
  for (int dims : {2, 3}) {
    const GridShape shape(dims == 2 ? std::vector<Index>{23, 17} : std::vector<Index>{9, 11, 7});
    std::vector<char> occ(static_cast<std::size_t>(shape.size()));
    std::bernoulli_distribution b(0.05);
    for (auto& o : occ) o = b(rng);
    const auto d = distance_transform(shape, occ);
    for (Index i = 0; i < shape.size(); ++i) {
      const Coord ci = shape.coord(i);
      double best = std::numeric_limits<double>::infinity();
      for (Index j = 0; j < shape.size(); ++j) {
        if (!occ[static_cast<std::size_t>(j)]) continue;
        const Coord cj = shape.coord(j);
        double s = 0;
        for (int a = 0; a < dims; ++a) {
          const double e =
              static_cast<double>(ci[static_cast<std::size_t>(a)] - cj[static_cast<std::size_t>(a)]);
          s += e * e;
        }
        best = std::min(best, std::sqrt(s));
      }
      ASSERT_NEAR(d[static_cast<std::size_t>(i)], best, 1e-4) << "dims " << dims << " cell " << i;
    }
  }
}

TEST(ArmWorkspace, RosFrameAndClearanceBound) {
  // 2 m x 1.5 m at 0.05 m, lower-left corner at (-1, -0.5): the map's y axis points up.
  const auto ws = test::make_workcell(40, 30, 0.05, {-1.0, -0.5}, {{0.2, 0.3, 0.5, 0.6}});
  const auto c = ws.to_cell(-1.0 + 0.025, -0.5 + 0.025);  // centre of the lower-left pixel
  EXPECT_NEAR(c[0], 0, 1e-12);
  EXPECT_NEAR(c[1], 29, 1e-12);
  EXPECT_TRUE(ws.blocked(0.3, 0.4));
  EXPECT_FALSE(ws.blocked(0.0, 0.0));
  EXPECT_TRUE(ws.blocked(1.2, 0.0));  // outside the map
  // The bound never exceeds the exact distance (to the rectangle and to the map border) and is
  // within a cell diagonal of it.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(-1.0, 1.0), uy(-0.5, 1.0);
  for (int i = 0; i < 4000; ++i) {
    const double x = ux(rng), y = uy(rng);
    const double dx = std::max({0.2 - x, 0.0, x - 0.5}), dy = std::max({0.3 - y, 0.0, y - 0.6});
    const double exact = std::min({std::hypot(dx, dy), x + 1.0, 1.0 - x, y + 0.5, 1.0 - y});
    const double bound = ws.clearance_m(x, y);
    ASSERT_LE(bound, exact + 1e-12) << x << "," << y;
    ASSERT_GE(bound, exact - std::sqrt(2.0) * 0.05 - 1e-12) << x << "," << y;
  }
}

TEST(ArmWorkspace, BoxesJsonErrorsNameTheBox) {
  const std::string path = (hfgrid::test::process_temp_dir() / "arm_boxes_bad.json").string();
  {
    std::ofstream f(path);
    f << R"({"boxes": [{"min": [0, 0, 0], "max": [1, 1, 1]}, {"min": [0, 0], "max": [1, 1, 1]}]})";
  }
  test::expect_input_error([&] { Workspace3D::read_boxes_json(path); }, {"box 1"});
  // A key given twice is refused, not silently the last one (nlohmann's default).
  {
    std::ofstream f(path);
    f << R"({"boxes": [{"min": [0, 0, 0], "max": [1, 1, 1], "min": [5, 5, 5]}]})";
  }
  test::expect_input_error([&] { Workspace3D::read_boxes_json(path); },
                           {"boxes[0].min", "duplicate key 'min'"}, path);
}

TEST(ArmWorkspace, SegmentBoxDistanceAgainstSampling) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-2, 2);
  const std::array<double, 3> lo{-0.5, -0.3, -0.2}, hi{0.4, 0.6, 0.3};
  for (int i = 0; i < 300; ++i) {
    const std::array<double, 3> a{u(rng), u(rng), u(rng)}, b{u(rng), u(rng), u(rng)};
    double best = std::numeric_limits<double>::infinity();
    for (int k = 0; k <= 20000; ++k) {
      const double t = k / 20000.0;
      double s = 0;
      for (int j = 0; j < 3; ++j) {
        const double p = a[j] + t * (b[j] - a[j]);
        const double e = std::max({lo[j] - p, 0.0, p - hi[j]});
        s += e * e;
      }
      best = std::min(best, std::sqrt(s));
    }
    const double d = segment_box_distance(a, b, lo, hi);
    ASSERT_LE(d, best + 1e-12);
    ASSERT_GE(d, best - 1e-3);
  }
}

}  // namespace
}  // namespace hfgrid
