#include "io_util.h"

#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "hfgrid/core/error.h"

namespace hfgrid::io {

namespace {
const char* file_type_name(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}
}  // namespace

std::string read_file(const std::string& path, std::uint64_t max_bytes) {
  // O_NONBLOCK: opening a FIFO must not wait for a writer; it is refused below like any
  // non-regular file. The flag does not affect reads of a regular file (open(2)).
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK | O_NOCTTY);
  if (fd < 0) throw InputError(where(path, 0, std::string("cannot open: ") + std::strerror(errno)));
  struct FdCloser {
    int fd;
    ~FdCloser() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0)
    throw InputError(where(path, 0, std::string("cannot stat: ") + std::strerror(errno)));
  if (!S_ISREG(st.st_mode))
    throw InputError(where(
        path, 0, std::string("cannot read: is ") + file_type_name(st.st_mode) + ", not a regular file"));
  return read_fd(fd, path, max_bytes);
}

std::string read_fd(int fd, const std::string& path, std::uint64_t max_bytes) {
  struct stat st {};
  if (::fstat(fd, &st) != 0)
    throw InputError(where(path, 0, std::string("cannot stat: ") + std::strerror(errno)));
  const auto size = static_cast<std::uint64_t>(st.st_size);
  if (size > max_bytes)
    throw InputError(where(path, 0,
                           "is " + std::to_string(size) + " bytes, more than the limit of " +
                               std::to_string(max_bytes) +
                               " for this kind of file (docs/maps.md, \"Bad input and limits\")"));
  std::string data(static_cast<std::size_t>(size), '\0');
  std::size_t got = 0;
  // Read what fstat announced, from offset 0 (pread: the descriptor's position stays); a file
  // that grows meanwhile is read no further than that, and one that shrinks ends the read early.
  while (got < data.size()) {
    const ssize_t n = ::pread(fd, data.data() + got, data.size() - got, static_cast<off_t>(got));
    if (n < 0) {
      if (errno == EINTR) continue;
      throw InputError(where(path, 0, std::string("read error: ") + std::strerror(errno)));
    }
    if (n == 0) break;
    got += static_cast<std::size_t>(n);
  }
  data.resize(got);
  return data;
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
  // from_chars takes a '-' of its own: "+-5" is not a number.
  if (first != s.data() && first != s.data() + s.size() && *first == '-') return std::nullopt;
  std::int64_t v = 0;
  const auto [ptr, ec] = std::from_chars(first, s.data() + s.size(), v);
  if (ec != std::errc() || ptr != s.data() + s.size() || first == s.data() + s.size()) return std::nullopt;
  return v;
}

std::optional<double> parse_double(std::string_view s) {
  if (s.empty()) return std::nullopt;
  const char* first = s.data();
  if (*first == '+') ++first;
  if (first != s.data() && first != s.data() + s.size() && *first == '-') return std::nullopt;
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
