// Size limits before allocation, regular files only, and bounded reads (input_limits.h,
// docs/maps.md "Bad input and limits"). Each bad file is tiny and announces something huge; the
// reader must refuse it by its header, naming the file and the limit, before it allocates.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <filesystem>

#include "hfgrid/core/image.h"
#include "hfgrid/core/input_limits.h"
#include "hfgrid/core/map_io.h"
#include "hfgrid/core/npy.h"
#include "hfgrid/core/png_image.h"
#include "io_test_util.h"

namespace hfgrid {
namespace {

using test::expect_input_error;
using test::TempDir;
using test::write_bytes;

TEST(InputLimits, CellLimitIsCheckedWithoutOverflow) {
  const InputLimits def;
  EXPECT_EQ(def.max_cells, Index{1} << 28);
  EXPECT_NO_THROW(check_cell_limit("f", 0, {16384, 16384}, def));  // exactly 2^28
  expect_input_error(
      [&] {
        check_cell_limit("f", 3, {16385, 16384}, def);
      },
      {"16385 x 16384 = 268451840 cells", "limit of 268435456 cells", "--max-cells"}, "f:3: ");
  // 2^40 x 2^40 x 2^40 overflows 64 bits: the check must not.
  const Index big = Index{1} << 40;
  expect_input_error([&] { check_cell_limit("f", 0, {big, big, big}, def); }, {"more than the limit"}, "f: ");
  InputLimits small;
  small.max_cells = 100;
  EXPECT_NO_THROW(check_cell_limit("f", 0, {10, 10}, small));
  expect_input_error([&] { check_cell_limit("f", 0, {10, 11}, small); }, {"limit of 100 cells"});
  EXPECT_EQ(small.max_raster_file_bytes(), 800u + (1u << 20));
}

TEST(InputLimits, ProcessDefaultIsSetAndRefusesNonsense) {
  const InputLimits saved = default_input_limits();
  InputLimits l;
  l.max_cells = 1000;
  set_default_input_limits(l);
  EXPECT_EQ(default_input_limits().max_cells, 1000);
  EXPECT_EQ(MapLoadOptions{}.limits.max_cells, 1000);  // a default argument reads it at the call
  set_default_input_limits(saved);
  l.max_cells = 0;
  expect_input_error([&] { set_default_input_limits(l); }, {"max cells 0"});
  l.max_cells = GridShape::kMaxCells + 1;
  expect_input_error([&] { set_default_input_limits(l); }, {"outside"});
  l = {};
  l.max_text_bytes = 0;
  expect_input_error([&] { set_default_input_limits(l); }, {"max text bytes"});
  EXPECT_EQ(default_input_limits().max_cells, saved.max_cells);
}

TEST(InputLimits, MovingAiHeaderOfFourBillionColumnsIsRefusedByItsHeader) {
  TempDir dir;
  const auto path = dir.file("wide.map");
  const std::string text = "type octile\nheight 1\nwidth 4294967296\nmap\n....\n";
  write_bytes(path, text);
  expect_input_error([&] { (void)read_movingai_map(path); },
                     {":4:", "4294967296 x 1 = 4294967296 cells", "limit of 268435456"}, path);
  // Under a raised limit the file's own length refuses it: each cell is a byte of the file.
  InputLimits raised;
  raised.max_cells = Index{1} << 33;
  expect_input_error(
      [&] { (void)read_movingai_map(path, raised); },
      {":4:", "truncated", "4294967296 x 1 cells", "the file has " + std::to_string(text.size()) + " bytes"},
      path);
  // The same map with the limit lowered below its size.
  write_bytes(path, "type octile\nheight 2\nwidth 3\nmap\n...\n.@.\n");
  InputLimits low;
  low.max_cells = 5;
  expect_input_error([&] { (void)read_movingai_map(path, low); }, {"3 x 2 = 6 cells", "limit of 5"}, path);
  EXPECT_EQ(read_movingai_map(path).size(), 6);
}

TEST(InputLimits, OnlyRegularFilesAreRead) {
  TempDir dir;
  const auto zero = dir.file("zero.map");
  std::filesystem::create_symlink("/dev/zero", zero);
  expect_input_error([&] { (void)read_movingai_map(zero); }, {"a character device", "not a regular file"},
                     zero);
  const auto fifo = dir.file("pipe.scen");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // No writer ever opens the FIFO: a reader that waited for one would hang here.
  expect_input_error([&] { (void)read_scenarios(fifo); }, {"a FIFO"}, fifo);
  std::filesystem::create_directory(dir.file("d.yaml"));
  expect_input_error([&] { (void)read_ros_map(dir.file("d.yaml")); }, {"a directory"});
  expect_input_error([&] { (void)load_map(dir.file("missing.npy")); }, {"cannot open", "No such file"});
  // A link to a regular file is followed.
  write_bytes(dir.file("real.map"), "type octile\nheight 1\nwidth 2\nmap\n.@\n");
  std::filesystem::create_symlink(dir.file("real.map"), dir.file("link.map"));
  EXPECT_EQ(read_movingai_map(dir.file("link.map")).size(), 2);
}

TEST(InputLimits, TextFilesAboveTheByteLimitAreNotRead) {
  TempDir dir;
  std::string scen = "version 1\n";
  for (int i = 0; i < 20; ++i) scen += "0\tm.map\t4\t4\t0\t0\t3\t3\t4.24264069\n";
  write_bytes(dir.file("s.scen"), scen);
  InputLimits l;
  l.max_text_bytes = 100;
  expect_input_error([&] { (void)read_scenarios(dir.file("s.scen"), l); },
                     {"is " + std::to_string(scen.size()) + " bytes", "limit of 100"}, dir.file("s.scen"));
  EXPECT_EQ(read_scenarios(dir.file("s.scen")).size(), 20u);
  EXPECT_EQ(read_input_file(dir.file("s.scen"), scen.size()), scen);
  expect_input_error([&] { (void)read_input_file(dir.file("s.scen"), scen.size() - 1); },
                     {"more than the limit"});
}

// A file the caller holds open (the sweep's locked CSV): read whole from offset 0 whatever the
// descriptor's position, which stays where it was; the byte limit applies before the read.
TEST(InputLimits, AnOpenFileIsReadWholeAndItsPositionKept) {
  TempDir dir;
  const std::string text = "run_key,n\nabc,16\n";
  write_bytes(dir.file("r.csv"), text);
  const int fd = ::open(dir.file("r.csv").c_str(), O_RDONLY | O_CLOEXEC);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::lseek(fd, 5, SEEK_SET), 5);
  EXPECT_EQ(read_input_fd(fd, dir.file("r.csv"), text.size()), text);
  EXPECT_EQ(::lseek(fd, 0, SEEK_CUR), 5) << "the position is the caller's";
  expect_input_error([&] { (void)read_input_fd(fd, dir.file("r.csv"), text.size() - 1); },
                     {"is " + std::to_string(text.size()) + " bytes", "more than the limit"},
                     dir.file("r.csv"));
  ::close(fd);
}

TEST(InputLimits, PgmAndNpyHeadersAreCheckedBeforeTheRaster) {
  TempDir dir;
  test::expect_file_error(dir, "big.pgm", "P5\n100000 100000\n255\n\x01\x02",
                          [](const std::string& p) { (void)read_pgm(p); },
                          {":3:", "100000 x 100000", "limit of 268435456"});
  test::expect_file_error(dir, "big2.pgm", "P2\n20000 20000 255\n0 0 0\n",
                          [](const std::string& p) { (void)load_map(p); },
                          {"20000 x 20000 = 400000000 cells"});
  // .npy: a version 1.0 header announcing (100000, 100000) uint8 and no data.
  std::string dict = "{'descr': '|u1', 'fortran_order': False, 'shape': (100000, 100000), }";
  dict.append((64 - (10 + dict.size() + 1) % 64) % 64, ' ');
  dict += '\n';
  std::string npy = std::string("\x93NUMPY\x01\x00", 8);
  npy += static_cast<char>(dict.size() & 0xff);
  npy += static_cast<char>(dict.size() >> 8);
  npy += dict;
  test::expect_file_error(dir, "big.npy", npy, [](const std::string& p) { (void)read_npy_grid(p); },
                          {"100000 x 100000 = 10000000000 cells", "limit"});
}

/// A valid 1x1 grey PNG whose IHDR is then rewritten to `w` x `h` (with its CRC recomputed, so
/// only the size is wrong): the smallest file that announces a huge image.
std::string png_announcing(const TempDir& dir, std::uint32_t w, std::uint32_t h) {
  Image one;
  one.width = one.height = 1;
  one.samples = {255};
  write_png(dir.file("one.png"), one);
  std::string bytes = test::read_bytes(dir.file("one.png"));
  // signature (8), IHDR length (4), "IHDR" (4), width (4), height (4), ... CRC over type + data.
  for (int i = 0; i < 4; ++i) {
    bytes[16 + i] = static_cast<char>(w >> (24 - 8 * i));
    bytes[20 + i] = static_cast<char>(h >> (24 - 8 * i));
  }
  const auto crc =
      static_cast<std::uint32_t>(::crc32(0, reinterpret_cast<const Bytef*>(bytes.data() + 12), 17));
  for (int i = 0; i < 4; ++i) bytes[29 + i] = static_cast<char>(crc >> (24 - 8 * i));
  return bytes;
}

/// `png` (a whole file) with a chunk of type `type` announcing `length` bytes inserted after IHDR
/// (which ends at byte 33), its data absent.
std::string with_chunk_after_ihdr(const std::string& png, const char* type, std::uint32_t length) {
  std::string chunk;
  for (int i = 0; i < 4; ++i) chunk += static_cast<char>(length >> (24 - 8 * i));
  chunk += type;
  return png.substr(0, 33) + chunk + png.substr(33);
}

TEST(InputLimits, PngChunksLongerThanTheFileAreRefusedBeforeLibpngAllocatesThem) {
  // A 1x1 PNG with a tEXt chunk header announcing 1 GiB: libpng 1.6.39 allocated and zeroed the
  // whole gigabyte before it noticed the file's end (found by fuzz_png).
  TempDir dir;
  Image one;
  one.width = one.height = 1;
  one.samples = {255};
  write_png(dir.file("one.png"), one);
  const std::string good = test::read_bytes(dir.file("one.png"));
  for (const char* type : {"tEXt", "zTXt", "iTXt", "IDAT"}) {
    SCOPED_TRACE(type);
    test::expect_file_error(
        dir, std::string(type) + ".png", with_chunk_after_ihdr(good, type, 0x40000000u),
        [](const std::string& p) { (void)read_png(p); },
        {"bad PNG: chunk '" + std::string(type) + "' at byte 33 announces 1073741824 bytes",
         "truncated or corrupt"});
  }
}

TEST(InputLimits, PngIsCheckedBeforeItsRasterIsAllocated) {
  TempDir dir;
  // 1,000,000 x 1,000,000 in a 70-byte file: refused by libpng's user limits or the cell limit.
  test::expect_file_error(dir, "huge.png", png_announcing(dir, 1000000, 1000000),
                          [](const std::string& p) { (void)read_png(p); }, {"bad PNG"});
  // 20000 x 20000 (4e8 cells) is within the 2^31 side limit but above 2^28 cells.
  test::expect_file_error(dir, "big.png", png_announcing(dir, 20000, 20000),
                          [](const std::string& p) { (void)read_png(p); },
                          {"bad PNG", "20000x20000 = 400000000 cells", "limit of 268435456"});
  // 10000 x 10000 (1e8 cells) is within the cell limit, but no deflate stream of a 70-byte file
  // holds 1e8 bytes (RFC 1951 compresses at most 1032:1): corrupt, refused before allocating.
  test::expect_file_error(dir, "short.png", png_announcing(dir, 10000, 10000),
                          [](const std::string& p) { (void)read_png(p); },
                          {"bad PNG", "10000x10000 cannot be stored in", "truncated or corrupt"});
  // A real, well-compressed 2000 x 2000 white image (4e6 cells in a few kB): read under the
  // default limit, refused under a limit of 1e6 cells.
  Image white;
  white.width = white.height = 2000;
  white.samples.assign(2000 * 2000, 255);
  write_png(dir.file("white.png"), white);
  EXPECT_LT(std::filesystem::file_size(dir.file("white.png")), 100000u);
  InputLimits l;
  l.max_cells = 1000000;
  expect_input_error([&] { (void)read_png(dir.file("white.png"), l); }, {"limit of 1000000 cells"});
  const Image back = read_png(dir.file("white.png"));
  EXPECT_EQ(back.width, 2000);
  EXPECT_EQ(back.samples, white.samples);
}

}  // namespace
}  // namespace hfgrid
