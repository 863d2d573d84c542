// MovingAI benchmark formats (N. Sturtevant, "Benchmarks for Grid-Based Pathfinding", IEEE
// Trans. Comput. Intell. AI Games 4(2), 2012; movingai.com/benchmarks/formats.html).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "hfgrid/core/error.h"
#include "hfgrid/core/map_io.h"
#include "io_util.h"

namespace hfgrid {

namespace {

/// The cell kind of a `.map` character; nullopt for an unknown one. `.` ground, `G` ground,
/// `S` swamp (passable); `@` and `O` out of bounds, `T` trees, `W` water (blocked).
std::optional<CellKind> movingai_kind(char c) {
  switch (c) {
    case '.':
    case 'G':
    case 'S': return CellKind::Free;
    case '@':
    case 'O':
    case 'T':
    case 'W': return CellKind::DirichletObstacle;
    default: return std::nullopt;
  }
}

Index parse_dimension(std::string_view value, std::string_view key, const std::string& path, long line) {
  const auto v = io::parse_int(value);
  if (!v)
    throw InputError(where(path, line, std::string(key) + " " + io::quote(value) + " is not an integer"));
  if (*v <= 0)
    throw InputError(where(path, line, std::string(key) + " " + std::to_string(*v) + " is not positive"));
  return *v;
}

}  // namespace

Grid read_movingai_map(const std::string& path, const InputLimits& limits) {
  const std::string text = io::read_file(path, limits.max_raster_file_bytes());
  const auto lines = io::split_lines(text);
  std::size_t next = 0;
  Index height = 0, width = 0;
  bool have_type = false;
  long map_line = 0;
  // Header: `type`, `height` and `width` lines (any order, each once), then `map`.
  while (next < lines.size()) {
    const auto& line = lines[next++];
    const auto words = io::split_whitespace(line.text);
    if (words.empty()) throw InputError(where(path, line.number, "blank line in the header"));
    const std::string_view key = words[0];
    if (key == "map") {
      if (words.size() != 1) throw InputError(where(path, line.number, "text after 'map'"));
      map_line = line.number;
      break;
    }
    if (key != "type" && key != "height" && key != "width")
      throw InputError(where(path, line.number,
                             "unexpected header line " + io::quote(line.text) +
                                 " (expected 'type octile', 'height H', 'width W' and 'map')"));
    if (words.size() != 2)
      throw InputError(
          where(path, line.number,
                "header line " + io::quote(line.text) + " must be '" + std::string(key) + " VALUE'"));
    if (key == "type") {
      if (have_type) throw InputError(where(path, line.number, "second 'type' line"));
      if (words[1] != "octile")
        throw InputError(
            where(path, line.number, "map type " + io::quote(words[1]) + " (expected 'octile')"));
      have_type = true;
    } else {
      Index& dim = key == "height" ? height : width;
      if (dim != 0) throw InputError(where(path, line.number, "second '" + std::string(key) + "' line"));
      dim = parse_dimension(words[1], key, path, line.number);
    }
  }
  if (map_line == 0) {
    const long last = lines.empty() ? 0 : lines.back().number;
    throw InputError(where(path, last, "header has no 'map' line"));
  }
  if (!have_type) throw InputError(where(path, map_line, "header has no 'type octile' line"));
  if (height == 0) throw InputError(where(path, map_line, "header has no 'height' line"));
  if (width == 0) throw InputError(where(path, map_line, "header has no 'width' line"));

  // The declared size is checked against the limit and against the file's own length before the
  // grid it announces is allocated: each cell is one character of the file.
  check_cell_limit(path, map_line, {width, height}, limits);
  if (static_cast<std::uint64_t>(width * height) > text.size())
    throw InputError(where(path, map_line,
                           "truncated: the header announces " + std::to_string(width) + " x " +
                               std::to_string(height) + " cells, the file has " +
                               std::to_string(text.size()) + " bytes"));
  GridShape shape;
  try {
    shape = GridShape({width, height});
  } catch (const InputError& e) {
    throw InputError(where(path, map_line, e.what()));
  }
  // Fewer lines than rows: say so before allocating what a bogus header announces.
  const std::size_t rows_present = lines.size() - next;
  if (rows_present < static_cast<std::size_t>(height))
    throw InputError(where(path, lines.empty() ? 0 : lines.back().number,
                           "truncated: the header announces " + std::to_string(height) +
                               " rows, the file has " + std::to_string(rows_present)));

  Grid grid(shape);
  for (Index y = 0; y < height; ++y) {
    const auto& line = lines[next++];
    if (static_cast<Index>(line.text.size()) != width)
      throw InputError(where(path, line.number,
                             "row " + std::to_string(y) + " has " + std::to_string(line.text.size()) +
                                 " characters, the header says width " + std::to_string(width)));
    for (Index x = 0; x < width; ++x) {
      const char c = line.text[static_cast<std::size_t>(x)];
      const auto kind = movingai_kind(c);
      if (!kind)
        throw InputError(where(path, line.number,
                               "column " + std::to_string(x + 1) + ": unknown map character " +
                                   io::quote(std::string_view(&c, 1)) +
                                   " (passable: . G S, blocked: @ O T W)"));
      grid[x + width * y] = *kind;
    }
  }
  for (; next < lines.size(); ++next)
    if (!io::trim(lines[next].text).empty())
      throw InputError(where(path, lines[next].number,
                             "text after the " + std::to_string(height) + " rows the header announces"));
  return grid;
}

void write_movingai_map(const std::string& path, const Grid& grid) {
  if (grid.dims() != 2)
    throw InputError(
        where(path, 0, "a .map file holds a 2-D grid, this one is " + std::to_string(grid.dims()) + "-D"));
  const Index w = grid.shape().extent(0), h = grid.shape().extent(1);
  std::string out = "type octile\nheight " + std::to_string(h) + "\nwidth " + std::to_string(w) + "\nmap\n";
  out.reserve(out.size() + static_cast<std::size_t>((w + 1) * h));
  for (Index y = 0; y < h; ++y) {
    for (Index x = 0; x < w; ++x) {
      const CellKind k = grid[x + w * y];
      if (k != CellKind::Free && k != CellKind::DirichletObstacle)
        throw InputError(where(path, 0,
                               "cell " + std::to_string(x) + "," + std::to_string(y) + " is a " +
                                   std::string(to_string(k)) + ", which a .map file cannot hold (use .npy)"));
      out += k == CellKind::Free ? '.' : '@';
    }
    out += '\n';
  }
  io::write_file(path, out);
}

std::vector<Scenario> read_scenarios(const std::string& path, const InputLimits& limits) {
  const std::string text = io::read_file(path, limits.max_text_bytes);
  const auto lines = io::split_lines(text);
  if (lines.empty()) throw InputError(where(path, 1, "empty file (expected 'version 1')"));
  {
    const auto words = io::split_whitespace(lines[0].text);
    if (words.size() != 2 || words[0] != "version" || (words[1] != "1" && words[1] != "1.0"))
      throw InputError(where(
          path, 1, "first line " + io::quote(lines[0].text) + " (expected 'version 1' or 'version 1.0')"));
  }
  // Trailing blank lines are fine; a blank line followed by more rows is not.
  std::size_t end = lines.size();
  while (end > 1 && io::trim(lines[end - 1].text).empty()) --end;

  static constexpr const char* kFields[] = {"bucket",  "map",    "width",  "height",        "start x",
                                            "start y", "goal x", "goal y", "optimal length"};
  std::vector<Scenario> out;
  out.reserve(end - 1);
  for (std::size_t i = 1; i < end; ++i) {
    const auto& line = lines[i];
    std::vector<std::string_view> f;
    {
      std::size_t start = 0;
      while (true) {
        const auto tab = line.text.find('\t', start);
        f.push_back(
            line.text.substr(start, tab == std::string_view::npos ? std::string_view::npos : tab - start));
        if (tab == std::string_view::npos) break;
        start = tab + 1;
      }
    }
    if (f.size() != 9)
      throw InputError(where(path, line.number,
                             "expected 9 tab-separated fields "
                             "(bucket map width height sx sy gx gy optimal_length), found " +
                                 std::to_string(f.size())));
    auto integer = [&](int field, Index min) {
      const auto v = io::parse_int(io::trim(f[static_cast<std::size_t>(field)]));
      if (!v || *v < min)
        throw InputError(
            where(path, line.number,
                  std::string(kFields[field]) + " " + io::quote(f[static_cast<std::size_t>(field)]) +
                      (min > 0 ? " is not a positive integer" : " is not a non-negative integer")));
      return *v;
    };
    Scenario s;
    s.line = line.number;
    const Index bucket = integer(0, 0);
    if (bucket > std::numeric_limits<int>::max())
      throw InputError(where(path, line.number, "bucket " + std::to_string(bucket) + " is too large"));
    s.bucket = static_cast<int>(bucket);
    s.map = std::string(io::trim(f[1]));
    if (s.map.empty()) throw InputError(where(path, line.number, "empty map name"));
    s.width = integer(2, 1);
    s.height = integer(3, 1);
    s.start = {integer(4, 0), integer(5, 0)};
    s.goal = {integer(6, 0), integer(7, 0)};
    for (const Coord* c : {&s.start, &s.goal}) {
      if ((*c)[0] >= s.width || (*c)[1] >= s.height)
        throw InputError(where(path, line.number,
                               std::string(c == &s.start ? "start " : "goal ") + format_coord(*c) +
                                   " is outside the " + std::to_string(s.width) + "x" +
                                   std::to_string(s.height) + " map"));
    }
    const auto len = io::parse_double(io::trim(f[8]));
    if (!len || *len < 0)
      throw InputError(
          where(path, line.number, "optimal length " + io::quote(f[8]) + " is not a non-negative number"));
    s.optimal_length = *len;
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<Scenario> read_scenarios_for(const std::string& scen_path, const std::string& map_path,
                                         const InputLimits& limits) {
  std::vector<Scenario> all = read_scenarios(scen_path, limits);
  const std::string want = std::filesystem::path(map_path).filename().string();
  for (const Scenario& sc : all)
    if (std::filesystem::path(sc.map).filename().string() != want)
      throw InputError(
          where(scen_path, sc.line,
                "the scenario is for map '" + sc.map + "', not for --map " + map_path + " ('" + want + "')"));
  return all;
}

void check_scenario(const Scenario& s, const Grid& grid, const std::string& scen_path) {
  if (grid.dims() != 2 || grid.shape().extent(0) != s.width || grid.shape().extent(1) != s.height)
    throw InputError(where(scen_path, s.line,
                           "scenario map size " + std::to_string(s.width) + "x" + std::to_string(s.height) +
                               " does not match the map " + grid.shape().to_string()));
  for (const Coord* c : {&s.start, &s.goal}) {
    if (!grid.shape().contains(*c))
      throw InputError(
          where(scen_path, s.line,
                std::string(c == &s.start ? "start " : "goal ") + format_coord(*c) + " is outside the map"));
    const CellKind k = grid.at(*c);
    if (is_blocked(k))
      throw InputError(where(scen_path, s.line,
                             std::string(c == &s.start ? "start " : "goal ") + format_coord(*c) +
                                 " is on a " + std::string(to_string(k)) + " cell"));
  }
}

}  // namespace hfgrid
