// PNG and PGM reading (every PNG colour type and depth, written here with libpng directly), PNG
// writing, the viridis colour map against matplotlib's published table, and the pictures.
#include <gtest/gtest.h>
#include <png.h>
#include <zlib.h>

#include <cmath>
#include <csetjmp>
#include <cstdio>

#include "hfgrid/core/colormap.h"
#include "hfgrid/core/image.h"
#include "hfgrid/core/map_io.h"
#include "hfgrid/core/png_image.h"
#include "io_test_util.h"

namespace hfgrid {
namespace {

using test::expect_file_error;
using test::expect_input_error;
using test::TempDir;
using test::write_bytes;

struct RawPng {
  int width = 0, height = 0, color_type = PNG_COLOR_TYPE_GRAY, bit_depth = 8;
  std::vector<unsigned char> data;  // packed rows as PNG stores them (16-bit big-endian)
  std::vector<png_color> palette;
  std::vector<unsigned char> trns_alpha;  // palette transparency
  bool interlace = false;
};

bool write_raw_png_impl(std::FILE* fp, const RawPng* p, png_bytep* rows) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_init_io(png, fp);
  png_set_IHDR(png, info, static_cast<png_uint_32>(p->width), static_cast<png_uint_32>(p->height),
               p->bit_depth, p->color_type, p->interlace ? PNG_INTERLACE_ADAM7 : PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  if (!p->palette.empty())
    png_set_PLTE(png, info, const_cast<png_colorp>(p->palette.data()), static_cast<int>(p->palette.size()));
  if (!p->trns_alpha.empty())
    png_set_tRNS(png, info, const_cast<png_bytep>(p->trns_alpha.data()),
                 static_cast<int>(p->trns_alpha.size()), nullptr);
  png_write_info(png, info);
  png_write_image(png, rows);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

void write_raw_png(const std::string& path, RawPng p) {
  const std::size_t rowbytes = p.data.size() / static_cast<std::size_t>(p.height);
  std::vector<png_bytep> rows;
  for (int y = 0; y < p.height; ++y) rows.push_back(p.data.data() + static_cast<std::size_t>(y) * rowbytes);
  std::FILE* fp = std::fopen(path.c_str(), "wb");
  ASSERT_NE(fp, nullptr);
  const bool ok = write_raw_png_impl(fp, &p, rows.data());
  std::fclose(fp);
  ASSERT_TRUE(ok);
}

TEST(Png, ReadsEveryColourType) {
  TempDir dir;
  // 3x2 grey 8-bit.
  {
    RawPng p{3, 2, PNG_COLOR_TYPE_GRAY, 8, {0, 100, 255, 7, 8, 9}, {}, {}, false};
    write_raw_png(dir.file("g8.png"), p);
    const Image img = read_png(dir.file("g8.png"));
    ASSERT_EQ(img.width, 3);
    ASSERT_EQ(img.height, 2);
    ASSERT_EQ(img.channels, 1);
    EXPECT_EQ(img.max_value, 255);
    EXPECT_EQ(img.samples, (std::vector<std::uint16_t>{0, 100, 255, 7, 8, 9}));
    EXPECT_DOUBLE_EQ(img.shade(1, 0), 100.0 / 255);
  }
  // The same, Adam7-interlaced.
  {
    RawPng p{3, 2, PNG_COLOR_TYPE_GRAY, 8, {0, 100, 255, 7, 8, 9}, {}, {}, true};
    write_raw_png(dir.file("g8i.png"), p);
    EXPECT_EQ(read_png(dir.file("g8i.png")).samples, (std::vector<std::uint16_t>{0, 100, 255, 7, 8, 9}));
  }
  // Grey 1-bit: 0b10100000 -> 255, 0, 255 (expanded to 8 bits).
  {
    RawPng p{3, 1, PNG_COLOR_TYPE_GRAY, 1, {0xa0}, {}, {}, false};
    write_raw_png(dir.file("g1.png"), p);
    EXPECT_EQ(read_png(dir.file("g1.png")).samples, (std::vector<std::uint16_t>{255, 0, 255}));
  }
  // Grey 16-bit, big-endian samples 0x1234 and 0xfffe.
  {
    RawPng p{2, 1, PNG_COLOR_TYPE_GRAY, 16, {0x12, 0x34, 0xff, 0xfe}, {}, {}, false};
    write_raw_png(dir.file("g16.png"), p);
    const Image img = read_png(dir.file("g16.png"));
    EXPECT_EQ(img.max_value, 65535);
    EXPECT_EQ(img.samples, (std::vector<std::uint16_t>{0x1234, 0xfffe}));
  }
  // Grey + alpha.
  {
    RawPng p{2, 1, PNG_COLOR_TYPE_GRAY_ALPHA, 8, {10, 255, 200, 0}, {}, {}, false};
    write_raw_png(dir.file("ga.png"), p);
    const Image img = read_png(dir.file("ga.png"));
    EXPECT_EQ(img.channels, 2);
    EXPECT_EQ(img.samples, (std::vector<std::uint16_t>{10, 255, 200, 0}));
    EXPECT_DOUBLE_EQ(img.shade(1, 0), 200.0 / 255);        // alpha ignored
    EXPECT_DOUBLE_EQ(img.shade(1, 0, true), 100.0 / 255);  // alpha averaged in
  }
  // RGB and RGBA (16-bit).
  {
    RawPng p{1, 2, PNG_COLOR_TYPE_RGB, 8, {30, 60, 90, 255, 0, 0}, {}, {}, false};
    write_raw_png(dir.file("rgb.png"), p);
    const Image img = read_png(dir.file("rgb.png"));
    EXPECT_EQ(img.channels, 3);
    EXPECT_DOUBLE_EQ(img.shade(0, 0), 60.0 / 255);
    EXPECT_DOUBLE_EQ(img.shade(0, 1), 85.0 / 255);
    RawPng q{1, 1, PNG_COLOR_TYPE_RGB_ALPHA, 16, {0, 1, 0, 2, 0, 3, 0xff, 0xff}, {}, {}, false};
    write_raw_png(dir.file("rgba16.png"), q);
    const Image i16 = read_png(dir.file("rgba16.png"));
    EXPECT_EQ(i16.channels, 4);
    EXPECT_EQ(i16.samples, (std::vector<std::uint16_t>{1, 2, 3, 65535}));
  }
  // Palette, 4-bit indices, with transparency on entry 1.
  {
    RawPng p{
        3,        1,    PNG_COLOR_TYPE_PALETTE, 4, {0x01, 0x20}, {{0, 0, 0}, {255, 255, 255}, {10, 20, 30}},
        {255, 0}, false};
    write_raw_png(dir.file("pal.png"), p);
    const Image img = read_png(dir.file("pal.png"));
    ASSERT_EQ(img.channels, 4);
    EXPECT_EQ(img.samples, (std::vector<std::uint16_t>{0, 0, 0, 255, 255, 255, 255, 0, 10, 20, 30, 255}));
  }
  // Palette without transparency: RGB.
  {
    RawPng p{2, 1, PNG_COLOR_TYPE_PALETTE, 8, {1, 0}, {{1, 2, 3}, {200, 210, 220}}, {}, false};
    write_raw_png(dir.file("pal8.png"), p);
    const Image img = read_png(dir.file("pal8.png"));
    ASSERT_EQ(img.channels, 3);
    EXPECT_EQ(img.samples, (std::vector<std::uint16_t>{200, 210, 220, 1, 2, 3}));
  }
}

TEST(Png, WriteReadRoundTrip) {
  TempDir dir;
  for (int channels = 1; channels <= 4; ++channels)
    for (int max : {255, 65535}) {
      Image img;
      img.width = 5;
      img.height = 3;
      img.channels = channels;
      img.max_value = max;
      for (int i = 0; i < 15 * channels; ++i)
        img.samples.push_back(static_cast<std::uint16_t>((i * 4099 + 7) % (max + 1)));
      const auto path = dir.file("rt.png");
      write_png(path, img);
      const Image back = read_png(path);
      EXPECT_EQ(back.channels, channels);
      EXPECT_EQ(back.max_value, max);
      EXPECT_EQ(back.samples, img.samples) << channels << " channels, max " << max;
    }
}

TEST(Png, RejectsBadPngs) {
  TempDir dir;
  write_bytes(dir.file("text.png"), "this is not a png");
  expect_input_error([&] { (void)read_png(dir.file("text.png")); }, {dir.file("text.png"), "not a PNG"});
  expect_input_error([&] { (void)read_png(dir.file("none.png")); }, {dir.file("none.png"), "cannot open"});
  RawPng p{16, 16, PNG_COLOR_TYPE_GRAY, 8, std::vector<unsigned char>(256, 7), {}, {}, false};
  write_raw_png(dir.file("ok.png"), p);
  const std::string whole = test::read_bytes(dir.file("ok.png"));
  write_bytes(dir.file("cut.png"), whole.substr(0, whole.size() / 2));
  expect_input_error([&] { (void)read_png(dir.file("cut.png")); }, {dir.file("cut.png"), "bad PNG"});
  std::string corrupt = whole;
  corrupt[40] = static_cast<char>(corrupt[40] ^ 0x55);  // inside IHDR/IDAT: CRC mismatch
  write_bytes(dir.file("crc.png"), corrupt);
  expect_input_error([&] { (void)read_png(dir.file("crc.png")); }, {dir.file("crc.png"), "bad PNG"});
  // IHDR patched to 100000 x 100000 (with a valid CRC): refused before the raster is allocated.
  std::string big = whole;
  for (int off : {16, 20}) {
    const unsigned v = 100000;
    for (int b = 0; b < 4; ++b)
      big[static_cast<std::size_t>(off + b)] = static_cast<char>((v >> (24 - 8 * b)) & 0xff);
  }
  const auto crc = crc32(crc32(0, nullptr, 0), reinterpret_cast<const Bytef*>(big.data() + 12), 17);
  for (int b = 0; b < 4; ++b)
    big[static_cast<std::size_t>(29 + b)] = static_cast<char>((crc >> (24 - 8 * b)) & 0xff);
  write_bytes(dir.file("big.png"), big);
  expect_input_error([&] { (void)read_png(dir.file("big.png")); },
                     {dir.file("big.png"), "100000x100000", "more than the limit"});
  Image img;
  img.width = img.height = 1;
  img.samples = {0};
  expect_input_error([&] { write_png(dir.file("no/dir/x.png"), img); },
                     {"no/dir/x.png", "cannot open for writing"});
  img.max_value = 1000;
  expect_input_error([&] { write_png(dir.file("x.png"), img); }, {"x.png", "8 bit"});
}

TEST(Pgm, ReadsBinaryAndPlain8And16Bit) {
  TempDir dir;
  write_bytes(dir.file("p5.pgm"),
              std::string("P5\n# a comment\n3 2\n255\n") + std::string("\x00\x80\xff\x01\x02\x03", 6));
  Image a = read_pgm(dir.file("p5.pgm"));
  EXPECT_EQ(a.width, 3);
  EXPECT_EQ(a.height, 2);
  EXPECT_EQ(a.samples, (std::vector<std::uint16_t>{0, 128, 255, 1, 2, 3}));
  write_bytes(dir.file("p5w.pgm"), std::string("P5 2 1 65535\n") + std::string("\x12\x34\xff\xff", 4));
  Image b = read_pgm(dir.file("p5w.pgm"));
  EXPECT_EQ(b.max_value, 65535);
  EXPECT_EQ(b.samples, (std::vector<std::uint16_t>{0x1234, 0xffff}));
  write_bytes(dir.file("p2.pgm"), "P2\n# plain\n2 2\n1000\n0 999 # comment\n1000\n5\n");
  Image c = read_pgm(dir.file("p2.pgm"));
  EXPECT_EQ(c.max_value, 1000);
  EXPECT_EQ(c.samples, (std::vector<std::uint16_t>{0, 999, 1000, 5}));
  EXPECT_DOUBLE_EQ(c.shade(1, 0), 0.999);
  // write_pgm round trip, 8 and 16 bit.
  for (int max : {255, 65535}) {
    Image d;
    d.width = 2;
    d.height = 2;
    d.max_value = max;
    d.samples = {0, 1, static_cast<std::uint16_t>(max / 2), static_cast<std::uint16_t>(max)};
    write_pgm(dir.file("w.pgm"), d);
    EXPECT_EQ(read_pgm(dir.file("w.pgm")).samples, d.samples);
  }
}

TEST(Pgm, RejectsBadPgms) {
  TempDir dir;
  auto check = [&](const std::string& name, const std::string& bytes,
                   std::initializer_list<std::string> parts) {
    expect_file_error(
        dir, name, bytes, [](const std::string& path) { (void)read_pgm(path); }, parts);
  };
  check("p6.pgm", "P6\n1 1\n255\nabc", {"P5 or P2", "'P6'"});
  check("width.pgm", "P5\nx 2\n255\n", {":2:", "width 'x'"});
  check("nomax.pgm", "P5\n2 2\n", {"truncated", "maxval"});
  check("max0.pgm", "P5\n2 2\n0\n", {"maxval 0"});
  check("zero.pgm", "P5\n0 2\n255\n", {"not positive"});
  check("short.pgm", "P5\n2 2\n255\n\x01\x02", {"truncated raster", "needs 4", "has 2"});
  check("shortp2.pgm", "P2\n3 3\n255\n1 2 3 4 5 6 7\n", {"truncated"});
  check("above.pgm", "P2\n2 1\n10\n3 11\n", {":4:", "pixel 1,0 is 11, above maxval 10"});
  check("nonnum.pgm", "P2\n2 1\n10\n3 x\n", {":4:", "pixel 1,0 'x'"});
  check("huge.pgm", "P5\n4000000000 4000000000\n255\n", {"4000000000 x 4000000000", "more than the limit"});
}

TEST(Viridis, MatchesMatplotlibTable) {
  // viridis(5) = #440154 #3b528b #21918c #5ec962 #fde725: matplotlib's table (BIDS/colormap,
  // CC0) at 0, 1/4, 1/2, 3/4 and 1, as published by R's viridisLite and matplotlib's docs.
  const struct {
    double t;
    int r, g, b;
  } ref[] = {{0.0, 0x44, 0x01, 0x54},
             {0.25, 0x3b, 0x52, 0x8b},
             {0.5, 0x21, 0x91, 0x8c},
             {0.75, 0x5e, 0xc9, 0x62},
             {1.0, 0xfd, 0xe7, 0x25}};
  for (const auto& e : ref) {
    const auto c = viridis(e.t);
    EXPECT_NEAR(c[0], e.r / 255.0, 0.02) << e.t;
    EXPECT_NEAR(c[1], e.g / 255.0, 0.02) << e.t;
    EXPECT_NEAR(c[2], e.b / 255.0, 0.02) << e.t;
    const auto c8 = viridis_rgb8(e.t);
    EXPECT_NEAR(c8[0], e.r, 6) << e.t;
    EXPECT_NEAR(c8[1], e.g, 6) << e.t;
    EXPECT_NEAR(c8[2], e.b, 6) << e.t;
  }
  // Perceptually ordered: lightness (here simply G, which dominates luminance) rises monotonically.
  double last = -1;
  for (int i = 0; i <= 255; ++i) {
    const double g = viridis(i / 255.0)[1];
    EXPECT_GT(g, last) << i;
    last = g;
  }
}

TEST(Picture, GridColoursAndScale) {
  Grid g{GridShape({3, 2})};
  g.set(Coord{1, 0}, CellKind::DirichletObstacle);
  g.set(Coord{2, 0}, CellKind::NeumannObstacle);
  g.set(Coord{0, 1}, CellKind::NeumannObstacle);
  g.set(Coord{1, 1}, CellKind::Source);
  SliceOptions view;
  view.scale = 2;
  const Image img = render_grid(g, view);
  ASSERT_EQ(img.width, 6);
  ASSERT_EQ(img.height, 4);
  const CellPalette pal;
  auto px = [&](Index x, Index y) {
    return Rgb{static_cast<std::uint8_t>(img.sample(x, y, 0)), static_cast<std::uint8_t>(img.sample(x, y, 1)),
               static_cast<std::uint8_t>(img.sample(x, y, 2))};
  };
  EXPECT_EQ(px(0, 0), pal.free);
  EXPECT_EQ(px(1, 1), pal.free);
  EXPECT_EQ(px(2, 0), pal.dirichlet);
  EXPECT_EQ(px(3, 1), pal.dirichlet);
  EXPECT_EQ(px(5, 1), pal.neumann);
  EXPECT_EQ(px(0, 2), pal.neumann);
  EXPECT_EQ(px(3, 3), pal.source);
  EXPECT_EQ(px(5, 3), pal.free);
  // A goal is its cell in red and a red ring of radius max(5, 3 scale) px about its centre.
  Grid one{GridShape({9, 9})};
  one.set(Coord{4, 4}, CellKind::Goal);
  const Image ring = render_grid(one);
  auto rpx = [&](Index x, Index y) {
    return Rgb{static_cast<std::uint8_t>(ring.sample(x, y, 0)),
               static_cast<std::uint8_t>(ring.sample(x, y, 1)),
               static_cast<std::uint8_t>(ring.sample(x, y, 2))};
  };
  EXPECT_EQ(rpx(4, 4), pal.goal);
  EXPECT_EQ(rpx(0, 4), pal.goal);  // centre distance 4
  EXPECT_EQ(rpx(4, 8), pal.goal);
  EXPECT_EQ(rpx(2, 4), pal.free);  // inside the ring
  EXPECT_EQ(rpx(0, 0), pal.free);  // outside it
  // All five colours differ.
  const Rgb all[] = {pal.free, pal.dirichlet, pal.neumann, pal.goal, pal.source};
  for (int i = 0; i < 5; ++i)
    for (int j = i + 1; j < 5; ++j) EXPECT_NE(all[i], all[j]);
}

TEST(Picture, FieldColoursLogScaleSliceAndPaths) {
  TempDir dir;
  // 3-D grid 4x1x2; the slice z = 1 holds values 0, 0.5, 0.9, obstacle.
  Grid g{GridShape({4, 1, 2})};
  g.set(Coord{3, 0, 1}, CellKind::DirichletObstacle);
  g.set(Coord{0, 0, 0}, CellKind::Goal);
  std::vector<double> v(8, 0.0);
  v[4] = 0.0;
  v[5] = 0.5;
  v[6] = 0.9;
  v[7] = 1.0;
  FieldPngOptions opt;
  opt.view.slice = {1};
  Image img = render_field(g, v, opt);
  ASSERT_EQ(img.width, 4);
  ASSERT_EQ(img.height, 1);
  auto px = [&](const Image& im, Index x, Index y) {
    return Rgb{static_cast<std::uint8_t>(im.sample(x, y, 0)), static_cast<std::uint8_t>(im.sample(x, y, 1)),
               static_cast<std::uint8_t>(im.sample(x, y, 2))};
  };
  // Linear range over the free cells: [0, 0.9].
  EXPECT_EQ(px(img, 0, 0), viridis_rgb8(0.0));
  EXPECT_EQ(px(img, 1, 0), viridis_rgb8(0.5 / 0.9));
  EXPECT_EQ(px(img, 2, 0), viridis_rgb8(1.0));
  EXPECT_EQ(px(img, 3, 0), CellPalette{}.dirichlet);
  // log10(1 - v): 0, -0.301, -1 -> range [-1, 0].
  opt.scale = FieldScale::LogOneMinus;
  img = render_field(g, v, opt);
  EXPECT_EQ(px(img, 0, 0), viridis_rgb8(1.0));
  EXPECT_EQ(px(img, 1, 0), viridis_rgb8((std::log10(0.5) + 1) / 1));
  EXPECT_EQ(px(img, 2, 0), viridis_rgb8(0.0));
  // log10(v) of 0, 0.5, 0.9: -inf clips low, range [log10 0.5, log10 0.9].
  opt.scale = FieldScale::Log10;
  img = render_field(g, v, opt);
  EXPECT_EQ(px(img, 0, 0), viridis_rgb8(0.0));
  EXPECT_EQ(px(img, 1, 0), viridis_rgb8(0.0));
  EXPECT_EQ(px(img, 2, 0), viridis_rgb8(1.0));
  // Fixed range; slice 0 shows the goal.
  opt.scale = FieldScale::Linear;
  opt.vmin = 0.0;
  opt.vmax = 2.0;
  img = render_field(g, v, opt);
  EXPECT_EQ(px(img, 1, 0), viridis_rgb8(0.25));
  opt.view.slice = {0};
  img = render_field(g, v, opt);
  EXPECT_EQ(px(img, 0, 0), CellPalette{}.goal);

  // A path along row 2 of a 5x5 empty grid at scale 3: cell centres (x, 2) are pixels (3x + 1, 7).
  Grid e{GridShape({5, 5})};
  std::vector<double> zero(25, 0.0);
  FieldPngOptions po;
  po.view.scale = 3;
  po.path_width_px = 1;
  po.paths = {{{0.0, 2.0}, {4.0, 2.0}}};
  img = render_field(e, zero, po);
  ASSERT_EQ(img.width, 15);
  for (Index x = 1; x <= 13; ++x) EXPECT_EQ(px(img, x, 7), po.path_colour) << x;
  EXPECT_NE(px(img, 1, 6), po.path_colour);
  EXPECT_NE(px(img, 1, 8), po.path_colour);
  EXPECT_NE(px(img, 0, 7), po.path_colour);
  EXPECT_NE(px(img, 14, 7), po.path_colour);

  // Points far outside the picture are clipped, not a crash.
  po.paths = {{{-1e15, 2.0}, {1e15, 2.0}}, {{1e14, -1e14}}};
  img = render_field(e, zero, po);
  for (Index x = 0; x < 15; ++x) EXPECT_EQ(px(img, x, 7), po.path_colour) << x;
  po.paths = {{{0.0, 2.0}, {4.0, 2.0}}};
  img = render_field(e, zero, po);
  // Written and read back.
  write_field_png(dir.file("f.png"), e, zero, po);
  const Image back = read_png(dir.file("f.png"));
  EXPECT_EQ(back.samples, img.samples);
  write_grid_png(dir.file("g.png"), g, 2, {1});
  const Image gb = read_png(dir.file("g.png"));
  EXPECT_EQ(gb.width, 8);
  EXPECT_EQ(gb.height, 2);
}

TEST(Picture, RejectsBadOptions) {
  TempDir dir;
  Grid g{GridShape({4, 3, 2})};
  std::vector<double> v(24, 0.0);
  expect_input_error([&] { write_grid_png(dir.file("a.png"), g, 0); }, {"a.png", "scale 0"});
  expect_input_error([&] { write_grid_png(dir.file("a.png"), g, 1, {2}); },
                     {"a.png", "slice coordinate 2 of axis 2"});
  expect_input_error([&] { write_grid_png(dir.file("a.png"), g, 1, {0, 0}); }, {"2 slice coordinates"});
  expect_input_error([&] { write_field_png(dir.file("b.png"), g, std::vector<double>(5, 0.0)); },
                     {"b.png", "5 values"});
  expect_input_error([&] { write_field_png(dir.file("no/dir/b.png"), g, v); }, {"no/dir/b.png"});
  FieldPngOptions opt;
  opt.paths = {{{0.0, std::nan("")}}};
  expect_input_error([&] { write_field_png(dir.file("c.png"), g, v, opt); }, {"not finite"});
  opt.paths = {{{0.0, 1e300}}};
  expect_input_error([&] { write_field_png(dir.file("c.png"), g, v, opt); }, {"beyond 1e15"});
  expect_input_error(
      [&] {
        write_grid_png(dir.file("big.png"), Grid{GridShape({300, 300})}, 64);
      },
      {"too large"});
}

}  // namespace
}  // namespace hfgrid
