// Map formats: MovingAI .map/.scen, ROS map_server YAML + image, plain images, load_map()
// dispatch and save_map(). Every good file is written here and checked cell by cell against its
// text; every bad input must give an InputError naming the file and the line or field.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <sstream>

#include "hfgrid/core/image.h"
#include "hfgrid/core/map_io.h"
#include "hfgrid/core/npy.h"
#include "hfgrid/core/occupancy_grid.h"
#include "hfgrid/core/png_image.h"
#include "io_test_util.h"

namespace hfgrid {
namespace {

using test::expect_file_error;
using test::expect_input_error;
using test::TempDir;
using test::write_bytes;

/// The cell kind a MovingAI character stands for (the benchmark's documented table).
CellKind expected_kind(char c) {
  return (c == '.' || c == 'G' || c == 'S') ? CellKind::Free : CellKind::DirichletObstacle;
}

TEST(MovingAiMap, ReadsCellByCell) {
  TempDir dir;
  const std::vector<std::string> rows{".G@O.", "TWS..", "@@@@."};
  for (const std::string eol : {"\n", "\r\n"}) {
    std::string text = "type octile" + eol + "height 3" + eol + "width 5" + eol + "map" + eol;
    for (const auto& r : rows) text += r + eol;
    const auto path = dir.file("m.map");
    write_bytes(path, text);
    const Grid g = read_movingai_map(path);
    ASSERT_EQ(g.shape().extents(), (std::vector<Index>{5, 3}));
    for (Index y = 0; y < 3; ++y)
      for (Index x = 0; x < 5; ++x)
        EXPECT_EQ(g.at(Coord{x, y}),
                  expected_kind(rows[static_cast<std::size_t>(y)][static_cast<std::size_t>(x)]))
            << x << "," << y;
  }
  // No final newline, width before height, trailing blank lines.
  write_bytes(dir.file("n.map"), "type octile\nwidth 2\nheight 1\nmap\n.@");
  EXPECT_EQ(read_movingai_map(dir.file("n.map")).at(Coord{1, 0}), CellKind::DirichletObstacle);
  write_bytes(dir.file("t.map"), "type octile\nheight 1\nwidth 2\nmap\n@.\n\n\n");
  EXPECT_EQ(read_movingai_map(dir.file("t.map")).at(Coord{0, 0}), CellKind::DirichletObstacle);
}

TEST(MovingAiMap, BadInputNamesFileAndLine) {
  TempDir dir;
  auto check = [&](const std::string& name, const std::string& text,
                   std::initializer_list<std::string> parts) {
    expect_file_error(
        dir, name, text, [](const std::string& path) { (void)read_movingai_map(path); }, parts);
  };
  expect_input_error([&] { (void)read_movingai_map(dir.file("missing.map")); },
                     {dir.file("missing.map"), "cannot open"});
  check("empty.map", "", {"no 'map' line"});
  check("type.map", "type tile\nheight 1\nwidth 1\nmap\n.\n", {":1:", "type 'tile'"});
  check("notype.map", "height 1\nwidth 1\nmap\n.\n", {":3:", "no 'type octile'"});
  check("noheight.map", "type octile\nwidth 1\nmap\n.\n", {":3:", "no 'height'"});
  check("nowidth.map", "type octile\nheight 1\nmap\n.\n", {":3:", "no 'width'"});
  check("nomap.map", "type octile\nheight 1\nwidth 1\n", {"no 'map' line"});
  check("junk.map", "type octile\nheight 1\nsize 3\nmap\n", {":3:", "unexpected header line 'size 3'"});
  check("nonnum.map", "type octile\nheight abc\nwidth 1\nmap\n", {":2:", "height 'abc' is not an integer"});
  check("float.map", "type octile\nheight 2.5\nwidth 1\nmap\n", {":2:", "height '2.5'"});
  check("neg.map", "type octile\nheight 1\nwidth -3\nmap\n", {":3:", "width -3 is not positive"});
  check("zero.map", "type octile\nheight 0\nwidth 3\nmap\n", {":2:", "height 0 is not positive"});
  check("overflow.map", "type octile\nheight 99999999999999999999\nwidth 3\nmap\n",
        {":2:", "not an integer"});
  check("huge.map", "type octile\nheight 1000000000\nwidth 1000000000\nmap\n",
        {":4:", "1000000000 x 1000000000 = 1000000000000000000 cells is more than the limit"});
  check("dup.map", "type octile\nheight 1\nheight 1\nwidth 1\nmap\n.\n", {":3:", "second 'height'"});
  check("row.map", "type octile\nheight 2\nwidth 3\nmap\n...\n..\n",
        {":6:", "row 1 has 2 characters", "width 3"});
  check("long.map", "type octile\nheight 2\nwidth 3\nmap\n....\n...\n", {":5:", "row 0 has 4"});
  check("char.map", "type octile\nheight 2\nwidth 3\nmap\n...\n.x.\n", {":6:", "column 2", "'x'"});
  check("tab.map", "type octile\nheight 1\nwidth 3\nmap\n.\t.\n", {":5:", "column 2", "'\\x09'"});
  check("trunc.map", "type octile\nheight 3\nwidth 3\nmap\n...\n...\n",
        {"truncated", "announces 3 rows", "has 2"});
  check("extra.map", "type octile\nheight 1\nwidth 3\nmap\n...\n...\n", {":6:", "text after the 1 rows"});
}

TEST(MovingAiMap, WriteReadRoundTrip) {
  TempDir dir;
  Grid g{GridShape({4, 3})};
  g.set(Coord{0, 0}, CellKind::DirichletObstacle);
  g.set(Coord{3, 2}, CellKind::DirichletObstacle);
  write_movingai_map(dir.file("w.map"), g);
  EXPECT_EQ(test::read_bytes(dir.file("w.map")), "type octile\nheight 3\nwidth 4\nmap\n@...\n....\n...@\n");
  EXPECT_EQ(read_movingai_map(dir.file("w.map")), g);
  g.set(Coord{1, 1}, CellKind::Goal);
  expect_input_error([&] { write_movingai_map(dir.file("x.map"), g); }, {"x.map", "cell 1,1 is a goal"});
}

TEST(MovingAiScen, ScenariosOfAnotherMapAreRefused) {
  TempDir dir;
  const auto path = dir.file("s.scen");
  write_bytes(path, "version 1\n0\tm.map\t5\t3\t0\t0\t4\t2\t4.82842712\n1\tother.map\t5\t3\t4\t0\t0\t0\t4\n");
  expect_input_error([&] { (void)read_scenarios_for(path, "/some/dir/m.map"); },
                     {path + ":3:", "'other.map'", "/some/dir/m.map"});
  write_bytes(path, "version 1\n0\tm.map\t5\t3\t0\t0\t4\t2\t4.82842712\n");
  EXPECT_EQ(read_scenarios_for(path, "elsewhere/m.map").size(), 1u);  // same file name, other directory
}

TEST(MovingAiScen, ReadsRowsAndChecksThem) {
  TempDir dir;
  const auto path = dir.file("s.scen");
  write_bytes(path,
              "version 1\n"
              "0\tm.map\t5\t3\t0\t0\t4\t2\t4.82842712\n"
              "3\tm.map\t5\t3\t4\t0\t0\t0\t4\r\n"
              "\n\n");
  const auto s = read_scenarios(path);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].bucket, 0);
  EXPECT_EQ(s[0].map, "m.map");
  EXPECT_EQ(s[0].width, 5);
  EXPECT_EQ(s[0].height, 3);
  EXPECT_EQ(s[0].start, (Coord{0, 0}));
  EXPECT_EQ(s[0].goal, (Coord{4, 2}));
  EXPECT_DOUBLE_EQ(s[0].optimal_length, 4.82842712);
  EXPECT_EQ(s[0].line, 2);
  EXPECT_EQ(s[1].bucket, 3);
  EXPECT_EQ(s[1].start, (Coord{4, 0}));
  EXPECT_DOUBLE_EQ(s[1].optimal_length, 4.0);
  write_bytes(dir.file("v10.scen"), "version 1.0\n1\tx.map\t2\t2\t0\t0\t1\t1\t1.41421356\n");
  EXPECT_EQ(read_scenarios(dir.file("v10.scen")).size(), 1u);

