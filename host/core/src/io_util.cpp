#include "io_util.h"

#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "hfgrid/core/error.h"

namespace hfgrid::io {

std::string read_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(where(path, 0, "cannot open: is a directory"));
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int err = errno;
    throw InputError(
        where(path, 0, std::string("cannot open: ") + (err ? std::strerror(err) : "unknown error")));
  }
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw InputError(where(path, 0, "read error"));
  return std::move(buffer).str();
}

void write_file(const std::string& path, std::string_view data) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw InputError(where(path, 0, std::string("cannot open for writing: ") + std::strerror(errno)));
  const std::size_t n = std::fwrite(data.data(), 1, data.size(), f);
  const int err = errno;
  const bool close_failed = std::fclose(f) != 0;
  if (n != data.size() || close_failed)
    throw InputError(where(path, 0, std::string("write failed: ") + std::strerror(err)));
}

std::string lower_extension(const std::string& path) {
  const auto slash = path.find_last_of('/');
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return {};
  std::string ext = path.substr(dot);
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

std::vector<Line> split_lines(std::string_view text) {
  std::vector<Line> lines;
  long number = 1;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    const bool last = end == std::string_view::npos;
    if (last) end = text.size();
    std::string_view line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back({number++, line});
    if (last) break;
    start = end + 1;
  }
  return lines;
}

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\r");
  return s.substr(first, last - first + 1);
}

std::vector<std::string_view> split_whitespace(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
    if (i == s.size()) break;
    std::size_t j = i;
    while (j < s.size() && s[j] != ' ' && s[j] != '\t') ++j;
    out.push_back(s.substr(i, j - i));
    i = j;
  }
  return out;
}

std::optional<std::int64_t> parse_int(std::string_view s) {
  if (s.empty()) return std::nullopt;
  const char* first = s.data();
  if (*first == '+') ++first;
  std::int64_t v = 0;
  const auto [ptr, ec] = std::from_chars(first, s.data() + s.size(), v);
  if (ec != std::errc() || ptr != s.data() + s.size() || first == s.data() + s.size()) return std::nullopt;
  return v;
}

std::optional<double> parse_double(std::string_view s) {
  if (s.empty()) return std::nullopt;
  const char* first = s.data();
  if (*first == '+') ++first;
  double v = 0;
  const auto [ptr, ec] = std::from_chars(first, s.data() + s.size(), v);
  if (ec != std::errc() || ptr != s.data() + s.size() || first == s.data() + s.size() || !std::isfinite(v))
    return std::nullopt;
  return v;
}

std::string quote(std::string_view s) {
  std::string out = "'";
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (u >= 0x20 && u < 0x7f) {
      out += c;
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", u);
      out += buf;
    }
  }
  return out + "'";
}

Image two_level_image(const std::string& path, const Grid& grid, std::uint8_t free_value,
                      const std::string& format) {
  if (grid.dims() != 2)
    throw InputError(where(
        path, 0, format + " holds a 2-D grid, this one is " + std::to_string(grid.dims()) + "-D (use .npy)"));
  Image img;
  img.width = grid.shape().extent(0);
  img.height = grid.shape().extent(1);
  img.samples.resize(static_cast<std::size_t>(grid.size()));
  for (Index i = 0; i < grid.size(); ++i) {
    const CellKind k = grid[i];
    if (k != CellKind::Free && k != CellKind::DirichletObstacle)
      throw InputError(where(path, 0,
                             "cell " + format_coord(grid.shape().coord(i)) + " is a " +
                                 std::string(to_string(k)) + ", which " + format +
                                 " cannot hold (use .npy)"));
    img.samples[static_cast<std::size_t>(i)] = k == CellKind::Free ? free_value : 0;
  }
  return img;
}

}  // namespace hfgrid::io
