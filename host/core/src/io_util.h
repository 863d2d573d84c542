// Helpers shared by the map and field readers and writers (private to the core library).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hfgrid/core/grid.h"
#include "hfgrid/core/image.h"

namespace hfgrid::io {

/// The whole file as bytes. InputError naming the file when it cannot be opened, is not a regular
/// file (a link is followed; a directory, device, FIFO or socket is refused without reading), or
/// is larger than `max_bytes` (checked before anything is allocated or read).
std::string read_file(const std::string& path, std::uint64_t max_bytes);
/// The regular file open at `fd` (not closed), from offset 0, at most `max_bytes` (checked
/// before anything is allocated); `path` names it in errors.
std::string read_fd(int fd, const std::string& path, std::uint64_t max_bytes);
/// Writes `data` to `path`, replacing it; InputError naming the file when that fails.
void write_file(const std::string& path, std::string_view data);

/// The extension of `path` in lower case, with its dot (".map"); empty when there is none.
std::string lower_extension(const std::string& path);

/// One line of a text file: its 1-based number and its text without the newline (and without
/// a trailing '\r', so CRLF files read like LF files).
struct Line {
  long number;
  std::string_view text;
};
/// Splits text into lines; a final line without newline counts, an empty final piece does not.
std::vector<Line> split_lines(std::string_view text);

std::string_view trim(std::string_view s);
/// Splits on runs of spaces and tabs.
std::vector<std::string_view> split_whitespace(std::string_view s);

/// Strict parsers: the whole of `s` must be the number (no sign for unsigned, no trailing text).
std::optional<std::int64_t> parse_int(std::string_view s);
std::optional<double> parse_double(std::string_view s);

/// Quotes a possibly unprintable piece of text for an error message ("'@x'", "byte 0x07").
std::string quote(std::string_view s);

/// A 2-D grid of Free and DirichletObstacle cells as an 8-bit image: Free -> `free_value`,
/// obstacle -> 0. InputError naming `path` for another dimension or another cell kind, which
/// `format` ("an image map", "a ROS map") cannot hold.
Image two_level_image(const std::string& path, const Grid& grid, std::uint8_t free_value,
                      const std::string& format);

}  // namespace hfgrid::io