  Grid g{GridShape({5, 3})};
  check_scenario(s[0], g, path);
  g.set(Coord{4, 2}, CellKind::DirichletObstacle);
  expect_input_error([&] { check_scenario(s[0], g, path); }, {path + ":2:", "goal 4,2"});
  expect_input_error(
      [&] {
        check_scenario(s[0], Grid{GridShape({4, 3})}, path);
      },
      {path + ":2:", "does not match"});
}

TEST(MovingAiScen, BadRowsNameTheirLine) {
  TempDir dir;
  auto check = [&](const std::string& name, const std::string& text,
                   std::initializer_list<std::string> parts) {
    expect_file_error(
        dir, name, text, [](const std::string& path) { (void)read_scenarios(path); }, parts);
  };
  const std::string ok = "0\tm.map\t5\t3\t0\t0\t4\t2\t4.8\n";
  expect_input_error([&] { (void)read_scenarios(dir.file("none.scen")); },
                     {dir.file("none.scen"), "cannot open"});
  check("empty.scen", "", {":1:", "empty"});
  check("version.scen", "version 2\n" + ok, {":1:", "version 1"});
  check("noversion.scen", ok, {":1:", "version 1"});
  check("fields.scen", "version 1\n" + ok + "0\tm.map\t5\t3\t0\t0\t4\t2\n",
        {":3:", "9 tab-separated", "found 8"});
  check("spaces.scen", "version 1\n0 m.map 5 3 0 0 4 2 4.8\n", {":2:", "found 1"});
  check("blank.scen", "version 1\n" + ok + "\n" + ok, {":3:", "found 1"});
  check("num.scen", "version 1\n" + ok + "0\tm.map\t5\tthree\t0\t0\t4\t2\t4.8\n", {":3:", "height 'three'"});
  check("neg.scen", "version 1\n0\tm.map\t5\t3\t-1\t0\t4\t2\t4.8\n", {":2:", "start x '-1'"});
  // "+-0": a '+' then from_chars' own '-' was read as 0 (found by fuzz_scen).
  check("plusminus.scen", "version 1\n0\tm.map\t5\t3\t+-0\t0\t4\t2\t4.8\n", {":2:", "start x '+-0'"});
  check("plusminus2.scen", "version 1\n0\tm.map\t5\t3\t0\t0\t4\t2\t+-4.8\n",
        {":2:", "optimal length '+-4.8'"});
  check("len.scen", "version 1\n0\tm.map\t5\t3\t0\t0\t4\t2\tabc\n", {":2:", "optimal length 'abc'"});
  check("outside.scen", "version 1\n0\tm.map\t5\t3\t0\t0\t5\t2\t4.8\n", {":2:", "goal 5,2 is outside"});
}

