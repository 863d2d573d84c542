// The .npy format as specified in numpy.lib.format (NEP 1, "A simple file format for NumPy
// arrays"): the magic "\x93NUMPY", a major and minor version byte, the header length (uint16 LE
// in version 1.0, uint32 LE in 2.0 and 3.0), an ASCII (3.0: UTF-8) Python dict literal with the
// keys 'descr', 'fortran_order' and 'shape', padded with spaces and a final '\n' so that the data
// starts at a multiple of 64 bytes, then the raw data.
#include "hfgrid/core/npy.h"

#include <algorithm>
#include <bit>
#include <cstring>

#include "hfgrid/core/error.h"
#include "hfgrid/core/map_io.h"
#include "io_util.h"

namespace hfgrid {

namespace {

constexpr std::string_view kMagic{"\x93NUMPY", 6};

/// A cursor over the header dict literal, with errors naming the file.
class DictParser {
 public:
  DictParser(std::string_view text, const std::string& path) : s_(text), path_(path) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(where(path_, 0, "bad .npy header: " + what + " in " + io::quote(s_)));
  }
  void skip_space() {
    while (pos_ < s_.size() && (s_[pos_] == ' ' || s_[pos_] == '\t' || s_[pos_] == '\n' || s_[pos_] == '\r'))
      ++pos_;
  }
  bool accept(char c) {
    skip_space();
    if (pos_ < s_.size() && s_[pos_] == c) {
      ++pos_;
      return true;
    }
    return false;
  }
  void expect(char c) {
    if (!accept(c)) fail(std::string("expected '") + c + "'");
  }
  std::string string_literal() {
    skip_space();
    if (pos_ >= s_.size() || (s_[pos_] != '\'' && s_[pos_] != '"')) fail("expected a string");
    const char q = s_[pos_++];
    const auto end = s_.find(q, pos_);
    if (end == std::string_view::npos) fail("unterminated string");
    std::string out(s_.substr(pos_, end - pos_));
    pos_ = end + 1;
    return out;
  }
  bool boolean() {
    skip_space();
    for (auto [word, value] :
         {std::pair{std::string_view("True"), true}, {std::string_view("False"), false}}) {
      if (s_.substr(pos_, word.size()) == word) {
        pos_ += word.size();
        return value;
      }
    }
    fail("expected True or False");
  }
  std::vector<Index> int_tuple() {
    expect('(');
    std::vector<Index> out;
    while (!accept(')')) {
      skip_space();
      std::size_t end = pos_;
      while (end < s_.size() && s_[end] >= '0' && s_[end] <= '9') ++end;
      const auto v = io::parse_int(s_.substr(pos_, end - pos_));
      if (!v) fail("expected a non-negative integer in the shape");
      out.push_back(*v);
      pos_ = end;
      if (!accept(',')) {
        expect(')');
        break;
      }
    }
    return out;
  }
  bool at_end() {
    skip_space();
    return pos_ == s_.size();
  }

