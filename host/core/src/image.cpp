// Images, and the PGM format of netpbm (pgm(5), netpbm.sourceforge.net/doc/pgm.html): the magic
// "P5" (binary) or "P2" (plain), whitespace-separated width, height and maxval with '#' comments
// to the end of a line, one whitespace character, then the raster: width x height samples, top
// row first, 1 byte each when maxval < 256, else 2 bytes big-endian (P5), or decimal (P2).
#include "hfgrid/core/image.h"

#include "hfgrid/core/error.h"
#include "hfgrid/core/png_image.h"
#include "io_util.h"

namespace hfgrid {

double Image::shade(Index x, Index y, bool with_alpha) const {
  const int n = with_alpha ? channels : colour_channels();
  double sum = 0;
  for (int c = 0; c < n; ++c) sum += sample(x, y, c);
  return sum / (static_cast<double>(n) * max_value);
}

std::vector<double> grey_values(const Image& image) {
  std::vector<double> out(static_cast<std::size_t>(image.width * image.height));
  for (Index y = 0; y < image.height; ++y)
    for (Index x = 0; x < image.width; ++x)
      out[static_cast<std::size_t>(y * image.width + x)] = image.shade(x, y);
  return out;
}

namespace {

/// Reads the whitespace/comment-separated tokens of a netpbm header, tracking line numbers.
class PnmScanner {
 public:
  PnmScanner(std::string_view bytes, const std::string& path) : s_(bytes), path_(path) {}

  long line() const { return line_; }
  std::size_t pos() const { return pos_; }

  void skip_space_and_comments() {
    while (pos_ < s_.size()) {
      const char c = s_[pos_];
      if (c == '#') {
        while (pos_ < s_.size() && s_[pos_] != '\n') ++pos_;
      } else if (c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f') {
        if (c == '\n') ++line_;
        ++pos_;
      } else {
        break;
      }
    }
  }

  /// The next unsigned decimal number; `what` names it in errors.
  std::int64_t number(const std::string& what) {
    skip_space_and_comments();
    if (pos_ >= s_.size()) throw InputError(where(path_, line_, "truncated: no " + what));
    std::size_t end = pos_;
    while (end < s_.size() && !is_space(s_[end]) && s_[end] != '#') ++end;
    const std::string_view token = s_.substr(pos_, end - pos_);
    const auto v = io::parse_int(token);
    if (!v || token[0] == '+' || *v < 0)
      throw InputError(where(path_, line_, what + " " + io::quote(token) + " is not a non-negative integer"));
    pos_ = end;
    return *v;
  }

  /// After maxval: exactly one whitespace character separates the header from a P5 raster.
  void single_whitespace() {
    if (pos_ >= s_.size() || !is_space(s_[pos_]))
      throw InputError(where(path_, line_, "no whitespace after maxval"));
    if (s_[pos_] == '\n') ++line_;
    ++pos_;
  }

