// `hfgrid arm` end to end: the JSON result, the C-space file and the returned path checked with
// geometry written here (forward kinematics of Craig §3.6 and Spong §3.3.1, the workcell image
// read byte by byte, links sampled as capsules), not with the planner's own code.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_runner.h"

namespace hfgrid {
namespace {

using test::run_cli;
using test::source_path;
using test::temp_dir;

// The docs workcell: 200 x 200 PGM at 1 cm, origin (-1, -1) (docs/data/arm_workcell.yaml),
// trinary mode, occupied where (255 - v) / 255 > 0.65 (ROS map_server semantics).
struct Workcell {
  int width = 0, height = 0;
  std::vector<unsigned char> pix;
  double res_m = 0.01, ox_m = -1.0, oy_m = -1.0;

  bool occupied_at(double x_m, double y_m) const {
    const int col = static_cast<int>(std::floor((x_m - ox_m) / res_m));
    const int row_up = static_cast<int>(std::floor((y_m - oy_m) / res_m));
    if (col < 0 || col >= width || row_up < 0 || row_up >= height) return false;  // outside: free
    const int row = height - 1 - row_up;  // PGM rows run top down, y runs up
    const unsigned v = pix[static_cast<std::size_t>(row * width + col)];
    return (255.0 - v) / 255.0 > 0.65;
  }
};

Workcell read_workcell() {
  std::ifstream in(source_path("docs/data/arm_workcell.pgm"), std::ios::binary);
  std::string magic;
  int maxval = 0;
  Workcell w;
  in >> magic >> w.width >> w.height >> maxval;
  in.get();
  EXPECT_EQ(magic, "P5");
  EXPECT_EQ(maxval, 255);
  w.pix.resize(static_cast<std::size_t>(w.width * w.height));
  in.read(reinterpret_cast<char*>(w.pix.data()), static_cast<std::streamsize>(w.pix.size()));
  EXPECT_TRUE(in.good());
  return w;
}

// Planar 2-link forward kinematics at the base (0, 0): joint positions p0, p1, p2.
std::array<std::array<double, 2>, 3> planar_fk(double q1, double q2, double l1, double l2) {
  const std::array<double, 2> p0{0.0, 0.0};
  const std::array<double, 2> p1{l1 * std::cos(q1), l1 * std::sin(q1)};
  const std::array<double, 2> p2{p1[0] + l2 * std::cos(q1 + q2), p1[1] + l2 * std::sin(q1 + q2)};
  return {p0, p1, p2};
}

// True if some sampled point of the capsule (segment a-b, diameter w) lies on an occupied pixel:
// points every 2 mm along the segment and across its width, and round its two end caps.
bool capsule_hits(const Workcell& wc, std::array<double, 2> a, std::array<double, 2> b, double w_m) {
  const double dx = b[0] - a[0], dy = b[1] - a[1];
  const double len = std::hypot(dx, dy);
  const double ux = dx / len, uy = dy / len, nx = -uy, ny = ux;
  const int along = static_cast<int>(std::ceil(len / 0.002));
  const int across = static_cast<int>(std::ceil(w_m / 0.002));
  for (int i = 0; i <= along; ++i)
    for (int j = 0; j <= across; ++j) {
      const double s = len * i / along, t = w_m * (static_cast<double>(j) / across - 0.5);
      if (wc.occupied_at(a[0] + s * ux + t * nx, a[1] + s * uy + t * ny)) return true;
    }
  for (int k = 0; k < 32; ++k) {
    const double th = 2.0 * 3.14159265358979 * k / 32.0;
    for (const auto& p : {a, b})
      if (wc.occupied_at(p[0] + 0.5 * w_m * std::cos(th), p[1] + 0.5 * w_m * std::sin(th))) return true;
  }
  return false;
}

TEST(ArmCli, PlanarPathIsCollisionFreeAndEndsInTheGoalCell) {
  const auto dir = temp_dir();
  const std::string cs = (dir / "cspace.npy").string();
  const auto r = run_cli("arm --workspace " + source_path("docs/data/arm_workcell.yaml") +
                         " --links 0.5,0.4 --widths 0.05,0.04 --start-joints 2.5,-0.5 --goal-xy 0.605,0.105"
                         " --cspace-res 128 --json --cspace-out " +
                         cs);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"reachable", "reached", "reason", "joint_path", "xy_path", "cspace_s", "plan_s"})
    EXPECT_TRUE(j.contains(key)) << key;
  ASSERT_TRUE(j["reachable"].get<bool>());
  ASSERT_TRUE(j["reached"].get<bool>()) << j["reason"];
  const auto& jp = j["joint_path"];
  const auto& xy = j["xy_path"];
  ASSERT_GE(jp.size(), 2u);
  ASSERT_EQ(jp.size(), xy.size());
  EXPECT_NEAR(jp.front()[0].get<double>(), 2.5, 1e-9);
  EXPECT_NEAR(jp.front()[1].get<double>(), -0.5, 1e-9);