/// Counts the characters of the rows of a MovingAI file, independently of the reader.
struct CharCount {
  Index rows = 0, width = 0, blocked = 0, free = 0;
};
CharCount count_map_text(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  CharCount c;
  bool in_map = false;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!in_map) {
      in_map = line == "map";
      continue;
    }
    if (line.empty()) continue;
    ++c.rows;
    c.width = static_cast<Index>(line.size());
    for (char ch : line) {
      if (ch == '@' || ch == 'O' || ch == 'T' || ch == 'W') ++c.blocked;
      if (ch == '.' || ch == 'G' || ch == 'S') ++c.free;
    }
  }
  return c;
}

TEST(MovingAiMap, RealBenchmarkFiles) {
  const std::filesystem::path data(HFGRID_MOVINGAI_DIR);
  if (!std::filesystem::exists(data / "Berlin_1_256.map")) GTEST_SKIP() << "no MovingAI data at " << data;
  for (const char* name : {"Berlin_1_256", "Boston_2_256", "Denver_2_256", "Milan_2_256"}) {
    const std::string map_path = (data / (std::string(name) + ".map")).string();
    const Grid g = load_map(map_path);
    const CharCount c = count_map_text(test::read_bytes(map_path));
    ASSERT_EQ(g.shape().extents(), (std::vector<Index>{256, 256})) << name;
    EXPECT_EQ(c.rows, 256);
    EXPECT_EQ(c.width, 256);
    EXPECT_EQ(g.count(CellKind::DirichletObstacle), c.blocked) << name;
    EXPECT_EQ(g.count(CellKind::Free), c.free) << name;
    EXPECT_GT(c.blocked, 0);

    const std::string scen_path = map_path + ".scen";
    const auto scen = read_scenarios(scen_path);
    std::istringstream in(test::read_bytes(scen_path));
    std::string line;
    std::size_t rows = 0;
    std::getline(in, line);  // version
    while (std::getline(in, line))
      if (!line.empty() && line != "\r") ++rows;
    EXPECT_EQ(scen.size(), rows) << name;
    for (const auto& s : scen) {
      EXPECT_EQ(s.map, std::string(name) + ".map");
      check_scenario(s, g, scen_path);  // every start and goal is on a free cell
    }
  }
  // Berlin_1_256: 17996 '@' and 47540 '.' (counted with `tr | fold | sort | uniq -c`).
  const Grid berlin = load_map((data / "Berlin_1_256.map").string());
  EXPECT_EQ(berlin.count(CellKind::DirichletObstacle), 17996);
}

/// Writes a PGM image from rows of grey values (top row first).
void write_pgm_rows(const std::string& path, const std::vector<std::vector<int>>& rows, int maxval = 255) {
  Image img;
  img.height = static_cast<Index>(rows.size());
  img.width = static_cast<Index>(rows[0].size());
  img.max_value = maxval;
  for (const auto& r : rows)
    for (int v : r) img.samples.push_back(static_cast<std::uint16_t>(v));
  write_pgm(path, img);
}