 private:
  static bool is_space(char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f';
  }
  std::string_view s_;
  const std::string& path_;
  std::size_t pos_ = 0;
  long line_ = 1;
};

}  // namespace

Image read_pgm(const std::string& path, const InputLimits& limits) {
  const std::string bytes = io::read_file(path, limits.max_raster_file_bytes());
  if (bytes.size() < 2 || bytes[0] != 'P' || (bytes[1] != '5' && bytes[1] != '2'))
    throw InputError(where(path, 1,
                           "not a PGM file (expected magic P5 or P2, found " +
                               io::quote(std::string_view(bytes).substr(0, 2)) + ")"));
  const bool plain = bytes[1] == '2';
  PnmScanner scan(std::string_view(bytes).substr(2), path);
  Image img;
  img.width = scan.number("width");
  img.height = scan.number("height");
  const auto maxval = scan.number("maxval");
  if (img.width <= 0 || img.height <= 0)
    throw InputError(where(
        path, scan.line(),
        "image size " + std::to_string(img.width) + "x" + std::to_string(img.height) + " is not positive"));
  if (maxval < 1 || maxval > 65535)
    throw InputError(where(path, scan.line(), "maxval " + std::to_string(maxval) + " is outside 1..65535"));
  check_cell_limit(path, scan.line(), {img.width, img.height}, limits);
  try {
    (void)GridShape({img.width, img.height});
  } catch (const InputError& e) {
    throw InputError(where(path, scan.line(), e.what()));
  }
  img.max_value = static_cast<int>(maxval);
  img.channels = 1;
  const auto n = static_cast<std::size_t>(img.width * img.height);
  const std::size_t bytes_per_sample = maxval < 256 ? 1 : 2;

  if (!plain) {
    scan.single_whitespace();
    const std::size_t start = 2 + scan.pos();
    const std::size_t need = n * bytes_per_sample;
    if (bytes.size() - start < need)
      throw InputError(where(path, 0,
                             "truncated raster: " + std::to_string(img.width) + "x" +
                                 std::to_string(img.height) + " needs " + std::to_string(need) +
                                 " bytes, the file has " + std::to_string(bytes.size() - start)));
    img.samples.resize(n);
    const auto* p = reinterpret_cast<const unsigned char*>(bytes.data() + start);
    for (std::size_t i = 0; i < n; ++i) {
      const unsigned v = bytes_per_sample == 1 ? p[i] : (unsigned{p[2 * i]} << 8 | p[2 * i + 1]);
      if (v > static_cast<unsigned>(maxval))
        throw InputError(where(path, 0,
                               "pixel " + std::to_string(i % static_cast<std::size_t>(img.width)) + "," +
                                   std::to_string(i / static_cast<std::size_t>(img.width)) + " is " +
                                   std::to_string(v) + ", above maxval " + std::to_string(maxval)));
      img.samples[i] = static_cast<std::uint16_t>(v);
    }
    return img;
  }
  // Plain PGM: each sample takes at least two bytes (a digit and a separator) but the last.
  if (bytes.size() < 2 * n)
    throw InputError(where(path, 0,
                           "truncated raster: " + std::to_string(img.width) + "x" +
                               std::to_string(img.height) + " samples cannot fit in " +
                               std::to_string(bytes.size()) + " bytes"));
  img.samples.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::string what = "pixel " + std::to_string(i % static_cast<std::size_t>(img.width)) + "," +
                             std::to_string(i / static_cast<std::size_t>(img.width));
    const auto v = scan.number(what);
    if (v > maxval)
      throw InputError(where(path, scan.line(),
                             what + " is " + std::to_string(v) + ", above maxval " + std::to_string(maxval)));
    img.samples[i] = static_cast<std::uint16_t>(v);
  }
  return img;
}

void write_pgm(const std::string& path, const Image& image) {
  if (image.channels != 1) throw InputError(where(path, 0, "PGM holds grey images only"));
  if (image.max_value < 1 || image.max_value > 65535)
    throw InputError(where(path, 0, "max value " + std::to_string(image.max_value) + " is outside 1..65535"));
  std::string out = "P5\n" + std::to_string(image.width) + " " + std::to_string(image.height) + "\n" +
                    std::to_string(image.max_value) + "\n";
  const bool wide = image.max_value > 255;
  out.reserve(out.size() + image.samples.size() * (wide ? 2 : 1));
  for (auto v : image.samples) {
    if (wide) out += static_cast<char>(v >> 8);
    out += static_cast<char>(v & 0xff);
  }
  io::write_file(path, out);
}

Image read_image(const std::string& path, const InputLimits& limits) {
  const std::string ext = io::lower_extension(path);
  if (ext == ".pgm") return read_pgm(path, limits);
  if (ext == ".png") return read_png(path, limits);
  throw InputError(where(path, 0, "unknown image extension " + io::quote(ext) + " (expected .pgm or .png)"));
}

}  // namespace hfgrid