  // the Cartesian trajectory is the forward kinematics of the joint path
  for (std::size_t i = 0; i < jp.size(); ++i) {
    const auto p = planar_fk(jp[i][0].get<double>(), jp[i][1].get<double>(), 0.5, 0.4);
    EXPECT_NEAR(xy[i][0].get<double>(), p[2][0], 1e-9) << i;
    EXPECT_NEAR(xy[i][1].get<double>(), p[2][1], 1e-9) << i;
  }
  // the end effector ends in the workspace cell of the goal (1 cm pixels from (-1, -1); the goal
  // sits inside its pixel, away from the boundaries)
  const auto last = planar_fk(jp.back()[0].get<double>(), jp.back()[1].get<double>(), 0.5, 0.4)[2];
  EXPECT_EQ(std::floor((last[0] + 1.0) / 0.01), std::floor((0.605 + 1.0) / 0.01));
  EXPECT_EQ(std::floor((last[1] + 1.0) / 0.01), std::floor((0.105 + 1.0) / 0.01));

  // every configuration along the path, at steps of at most 0.005 rad, is collision-free
  const Workcell wc = read_workcell();
  const double two_pi = 2.0 * 3.14159265358979323846;
  int checked = 0;
  for (std::size_t i = 0; i + 1 < jp.size(); ++i) {
    std::array<double, 2> a{jp[i][0].get<double>(), jp[i][1].get<double>()};
    std::array<double, 2> d{jp[i + 1][0].get<double>() - a[0], jp[i + 1][1].get<double>() - a[1]};
    for (double& x : d) x -= two_pi * std::round(x / two_pi);  // a step through the wrap at +-pi
    const int steps =
        std::max(1, static_cast<int>(std::ceil(std::max(std::abs(d[0]), std::abs(d[1])) / 0.005)));
    for (int s = 0; s < steps; ++s) {
      const double t = static_cast<double>(s) / steps;
      const auto p = planar_fk(a[0] + t * d[0], a[1] + t * d[1], 0.5, 0.4);
      ASSERT_FALSE(capsule_hits(wc, p[0], p[1], 0.05)) << "link 1 collides at path point " << i;
      ASSERT_FALSE(capsule_hits(wc, p[1], p[2], 0.04)) << "link 2 collides at path point " << i;
      ++checked;
    }
  }
  EXPECT_GT(checked, 100);

  // the C-space file: 128 x 128 uint8 cell codes (a .npy, format 1.0)
  std::ifstream npy(cs, std::ios::binary);
  std::string head(10, '\0');
  npy.read(head.data(), 10);
  ASSERT_EQ(head.substr(1, 5), "NUMPY");
  const auto hlen = static_cast<unsigned char>(head[8]) | (static_cast<unsigned char>(head[9]) << 8);
  std::string dict(static_cast<std::size_t>(hlen), '\0');
  npy.read(dict.data(), hlen);
  EXPECT_NE(dict.find("|u1"), std::string::npos) << dict;
  EXPECT_NE(dict.find("(128, 128)"), std::string::npos) << dict;
  std::vector<unsigned char> codes(128 * 128);
  npy.read(reinterpret_cast<char*>(codes.data()), static_cast<std::streamsize>(codes.size()));
  ASSERT_TRUE(npy.good());
  long blocked = 0;
  for (unsigned char c : codes) blocked += c == 1 || c == 2;
  EXPECT_GT(blocked, 128 * 128 / 20);  // the four blocks occupy a good part of the C-space
  EXPECT_LT(blocked, 128 * 128 * 9 / 10);
}