 private:
  std::string_view s_;
  const std::string& path_;
  std::size_t pos_ = 0;
};

NpyHeader parse_header(std::string_view bytes, const std::string& path) {
  if (bytes.size() < 10 || bytes.substr(0, 6) != kMagic)
    throw InputError(where(path, 0, "not a .npy file (no \\x93NUMPY magic)"));
  NpyHeader h;
  h.major = static_cast<unsigned char>(bytes[6]);
  h.minor = static_cast<unsigned char>(bytes[7]);
  std::size_t header_len = 0;
  std::size_t prefix = 0;
  if (h.major == 1) {
    header_len = static_cast<unsigned char>(bytes[8]) | std::size_t{static_cast<unsigned char>(bytes[9])}
                                                            << 8;
    prefix = 10;
  } else if (h.major == 2 || h.major == 3) {
    if (bytes.size() < 12) throw InputError(where(path, 0, "truncated .npy header"));
    for (int i = 0; i < 4; ++i)
      header_len |= std::size_t{static_cast<unsigned char>(bytes[8 + i])} << (8 * i);
    prefix = 12;
  } else {
    throw InputError(where(path, 0,
                           "unsupported .npy format version " + std::to_string(h.major) + "." +
                               std::to_string(h.minor) + " (1.0, 2.0 and 3.0 are supported)"));
  }
  if (h.minor != 0)
    throw InputError(
        where(path, 0,
              "unsupported .npy format version " + std::to_string(h.major) + "." + std::to_string(h.minor)));
  if (bytes.size() < prefix + header_len)
    throw InputError(where(path, 0,
                           "truncated .npy header: " + std::to_string(header_len) + " bytes announced, " +
                               std::to_string(bytes.size() - prefix) + " present"));
  h.data_offset = prefix + header_len;

  DictParser p(bytes.substr(prefix, header_len), path);
  p.expect('{');
  bool have_descr = false, have_order = false, have_shape = false;
  while (!p.accept('}')) {
    const std::string key = p.string_literal();
    p.expect(':');
    if (key == "descr") {
      h.descr = p.string_literal();
      have_descr = true;
    } else if (key == "fortran_order") {
      h.fortran_order = p.boolean();
      have_order = true;
    } else if (key == "shape") {
      h.shape = p.int_tuple();
      have_shape = true;
    } else {
      p.fail("unexpected key '" + key + "'");
    }
    if (!p.accept(',')) {
      p.expect('}');
      break;
    }
  }
  if (!p.at_end()) p.fail("text after the dict");
  if (!have_descr) p.fail("no 'descr'");
  if (!have_order) p.fail("no 'fortran_order'");
  if (!have_shape) p.fail("no 'shape'");
  return h;
}

/// Checks the layout and returns the grid shape (x first) of a header; `item_size` in bytes.
GridShape check_layout(const NpyHeader& h, std::size_t file_size, std::size_t item_size,
                       const std::string& path, const InputLimits& limits) {
  if (h.fortran_order)
    throw InputError(where(path, 0,
                           "fortran_order is True; hfgrid reads C-order arrays only "
                           "(save np.ascontiguousarray(a))"));
  if (h.shape.empty()) throw InputError(where(path, 0, "a 0-dimensional array is not a grid"));
  if (h.shape.size() > static_cast<std::size_t>(kMaxDims))
    throw InputError(where(path, 0,
                           "array has " + std::to_string(h.shape.size()) + " dimensions, at most " +
                               std::to_string(kMaxDims) + " supported"));
  std::vector<Index> extents(h.shape.rbegin(), h.shape.rend());
  check_cell_limit(path, 0, extents, limits);
  GridShape shape;
  try {
    shape = GridShape(extents);
  } catch (const InputError& e) {
    throw InputError(where(path, 0, e.what()));
  }
  const std::size_t want = static_cast<std::size_t>(shape.size()) * item_size;
  const std::size_t have = file_size - h.data_offset;
  if (have < want)
    throw InputError(where(path, 0,
                           "truncated data: shape " + shape.to_string() + " needs " + std::to_string(want) +
                               " bytes, the file has " + std::to_string(have)));
  if (have > want)
    throw InputError(where(path, 0,
                           std::to_string(have - want) + " bytes after the data of shape " +
                               shape.to_string() + " (wrong shape?)"));
  return shape;
}

std::string shape_tuple(const GridShape& shape) {
  std::string s = "(";
  for (int a = shape.dims() - 1; a >= 0; --a) {
    s += std::to_string(shape.extent(a));
    if (a > 0 || shape.dims() == 1) s += ",";
    if (a > 0) s += " ";
  }
  return s + ")";
}

/// The version 1.0 preamble with the header padded so the data starts at a multiple of 64.
std::string make_preamble(const std::string& descr, const GridShape& shape) {
  std::string dict =
      "{'descr': '" + descr + "', 'fortran_order': False, 'shape': " + shape_tuple(shape) + ", }";
  const std::size_t unpadded = kMagic.size() + 4 + dict.size() + 1;
  dict.append((64 - unpadded % 64) % 64, ' ');
  dict += '\n';
  std::string out(kMagic);
  out += '\x01';
  out += '\x00';
  out += static_cast<char>(dict.size() & 0xff);
  out += static_cast<char>(dict.size() >> 8);
  return out + dict;
}

}  // namespace

NpyHeader read_npy_header(const std::string& path, const InputLimits& limits) {
  const std::string bytes = io::read_file(path, limits.max_raster_file_bytes());
  return parse_header(bytes, path);
}