TEST(RosMap, TrinaryThresholdsNegateAndMetadata) {
  TempDir dir;
  // p = (255 - v) / 255: v = 0 -> 1 (occupied), 254 -> 0.004 (free), 128 -> 0.498 (unknown),
  // 90 -> 0.647 (unknown: not above 0.65), 89 -> 0.651 (occupied), 205 -> 0.196 (not below
  // 0.196: unknown), 206 -> 0.192 (free).
  const std::vector<std::vector<int>> rows{{0, 254, 128, 90}, {89, 205, 206, 255}};
  std::filesystem::create_directories(dir.path() / "maps");
  write_pgm_rows(dir.file("maps/img.pgm"), rows);
  write_bytes(dir.file("maps/m.yaml"),
              "# a ROS map\n"
              "image: img.pgm   # relative to this file\n"
              "resolution: 0.050000\n"
              "origin: [-10.0, 2.5, 0.0]\n"
              "negate: 0\n"
              "occupied_thresh: 0.65\n"
              "free_thresh: 0.196\n");
  MapMetadata meta;
  const Grid g = load_map(dir.file("maps/m.yaml"), {}, &meta);
  ASSERT_EQ(g.shape().extents(), (std::vector<Index>{4, 2}));
  const CellKind F = CellKind::Free, B = CellKind::DirichletObstacle;
  const CellKind expect[2][4] = {{B, F, B, B}, {B, B, F, F}};
  for (Index y = 0; y < 2; ++y)
    for (Index x = 0; x < 4; ++x) EXPECT_EQ(g.at(Coord{x, y}), expect[y][x]) << x << "," << y;
  EXPECT_EQ(meta.format, "ros");
  EXPECT_TRUE(meta.metric);
  EXPECT_DOUBLE_EQ(meta.resolution_m, 0.05);
  EXPECT_EQ(meta.origin, (std::array<double, 3>{-10.0, 2.5, 0.0}));
  EXPECT_EQ(meta.mode, RosMapMode::Trinary);
  EXPECT_EQ(meta.unknown_cells, 3);
  EXPECT_EQ(meta.image, (dir.path() / "maps" / "img.pgm").string());
  // The lower-left cell (0, 1) has its centre half a cell from the origin.
  const auto w = meta.cell_to_world(0, 1, 2);
  EXPECT_NEAR(w[0], -10.0 + 0.025, 1e-12);
  EXPECT_NEAR(w[1], 2.5 + 0.025, 1e-12);
  const auto top_right = meta.cell_to_world(3, 0, 2);
  EXPECT_NEAR(top_right[0], -10.0 + 3.5 * 0.05, 1e-12);
  EXPECT_NEAR(top_right[1], 2.5 + 1.5 * 0.05, 1e-12);

  // negate: p = v / 255.
  write_bytes(dir.file("maps/n.yaml"),
              "image: img.pgm\nresolution: 1\norigin: [0, 0, 0]\nnegate: 1\noccupied_thresh: "
              "0.65\nfree_thresh: 0.196\n");
  const Grid n = load_map(dir.file("maps/n.yaml"));
  const CellKind expect_n[2][4] = {{F, B, B, B}, {B, B, B, B}};
  for (Index y = 0; y < 2; ++y)
    for (Index x = 0; x < 4; ++x) EXPECT_EQ(n.at(Coord{x, y}), expect_n[y][x]) << x << "," << y;
}

