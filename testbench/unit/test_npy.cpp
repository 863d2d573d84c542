// .npy reading and writing, checked against bytes laid out by hand from the format spec
// (numpy.lib.format): magic, version, little-endian header length, dict, padding to 64, data.
#include <gtest/gtest.h>

#include <bit>
#include <cstring>

#include "hfgrid/core/npy.h"
#include "io_test_util.h"

namespace hfgrid {
namespace {

using test::expect_file_error;
using test::expect_input_error;
using test::TempDir;
using test::write_bytes;

/// A .npy file of format `major`.0 with `dict` padded to a multiple of 64, then `data`.
std::string make_npy(int major, const std::string& dict, const std::string& data, std::size_t align = 64) {
  const std::size_t prefix = major == 1 ? 10 : 12;
  std::string header = dict;
  while ((prefix + header.size() + 1) % align != 0) header += ' ';
  header += '\n';
  std::string out("\x93NUMPY", 6);
  out += static_cast<char>(major);
  out += '\0';
  const std::size_t n = header.size();
  out += static_cast<char>(n & 0xff);
  out += static_cast<char>((n >> 8) & 0xff);
  if (major != 1) {
    out += static_cast<char>((n >> 16) & 0xff);
    out += static_cast<char>((n >> 24) & 0xff);
  }
  return out + header + data;
}

std::string bytes_of(std::initializer_list<int> v) {
  std::string s;
  for (int b : v) s += static_cast<char>(b);
  return s;
}

TEST(Npy, Reads2DGridAsRowsOfX) {
  TempDir dir;
  // shape (2, 3): 2 rows (y) of 3 columns (x); element [y][x] at offset 3 y + x.
  const std::string data = bytes_of({0, 1, 2, 3, 4, 0});
  for (int major : {1, 2, 3}) {
    std::string name = "g";
    name += std::to_string(major);
    name += ".npy";
    const auto path = dir.file(name);
    write_bytes(path, make_npy(major, "{'descr': '|u1', 'fortran_order': False, 'shape': (2, 3), }", data));
    const Grid g = read_npy_grid(path);
    ASSERT_EQ(g.dims(), 2);
    EXPECT_EQ(g.shape().extent(0), 3);
    EXPECT_EQ(g.shape().extent(1), 2);
    for (Index y = 0; y < 2; ++y)
      for (Index x = 0; x < 3; ++x)
        EXPECT_EQ(cell_kind_code(g.at(Coord{x, y})),
                  static_cast<std::uint8_t>(data[static_cast<std::size_t>(3 * y + x)]))
            << "major " << major << " at " << x << "," << y;
  }
}

TEST(Npy, Reads3DAnd1DAndOldAlignment) {
  TempDir dir;
  // shape (2, 3, 4) = (Z, Y, X); element [z][y][x] at 12 z + 4 y + x.
  std::string data;
  for (int i = 0; i < 24; ++i) data += static_cast<char>(i % 5);
  // Keys in another order, double quotes, no trailing comma, 16-byte alignment (old numpy).
  const auto p3 = dir.file("g3.npy");
  write_bytes(p3,
              make_npy(1, "{\"shape\": (2,3,4), \"fortran_order\": False, \"descr\": \"<u1\"}", data, 16));
  const Grid g = read_npy_grid(p3, {0});
  ASSERT_EQ(g.shape().extents(), (std::vector<Index>{4, 3, 2}));
  EXPECT_TRUE(g.shape().periodic(0));
  EXPECT_FALSE(g.shape().periodic(1));
  for (Index z = 0; z < 2; ++z)
    for (Index y = 0; y < 3; ++y)
      for (Index x = 0; x < 4; ++x) EXPECT_EQ(cell_kind_code(g.at(Coord{x, y, z})), (12 * z + 4 * y + x) % 5);

  const auto p1 = dir.file("g1.npy");
  write_bytes(p1, make_npy(1, "{'descr': '|u1', 'fortran_order': False, 'shape': (5,), }",
                           bytes_of({1, 0, 0, 3, 1})));
  const Grid g1 = read_npy_grid(p1);
  ASSERT_EQ(g1.shape().extents(), (std::vector<Index>{5}));
  EXPECT_EQ(g1[3], CellKind::Goal);
  EXPECT_EQ(g1[0], CellKind::DirichletObstacle);
}

TEST(Npy, WritesGridInTheSpecifiedLayout) {
  TempDir dir;
  Grid g{GridShape({4, 3})};
  g.set(Coord{1, 0}, CellKind::DirichletObstacle);
  g.set(Coord{3, 2}, CellKind::Goal);
  g.set(Coord{0, 2}, CellKind::NeumannObstacle);
  const auto path = dir.file("w.npy");
  write_npy_grid(path, g);
  const std::string b = test::read_bytes(path);
  ASSERT_GE(b.size(), 10u);
  EXPECT_EQ(b.substr(0, 8), std::string("\x93NUMPY\x01\x00", 8));
  const std::size_t hlen =
      static_cast<unsigned char>(b[8]) | static_cast<std::size_t>(static_cast<unsigned char>(b[9])) << 8;
  EXPECT_EQ((10 + hlen) % 64, 0u);
  const std::string header = b.substr(10, hlen);
  EXPECT_NE(header.find("'descr': '|u1'"), std::string::npos) << header;
  EXPECT_NE(header.find("'fortran_order': False"), std::string::npos) << header;
  EXPECT_NE(header.find("'shape': (3, 4)"), std::string::npos) << header;
  EXPECT_EQ(header.back(), '\n');
  std::string expect(12, '\0');
  expect[1] = 1;          // (1,0)
  expect[4 * 2 + 3] = 3;  // (3,2)
  expect[4 * 2 + 0] = 2;  // (0,2)
  EXPECT_EQ(b.substr(10 + hlen), expect);
}

TEST(Npy, GridRoundTripAllKindsND) {
  TempDir dir;
  for (const std::vector<Index>& ext :
       {std::vector<Index>{7}, {5, 4}, {3, 4, 5}, {2, 3, 2, 3}, {2, 1, 2, 1, 2, 1, 2, 1}}) {
    Grid g{GridShape(ext)};
    for (Index i = 0; i < g.size(); ++i) g[i] = static_cast<CellKind>((i * 7 + 3) % kCellKindCount);
    const auto path = dir.file("rt.npy");
    write_npy_grid(path, g);
    const Grid back = read_npy_grid(path);
    EXPECT_EQ(back, g) << g.shape().to_string();
  }
}

TEST(Npy, FieldRoundTripAndByteLayout) {
  TempDir dir;
  const GridShape shape({3, 2});
  const std::vector<double> v{0.0, 1.5, -2.25, 1e-300, 0.1, 1.0 - 1e-12};
  const auto path = dir.file("f.npy");
  write_npy_field(path, shape, v);
  const std::string b = test::read_bytes(path);
  const std::size_t hlen =
      static_cast<unsigned char>(b[8]) | static_cast<std::size_t>(static_cast<unsigned char>(b[9])) << 8;
  EXPECT_NE(b.find("'descr': '<f8'"), std::string::npos);
  EXPECT_NE(b.find("'shape': (2, 3)"), std::string::npos);
  ASSERT_EQ(b.size(), 10 + hlen + 48);
  // 1.5 = 0x3FF8000000000000, little-endian: 00 .. 00 F8 3F.
  EXPECT_EQ(b.substr(10 + hlen + 8, 8), std::string("\0\0\0\0\0\0\xf8\x3f", 8));
  std::vector<Index> ext;
  const auto back = read_npy_field(path, &ext);
  EXPECT_EQ(ext, (std::vector<Index>{3, 2}));
  EXPECT_EQ(back, v);
}

TEST(Npy, ReadsBigEndianFloat) {
  TempDir dir;
  const auto path = dir.file("be.npy");
  // -2.0 = 0xC000000000000000 big-endian; 0.5 = 0x3FE0000000000000.
  write_bytes(path, make_npy(1, "{'descr': '>f8', 'fortran_order': False, 'shape': (2,), }",
                             std::string("\xc0\0\0\0\0\0\0\0\x3f\xe0\0\0\0\0\0\0", 16)));
  EXPECT_EQ(read_npy_field(path), (std::vector<double>{-2.0, 0.5}));
}

TEST(Npy, RejectsBadFiles) {
  TempDir dir;
  const std::string good_dict = "{'descr': '|u1', 'fortran_order': False, 'shape': (2, 2), }";
  const std::string four = bytes_of({0, 1, 0, 0});
  auto check = [&](const std::string& name, const std::string& bytes,
                   std::initializer_list<std::string> parts) {
    expect_file_error(
        dir, name, bytes, [](const std::string& path) { (void)read_npy_grid(path); }, parts);
  };
  check("magic.npy", "PK\x03\x04 not numpy at all", {"magic"});
  check("empty.npy", "", {"magic"});
  std::string v4 = make_npy(1, good_dict, four);
  v4[6] = '\x04';
  check("version.npy", v4, {"version 4.0"});
  check("fortran.npy", make_npy(1, "{'descr': '|u1', 'fortran_order': True, 'shape': (2, 2), }", four),
        {"fortran_order"});
  check("dtype.npy",
        make_npy(1, "{'descr': '<i4', 'fortran_order': False, 'shape': (2, 2), }", std::string(16, '\0')),
        {"dtype '<i4'", "uint8"});
  check("f8.npy",
        make_npy(1, "{'descr': '<f8', 'fortran_order': False, 'shape': (2, 2), }", std::string(32, '\0')),
        {"dtype '<f8'"});
  check("truncated.npy", make_npy(1, good_dict, bytes_of({0, 1, 0})), {"truncated", "needs 4", "has 3"});
  check("extra.npy", make_npy(1, good_dict, bytes_of({0, 1, 0, 0, 0})), {"1 bytes after"});
  check("noshape.npy", make_npy(1, "{'descr': '|u1', 'fortran_order': False, }", four), {"no 'shape'"});
  check("unterminated.npy", make_npy(1, "{'descr': '|u1, 'fortran_order': False, 'shape': (2, 2), }", four),
        {"bad .npy header"});
  check("garbage.npy", make_npy(1, "{'descr': '|u1', 'fortran_order': False, 'shape': (2, 2), } x", four),
        {"text after"});
  check("negshape.npy", make_npy(1, "{'descr': '|u1', 'fortran_order': False, 'shape': (-2, 2), }", four),
        {"shape"});
  check("zerod.npy", make_npy(1, "{'descr': '|u1', 'fortran_order': False, 'shape': (), }", bytes_of({0})),
        {"0-dimensional"});
  check("zero.npy", make_npy(1, "{'descr': '|u1', 'fortran_order': False, 'shape': (0, 2), }", ""),
        {"must be positive"});
  check("ninedim.npy",
        make_npy(1, "{'descr': '|u1', 'fortran_order': False, 'shape': (1,1,1,1,1,1,1,1,2), }",
                 bytes_of({0, 0})),
        {"9 dimensions"});
  check("huge.npy",
        make_npy(1, "{'descr': '|u1', 'fortran_order': False, 'shape': (100000, 100000, 100000), }", four),
        {"100000 x 100000 x 100000 = 1000000000000000 cells is more than the limit"});
  check("headerlen.npy", make_npy(1, good_dict, four).substr(0, 40), {"truncated .npy header"});
  // An invalid code names its flat index and coordinate: index 3 of shape (2, 2) is x,y = 1,1.
  check("code.npy", make_npy(1, good_dict, bytes_of({0, 1, 0, 9})), {"cell 3", "1,1", "code 9"});
  expect_input_error([&] { (void)read_npy_grid(dir.file("missing.npy")); },
                     {dir.file("missing.npy"), "cannot open"});
  expect_input_error([&] { (void)read_npy_field(dir.file("code.npy")); }, {"not float64"});
}

TEST(Npy, PeriodicAxisOutOfRangeAndBadWrites) {
  TempDir dir;
  const auto path = dir.file("p.npy");
  write_npy_grid(path, Grid{GridShape({2, 2})});
  expect_input_error([&] { (void)read_npy_grid(path, {2}); }, {path, "periodic axis 2"});
  expect_input_error([&] { write_npy_grid(dir.file("no/such/dir/x.npy"), Grid{GridShape({2})}); },
                     {"no/such/dir/x.npy", "cannot open for writing"});
  const std::vector<double> three{1, 2, 3};
  expect_input_error([&] { write_npy_field(dir.file("f.npy"), GridShape({2, 2}), three); }, {"3 values"});
}

}  // namespace
}  // namespace hfgrid