Grid read_npy_grid(const std::string& path, const std::vector<int>& periodic, const InputLimits& limits) {
  const std::string bytes = io::read_file(path, limits.max_raster_file_bytes());
  const NpyHeader h = parse_header(bytes, path);
  if (h.descr != "|u1" && h.descr != "<u1" && h.descr != ">u1" && h.descr != "=u1" && h.descr != "u1")
    throw InputError(where(path, 0,
                           "dtype '" + h.descr +
                               "' is not uint8: a grid is an array of uint8 cell-kind codes "
                               "(save a.astype(np.uint8))"));
  Grid grid(check_layout(h, bytes.size(), 1, path, limits));
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data() + h.data_offset);
  // every code valid (a reduction, which vectorises): then the codes are the cells' kinds as stored
  static_assert(sizeof(CellKind) == 1 && cell_kind_code(CellKind::Source) == kCellKindCount - 1);
  unsigned char largest = 0;
  for (Index i = 0; i < grid.size(); ++i) largest = std::max(largest, data[i]);
  if (cell_kind_from_code(largest)) {
    std::memcpy(grid.cells().data(), data, static_cast<std::size_t>(grid.size()));
    apply_periodic(grid, periodic, path);
    return grid;
  }
  for (Index i = 0; i < grid.size(); ++i) {  // find the first bad code, for the message
    const auto kind = cell_kind_from_code(data[i]);
    if (!kind)
      throw InputError(where(path, 0,
                             "cell " + std::to_string(i) +
                                 " (x,y,... = " + format_coord(grid.shape().coord(i)) + ") has code " +
                                 std::to_string(data[i]) +
                                 ", not a cell-kind code (0 free, 1 "
                                 "dirichlet obstacle, 2 neumann obstacle, 3 goal, 4 source)"));
    grid[i] = *kind;
  }
  apply_periodic(grid, periodic, path);
  return grid;
}

std::vector<double> read_npy_field(const std::string& path, std::vector<Index>* extents,
                                   const InputLimits& limits) {
  const std::string bytes = io::read_file(path, limits.max_raster_file_bytes());
  const NpyHeader h = parse_header(bytes, path);
  bool big_endian = false;
  if (h.descr == "<f8") {
    big_endian = false;
  } else if (h.descr == ">f8") {
    big_endian = true;
  } else {
    throw InputError(where(path, 0, "dtype '" + h.descr + "' is not float64 ('<f8' or '>f8')"));
  }
  const GridShape shape = check_layout(h, bytes.size(), 8, path, limits);
  std::vector<double> values(static_cast<std::size_t>(shape.size()));
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data() + h.data_offset);
  for (std::size_t i = 0; i < values.size(); ++i) {
    std::uint64_t bits = 0;
    for (int b = 0; b < 8; ++b) {
      const int shift = big_endian ? 8 * (7 - b) : 8 * b;
      bits |= std::uint64_t{data[8 * i + static_cast<std::size_t>(b)]} << shift;
    }
    values[i] = std::bit_cast<double>(bits);
  }
  if (extents) *extents = shape.extents();
  return values;
}

void write_npy_grid(const std::string& path, const Grid& grid) {
  std::string out = make_preamble("|u1", grid.shape());
  out.reserve(out.size() + static_cast<std::size_t>(grid.size()));
  for (CellKind c : grid.cells()) out += static_cast<char>(cell_kind_code(c));
  io::write_file(path, out);
}

void write_npy_field(const std::string& path, const GridShape& shape, std::span<const double> values) {
  if (values.size() != static_cast<std::size_t>(shape.size()))
    throw InputError(where(path, 0,
                           "field has " + std::to_string(values.size()) + " values, the grid " +
                               shape.to_string() + " has " + std::to_string(shape.size()) + " cells"));
  std::string out = make_preamble("<f8", shape);
  const std::size_t head = out.size();
  out.resize(head + 8 * values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    const auto bits = std::bit_cast<std::uint64_t>(values[i]);
    for (int b = 0; b < 8; ++b)
      out[head + 8 * i + static_cast<std::size_t>(b)] = static_cast<char>((bits >> (8 * b)) & 0xff);
  }
  io::write_file(path, out);
}

}  // namespace hfgrid