// map_server's world-to-map rule, by hand: in the map's own axes the cell index is the floor of
// the offset over the resolution, so a point on a face belongs to the cell above and to the right.
TEST(MapMetadata, CellAtWorldFollowsMapServerOnFacesCornersAndRotation) {
  MapMetadata m;
  m.metric = true;
  m.resolution_m = 0.5;
  m.origin = {10.0, 20.0, 0.0};
  // a 4 x 3 map: x in [10, 12), y in [20, 21.5); grid row 0 is the top row (y in [21, 21.5))
  EXPECT_EQ(m.cell_at_world(10.0, 20.0, 4, 3), (Coord{0, 2}));    // the origin: lower-left cell
  EXPECT_EQ(m.cell_at_world(10.5, 20.0, 4, 3), (Coord{1, 2}));    // on a vertical face: the right cell
  EXPECT_EQ(m.cell_at_world(10.25, 20.5, 4, 3), (Coord{0, 1}));   // on a horizontal face: the cell above
  EXPECT_EQ(m.cell_at_world(11.0, 21.0, 4, 3), (Coord{2, 0}));    // on a corner: above and right
  EXPECT_EQ(m.cell_at_world(11.99, 21.49, 4, 3), (Coord{3, 0}));  // the top-right cell
  EXPECT_FALSE(m.cell_at_world(12.0, 20.1, 4, 3));                // the right edge is outside
  EXPECT_FALSE(m.cell_at_world(10.1, 21.5, 4, 3));                // the top edge is outside
  EXPECT_FALSE(m.cell_at_world(9.999, 20.1, 4, 3));
  EXPECT_FALSE(m.cell_at_world(10.1, 19.999, 4, 3));
  // yaw = 90 degrees: the map's x axis points along world +y, its y axis along world -x
  m.origin = {1.0, 2.0, std::numbers::pi / 2};
  EXPECT_EQ(m.cell_at_world(0.9, 2.7, 4, 3), (Coord{1, 2}));  // local (0.7, 0.1)
  EXPECT_EQ(m.cell_at_world(0.2, 3.9, 4, 3), (Coord{3, 1}));  // local (1.9, 0.8)
  EXPECT_FALSE(m.cell_at_world(1.1, 2.7, 4, 3));              // local y < 0
  // every cell's centre maps back to that cell under any yaw
  for (double yaw : {0.0, 0.3, -2.0, 3.1}) {
    m.origin = {-3.0, 7.5, yaw};
    for (Index y = 0; y < 3; ++y)
      for (Index x = 0; x < 4; ++x) {
        const auto w = m.cell_to_world(static_cast<double>(x), static_cast<double>(y), 3);
        EXPECT_EQ(m.cell_at_world(w[0], w[1], 4, 3), (Coord{x, y})) << yaw << " " << x << "," << y;
      }
  }
}

// nav_msgs/OccupancyGrid: row 0 at the bottom, -1 unknown, map_server's thresholds on value / 100.
TEST(OccupancyGrid, ToAndFromGridsFlipRowsAndApplyTheThresholds) {
  const CellKind F = CellKind::Free, B = CellKind::DirichletObstacle;
  // 3 x 2: the bottom row first
  const std::vector<std::int8_t> data = {0,  100, -1,   // bottom row (grid row 1)
                                         19, 20,  66};  // top row (grid row 0)
  const Grid g = grid_from_occupancy(data, 3, 2);
  // 19 < 19.6: free; 20 between the thresholds: unknown, blocked; 66 > 65: occupied
  EXPECT_EQ(g.cells(), (std::vector<CellKind>{F, B, B, F, B, B}));
  OccupancyOptions open;
  open.unknown_free = true;
  EXPECT_EQ(grid_from_occupancy(data, 3, 2, open).cells(), (std::vector<CellKind>{F, F, B, F, B, F}));
  OccupancyOptions strict;
  strict.occupied_thresh = 0.5;
  strict.free_thresh = 0.1;
  EXPECT_EQ(grid_from_occupancy(std::vector<std::int8_t>{9, 10, 50, 51}, 4, 1, strict).cells(),
            (std::vector<CellKind>{F, B, B, B}));
  // back: obstacles 100, every other kind 0, bottom row first
  Grid k(GridShape({2, 2}));
  k[0] = CellKind::Goal;
  k[1] = CellKind::NeumannObstacle;
  k[2] = CellKind::DirichletObstacle;
  k[3] = CellKind::Free;
  EXPECT_EQ(occupancy_from_grid(k), (std::vector<std::int8_t>{100, 0, 0, 100}));
  EXPECT_EQ(grid_from_occupancy(occupancy_from_grid(g), 3, 2).cells(), g.cells());

  test::expect_input_error([&] { grid_from_occupancy(data, 4, 2); }, {"OccupancyGrid", "6 values", "4 x 2"});
  test::expect_input_error(
      [&] {
        grid_from_occupancy(std::vector<std::int8_t>{0, -2}, 2, 1);
      },
      {"value -2", "index 1"});
  test::expect_input_error([&] { grid_from_occupancy(std::vector<std::int8_t>{101}, 1, 1); }, {"value 101"});
  test::expect_input_error([&] { grid_from_occupancy({}, 0, 3); }, {"positive"});
  InputLimits small;
  small.max_cells = 5;
  test::expect_input_error([&] { grid_from_occupancy(data, 3, 2, {}, small); }, {"limit of 5"});
  test::expect_input_error([&] { grid_from_occupancy(data, Index{1} << 40, Index{1} << 40); }, {"limit"});
  OccupancyOptions bad;
  bad.free_thresh = 0.7;
  test::expect_input_error([&] { grid_from_occupancy(data, 3, 2, bad); }, {"thresholds"});
  test::expect_input_error([&] { occupancy_from_grid(Grid(GridShape({2, 2, 2}))); }, {"2-D"});
}