TEST(ArmCli, SpatialArmAroundTheBoxReachesItsGoal) {
  const auto r = run_cli("arm --boxes " + source_path("docs/data/arm_boxes.json") +
                         " --links 0.3,0.45,0.4 --widths 0.08,0.05,0.04 --limits=-2.5:2.5,-0.5:2.5,-2.8:2.8"
                         " --start-joints -1.2,0.3,-0.6 --goal-xyz 0.25,0.55,0.15 --cspace-res 32 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j["reached"].get<bool>()) << j["reason"];
  const auto& jp = j["joint_path"];
  const auto& xyz = j["xyz_path"];
  ASSERT_EQ(jp.size(), xyz.size());
  for (std::size_t i = 0; i < jp.size(); ++i) {
    const double q1 = jp[i][0].get<double>(), q2 = jp[i][1].get<double>(), q3 = jp[i][2].get<double>();
    // Spong §3.3.1 elbow manipulator on a 0.3 m column
    const double r_m = 0.45 * std::cos(q2) + 0.4 * std::cos(q2 + q3);
    const double z_m = 0.3 + 0.45 * std::sin(q2) + 0.4 * std::sin(q2 + q3);
    EXPECT_NEAR(xyz[i][0].get<double>(), r_m * std::cos(q1), 1e-9) << i;
    EXPECT_NEAR(xyz[i][1].get<double>(), r_m * std::sin(q1), 1e-9) << i;
    EXPECT_NEAR(xyz[i][2].get<double>(), z_m, 1e-9) << i;
    // inside the joint limits
    EXPECT_GE(q1, -2.5 - 1e-9);
    EXPECT_LE(q1, 2.5 + 1e-9);
  }
  // ends within the goal cube (2 cm side, the default --goal-size) around (0.25, 0.55, 0.15)
  const auto& e = xyz.back();
  EXPECT_NEAR(e[0].get<double>(), 0.25, 0.011);
  EXPECT_NEAR(e[1].get<double>(), 0.55, 0.011);
  EXPECT_NEAR(e[2].get<double>(), 0.15, 0.011);
}

TEST(ArmCli, BadInputExits2NamingTheOption) {
  const std::string ws = " --workspace " + source_path("docs/data/arm_workcell.yaml");
  struct Case {
    std::string args, needle;
  };
  const std::vector<Case> cases = {
      {ws + " --links 0.5 --start-joints 0 --goal-joints 1", "--links"},
      {ws + " --links 0.5,0.4 --start-joints 0,0,0 --goal-joints 1,1", "--start-joints"},
      {ws + " --links 0.5,-0.4 --start-joints 0,0 --goal-joints 1,1", "--links"},
      {" --workspace /nonexistent/cell.yaml --links 0.5,0.4 --start-joints 0,0 --goal-joints 1,1",
       "/nonexistent/cell.yaml"},
      {ws + " --links 0.5,0.4 --start-joints 0,0", "goal"},
      {ws + " --links 0.5,0.4 --start-joints 0,0 --goal-joints 1,1 --cspace-res 1", "--cspace-res"},
      {ws + " --links 0.5,0.4 --start-joints 0,0 --goal-joints 1,1 --k 1.5", "--k"},
  };
  for (const auto& c : cases) {
    const auto r = run_cli("arm" + c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << c.args << "\nstderr: " << r.err;
  }
}

}  // namespace
}  // namespace hfgrid