TEST(RosMap, ScaleRawAlphaAndRotation) {
  TempDir dir;
  // RGBA PNG: in trinary mode alpha is averaged in; in scale mode it is not.
  Image rgba;
  rgba.width = 3;
  rgba.height = 1;
  rgba.channels = 4;
  // white transparent; white opaque; mid grey opaque
  rgba.samples = {255, 255, 255, 0, 255, 255, 255, 255, 150, 150, 150, 255};
  write_png(dir.file("a.png"), rgba);
  const std::string keys =
      "resolution: 0.1\norigin: [1.0, 2.0, 1.5707963267948966]\nnegate: false\n"
      "occupied_thresh: 0.65\nfree_thresh: 0.25\n";
  write_bytes(dir.file("t.yaml"), "image: a.png\n" + keys);
  write_bytes(dir.file("s.yaml"), "image: a.png\nmode: scale\n" + keys);
  const CellKind F = CellKind::Free, B = CellKind::DirichletObstacle;
  // trinary: mean(255,255,255,0) = 191.25 -> p = 0.25, not below 0.25: unknown -> blocked.
  const Grid t = load_map(dir.file("t.yaml"));
  EXPECT_EQ(t.cells(), (std::vector<CellKind>{B, F, B}));
  // Grey + alpha in trinary mode: R = G = B = grey, so (3 * 255 + 100) / 4 = 216.25 -> p = 0.152,
  // free (a two-channel mean (255 + 100) / 2 would give p = 0.30, unknown).
  Image ga;
  ga.width = 1;
  ga.height = 1;
  ga.channels = 2;
  ga.samples = {255, 100};
  write_png(dir.file("ga.png"), ga);
  write_bytes(dir.file("ga.yaml"), "image: ga.png\n" + keys);
  EXPECT_EQ(load_map(dir.file("ga.yaml")).cells(), (std::vector<CellKind>{F}));
  // scale: alpha ignored -> free, free, p = 0.41 between thresholds (a scaled cost) -> blocked.
  MapMetadata meta;
  const Grid s = load_map(dir.file("s.yaml"), {}, &meta);
  EXPECT_EQ(s.cells(), (std::vector<CellKind>{F, F, B}));
  EXPECT_EQ(meta.mode, RosMapMode::Scale);
  EXPECT_EQ(meta.unknown_cells, 1);
  // yaw = 90 degrees: the map's x axis points along world y.
  const auto w = meta.cell_to_world(2, 0, 1);  // local (0.25, 0.05)
  EXPECT_NEAR(w[0], 1.0 - 0.05, 1e-12);
  EXPECT_NEAR(w[1], 2.0 + 0.25, 1e-12);
  const auto back = meta.world_to_cell(w[0], w[1], 1);
  EXPECT_NEAR(back[0], 2.0, 1e-12);
  EXPECT_NEAR(back[1], 0.0, 1e-12);

  // raw: the value is the occupancy: 0 free, 100 occupied, 255 (-1) unknown, 50 not free.
  write_pgm_rows(dir.file("r.pgm"), {{0, 100, 255, 50, 1}});
  write_bytes(dir.file("r.yaml"), "image: r.pgm\nmode: raw\n" + keys);
  EXPECT_EQ(load_map(dir.file("r.yaml")).cells(), (std::vector<CellKind>{F, B, B, B, B}));
  // 16-bit PGM: the grey level is normalised by maxval.
  write_pgm_rows(dir.file("w.pgm"), {{65535, 0, 32768}}, 65535);
  write_bytes(dir.file("w.yaml"), "image: \"w.pgm\"\n" + keys);
  EXPECT_EQ(load_map(dir.file("w.yaml")).cells(), (std::vector<CellKind>{F, B, B}));
}

TEST(RosMap, BadYamlNamesKeyAndLine) {
  TempDir dir;
  write_pgm_rows(dir.file("i.pgm"), {{0, 255}});
  const std::string base =
      "image: i.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\n"
      "free_thresh: 0.196\n";
  auto check = [&](const std::string& name, const std::string& text,
                   std::initializer_list<std::string> parts) {
    expect_file_error(
        dir, name, text, [](const std::string& path) { (void)load_map(path); }, parts);
  };
  auto replace = [&](const std::string& key, const std::string& line) {
    std::string s = base;
    const auto at = s.find(key + ":");
    const auto end = s.find('\n', at);
    return s.replace(at, end - at, line);
  };
  auto without = [&](const std::string& key) {
    std::string s = base;
    const auto at = s.find(key + ":");
    return s.erase(at, s.find('\n', at) - at + 1);
  };
  check("ok.yaml", base + "bogus: [", {":7:", "YAML syntax", "end of sequence flow not found"});
  check("res.yaml", replace("resolution", "resolution: fine"),
        {":2:", "resolution", "'fine' is not a number"});
  check("resneg.yaml", replace("resolution", "resolution: -1"), {":2:", "not positive"});
  check("origin.yaml", replace("origin", "origin: [0, zero, 0]"), {":3:", "origin: element 1 'zero'"});
  check("origin2.yaml", replace("origin", "origin: [0, 0]"), {":3:", "[x, y, yaw]"});
  check("negate.yaml", replace("negate", "negate: maybe"), {":4:", "negate"});
  check("occ.yaml", replace("occupied_thresh", "occupied_thresh: high"),
        {":5:", "occupied_thresh", "'high'"});
  check("occ2.yaml", replace("occupied_thresh", "occupied_thresh: 1.5"), {":5:", "outside [0, 1]"});
  check("order.yaml", replace("free_thresh", "free_thresh: 0.9"), {":6:", "exceeds occupied_thresh"});
  check("mode.yaml", base + "mode: fancy\n", {":7:", "mode", "'fancy'"});
  for (const char* key : {"image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh"})
    check(std::string("no_") + key + ".yaml", without(key), {std::string("missing key '") + key + "'"});
  check("dup.yaml", base + "resolution: 1\n", {":7:", "duplicate key 'resolution'"});
  check("indent.yaml", base + "  nested: 1\n", {":7:", "YAML syntax", "illegal map value"});
  check("noval.yaml", base + "just text\n", {":7:", "unknown key 'just text'"});
  // A misspelt key is refused, not silently the default (here: trinary instead of raw).
  check("Mode.yaml", base + "Mode: raw\n", {":7:", "unknown key 'Mode'", "case-sensitive"});
  check("list.yaml", "- image\n- resolution\n", {"expected a mapping"});
  check("empty.yaml", "", {"expected a mapping"});
  check("map.yaml", base + "mode: {a: 1}\n", {":7:", "mode: expected a value or a list, found a mapping"});
  check("nest.yaml", replace("origin", "origin: [[0, 0], 0, 0]"),
        {":3:", "list elements must be plain values"});
  check("img.yaml", replace("image", "image: nothere.pgm"), {":1:", "image", "nothere.pgm", "cannot open"});
  check("imgext.yaml", replace("image", "image: i.bmp"), {":1:", "unknown image extension"});
  write_bytes(dir.file("bad.pgm"), "P5\n2 2\n255\n\x01");
  check("badimg.yaml", replace("image", "image: bad.pgm"), {":1:", "bad.pgm", "truncated"});
}

TEST(RosMap, PyYamlBlockListsQuotesCommentsAndDocumentMarker) {
  // yaml.safe_dump's default style: block lists, and what people add by hand: quotes, comments,
  // a document marker. The origin must come out exactly.
  TempDir dir;
  write_pgm_rows(dir.file("i.pgm"), {{0, 255}});
  write_bytes(dir.file("m.yaml"),
              "---\n# saved by a script\nfree_thresh: 0.196\nimage: 'i.pgm'\nmode: \"trinary\"\nnegate: 0\n"
              "occupied_thresh: 0.65\norigin:\n- -12.5\n- 3.25   # metres\n- 0.5\nresolution: 0.05\n");
  MapMetadata meta;
  const Grid g = load_map(dir.file("m.yaml"), {}, &meta);
  EXPECT_EQ(meta.origin, (std::array<double, 3>{-12.5, 3.25, 0.5}));
  EXPECT_EQ(meta.resolution_m, 0.05);
  EXPECT_EQ(meta.mode, RosMapMode::Trinary);
  ASSERT_EQ(g.size(), 2);
  EXPECT_EQ(g[0], CellKind::DirichletObstacle);
  EXPECT_EQ(g[1], CellKind::Free);
}

TEST(ImageMap, DarkIsBlockedThresholdAndInvert) {
  TempDir dir;
  write_pgm_rows(dir.file("i.pgm"), {{0, 127, 128, 255}, {200, 50, 255, 10}});
  const CellKind F = CellKind::Free, B = CellKind::DirichletObstacle;
  // grey / 255 < 0.5 -> blocked: 127/255 = 0.498 blocked, 128/255 = 0.502 free.
  EXPECT_EQ(load_map(dir.file("i.pgm")).cells(), (std::vector<CellKind>{B, B, F, F, F, B, F, B}));
  MapLoadOptions inv;
  inv.invert = true;
  EXPECT_EQ(load_map(dir.file("i.pgm"), inv).cells(), (std::vector<CellKind>{F, F, B, B, B, F, B, F}));
  MapLoadOptions th;
  th.threshold = 0.9;  // 200/255 = 0.78 now blocked
  EXPECT_EQ(load_map(dir.file("i.pgm"), th).cells(), (std::vector<CellKind>{B, B, B, F, B, B, F, B}));
  // PNG RGB: the mean of the channels.
  Image rgb;
  rgb.width = 2;
  rgb.height = 1;
  rgb.channels = 3;
  rgb.samples = {255, 0, 0, 255, 255, 0};  // mean 85 -> blocked; mean 170 -> free
  write_png(dir.file("c.png"), rgb);
  MapMetadata meta;
  EXPECT_EQ(load_map(dir.file("c.png"), {}, &meta).cells(), (std::vector<CellKind>{B, F}));
  EXPECT_EQ(meta.format, "png");
  EXPECT_FALSE(meta.metric);
  MapLoadOptions bad;
  bad.threshold = 1.5;
  expect_input_error([&] { (void)load_map(dir.file("i.pgm"), bad); }, {"i.pgm", "threshold"});
}

TEST(LoadMap, DispatchPeriodicAndSave) {
  TempDir dir;
  Grid g{GridShape({5, 4})};
  g.set(Coord{1, 2}, CellKind::DirichletObstacle);
  g.set(Coord{4, 0}, CellKind::DirichletObstacle);
  for (const char* ext : {".map", ".npy", ".pgm", ".png", ".yaml"}) {
    const auto path = dir.file(std::string("g") + ext);
    save_map(path, g);
    MapLoadOptions opt;
    opt.periodic = {1};
    const Grid back = load_map(path, opt);
    EXPECT_EQ(back.cells(), g.cells()) << ext;
    EXPECT_TRUE(back.shape().periodic(1)) << ext;
    EXPECT_FALSE(back.shape().periodic(0)) << ext;
  }
  // A ROS map keeps its metadata.
  MapMetadata meta;
  meta.resolution_m = 0.025;
  meta.origin = {-3.5, 1.25, 0.5};
  write_ros_map(dir.file("r.yaml"), g, meta);
  MapMetadata back;
  EXPECT_EQ(load_map(dir.file("r.yaml"), {}, &back).cells(), g.cells());
  EXPECT_EQ(back.resolution_m, 0.025);
  EXPECT_EQ(back.origin, meta.origin);
  EXPECT_EQ(back.image, (dir.path() / "r.pgm").string());
  EXPECT_EQ(read_pgm(dir.file("r.pgm")).samples[0], 254);
  // Upper-case extensions work.
  save_map(dir.file("G.MAP"), g);
  EXPECT_EQ(load_map(dir.file("G.MAP")).cells(), g.cells());
  // .npy keeps every kind and any dimension; the others refuse what they cannot hold.
  Grid k{GridShape({2, 2, 2})};
  k[3] = CellKind::NeumannObstacle;
  k[5] = CellKind::Source;
  save_map(dir.file("k.npy"), k);
  EXPECT_EQ(load_map(dir.file("k.npy")), k);
  expect_input_error([&] { save_map(dir.file("k.map"), k); }, {"k.map", "2-D"});
  expect_input_error([&] { save_map(dir.file("k.png"), k); }, {"k.png", "2-D"});
  Grid n{GridShape({2, 2})};
  n[1] = CellKind::NeumannObstacle;
  expect_input_error([&] { save_map(dir.file("n.pgm"), n); }, {"n.pgm", "neumann-obstacle", "use .npy"});
  expect_input_error([&] { save_map(dir.file("n.txt"), n); }, {"n.txt", "unknown map format"});
  expect_input_error([&] { (void)load_map(dir.file("g.bmp")); }, {"g.bmp", "unknown map format '.bmp'"});
  expect_input_error([&] { (void)load_map(dir.file("noext")); }, {"noext", "(no extension)"});
  std::filesystem::create_directories(dir.path() / "d.map");
  std::filesystem::create_directories(dir.path() / "d.png");
  expect_input_error([&] { (void)load_map(dir.file("d.map")); }, {"d.map", "is a directory"});
  expect_input_error([&] { (void)load_map(dir.file("d.png")); }, {"d.png", "is a directory"});
  MapLoadOptions p;
  p.periodic = {2};
  expect_input_error([&] { (void)load_map(dir.file("g.map"), p); }, {"g.map", "periodic axis 2"});
}

}  // namespace
}  // namespace hfgrid
