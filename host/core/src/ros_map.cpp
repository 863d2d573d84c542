// ROS map_server maps: a YAML file naming an image and how to read it (wiki.ros.org/map_server,
// "YAML format" and "Value Interpretation"; the pixel loop follows map_server's image_loader.cpp).
//
// The YAML is read as the flat subset map_server's files use: `key: value` lines with scalar
// values (optionally quoted) or flow lists `[a, b, c]`, '#' comments, blank lines, and a `---`
// document marker. Anything else is an error naming its line.
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include "hfgrid/core/error.h"
#include "hfgrid/core/image.h"
#include "hfgrid/core/map_io.h"
#include "io_util.h"

namespace hfgrid {

namespace {

struct YamlValue {
  long line = 0;
  std::string scalar;             // when !is_list
  std::vector<std::string> list;  // when is_list
  bool is_list = false;
};

/// The line without its comment: '#' at the start or after whitespace, outside quotes.
std::string_view strip_comment(std::string_view s) {
  char quote = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (quote) {
      if (c == quote) quote = 0;
    } else if (c == '\'' || c == '"') {
      quote = c;
    } else if (c == '#' && (i == 0 || s[i - 1] == ' ' || s[i - 1] == '\t')) {
      return s.substr(0, i);
    }
  }
  return s;
}

std::string unquote(std::string_view s, const std::string& path, long line) {
  s = io::trim(s);
  if (!s.empty() && (s.front() == '\'' || s.front() == '"')) {
    if (s.size() < 2 || s.back() != s.front())
      throw InputError(where(path, line, "unterminated quoted value " + io::quote(s)));
    return std::string(s.substr(1, s.size() - 2));
  }
  return std::string(s);
}

std::map<std::string, YamlValue> parse_yaml(const std::string& text, const std::string& path) {
  std::map<std::string, YamlValue> out;
  for (const auto& line : io::split_lines(text)) {
    const std::string_view raw = strip_comment(line.text);
    const std::string_view s = io::trim(raw);
    if (s.empty() || s == "---") continue;
    if (raw.front() == ' ' || raw.front() == '\t')
      throw InputError(
          where(path, line.number,
                "indented line " + io::quote(s) + ": only flat 'key: value' lines are supported"));
    const auto colon = s.find(':');
    if (colon == std::string_view::npos || colon == 0)
      throw InputError(where(path, line.number, "expected 'key: value', found " + io::quote(s)));
    const std::string key(io::trim(s.substr(0, colon)));
    for (char c : key)
      if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_'))
        throw InputError(where(path, line.number, "bad key " + io::quote(key)));
    if (out.count(key)) throw InputError(where(path, line.number, "duplicate key '" + key + "'"));
    const std::string_view rest = io::trim(s.substr(colon + 1));
    YamlValue v;
    v.line = line.number;
    if (!rest.empty() && rest.front() == '[') {
      if (rest.back() != ']')
        throw InputError(
            where(path, line.number, key + ": list " + io::quote(rest) + " has no closing ']' on its line"));
      v.is_list = true;
      const std::string_view inner = io::trim(rest.substr(1, rest.size() - 2));
      std::size_t start = 0;
      while (!inner.empty()) {
        const auto comma = inner.find(',', start);
        v.list.push_back(unquote(
            inner.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start),
            path, line.number));
        if (comma == std::string_view::npos) break;
        start = comma + 1;
      }
    } else {
      v.scalar = unquote(rest, path, line.number);
    }
    out.emplace(key, std::move(v));
  }
  return out;
}

class RosYaml {
 public:
  RosYaml(std::map<std::string, YamlValue> values, const std::string& path)
      : v_(std::move(values)), path_(path) {}

  const YamlValue& get(const std::string& key) const {
    const auto it = v_.find(key);
    if (it == v_.end()) throw InputError(where(path_, 0, "missing key '" + key + "'"));
    return it->second;
  }
  bool has(const std::string& key) const { return v_.count(key) != 0; }

  std::string scalar(const std::string& key) const {
    const auto& v = get(key);
    if (v.is_list) throw InputError(where(path_, v.line, key + ": expected a single value, found a list"));
    if (v.scalar.empty()) throw InputError(where(path_, v.line, key + ": empty value"));
    return v.scalar;
  }
  double number(const std::string& key) const {
    const std::string s = scalar(key);
    const auto d = io::parse_double(s);
    if (!d) throw InputError(where(path_, get(key).line, key + ": " + io::quote(s) + " is not a number"));
    return *d;
  }
  double probability(const std::string& key) const {
    const double p = number(key);
    if (p < 0 || p > 1)
      throw InputError(where(path_, get(key).line, key + ": " + std::to_string(p) + " is outside [0, 1]"));
    return p;
  }
  bool boolean(const std::string& key) const {
    const std::string s = scalar(key);
    if (s == "0" || s == "false" || s == "False" || s == "FALSE" || s == "no" || s == "No" || s == "off")
      return false;
    if (s == "1" || s == "true" || s == "True" || s == "TRUE" || s == "yes" || s == "Yes" || s == "on")
      return true;
    throw InputError(where(path_, get(key).line, key + ": " + io::quote(s) + " is not 0, 1, true or false"));
  }
  std::array<double, 3> triple(const std::string& key) const {
    const auto& v = get(key);
    if (!v.is_list || v.list.size() != 3)
      throw InputError(where(path_, v.line, key + ": expected a list [x, y, yaw]"));
    std::array<double, 3> out{};
    for (std::size_t i = 0; i < 3; ++i) {
      const auto d = io::parse_double(io::trim(v.list[i]));
      if (!d)
        throw InputError(
            where(path_, v.line,
                  key + ": element " + std::to_string(i) + " " + io::quote(v.list[i]) + " is not a number"));
      out[i] = *d;
    }
    return out;
  }
  long line(const std::string& key) const { return get(key).line; }

 private:
  std::map<std::string, YamlValue> v_;
  const std::string& path_;
};

}  // namespace

Grid read_ros_map(const std::string& yaml_path, MapMetadata* meta) {
  const RosYaml y(parse_yaml(io::read_file(yaml_path), yaml_path), yaml_path);
  MapMetadata m;
  m.path = yaml_path;
  m.format = "ros";
  m.metric = true;
  // Required keys, as map_server requires them.
  const std::string image = y.scalar("image");
  m.resolution_m = y.number("resolution");
  if (!(m.resolution_m > 0))
    throw InputError(
        where(yaml_path, y.line("resolution"),
              "resolution: " + std::to_string(m.resolution_m) + " is not positive (metres per pixel)"));
  m.origin = y.triple("origin");
  m.negate = y.boolean("negate");
  m.occupied_thresh = y.probability("occupied_thresh");
  m.free_thresh = y.probability("free_thresh");
  if (m.free_thresh > m.occupied_thresh)
    throw InputError(where(yaml_path, y.line("free_thresh"),
                           "free_thresh " + std::to_string(m.free_thresh) + " exceeds occupied_thresh " +
                               std::to_string(m.occupied_thresh)));
  if (y.has("mode")) {
    const std::string mode = y.scalar("mode");
    if (mode == "trinary") {
      m.mode = RosMapMode::Trinary;
    } else if (mode == "scale") {
      m.mode = RosMapMode::Scale;
    } else if (mode == "raw") {
      m.mode = RosMapMode::Raw;
    } else {
      throw InputError(
          where(yaml_path, y.line("mode"), "mode: " + io::quote(mode) + " is not trinary, scale or raw"));
    }
  }
  // `image` is relative to the YAML file's folder unless absolute.
  const std::filesystem::path image_path(image);
  m.image = image_path.is_absolute() ? image
                                     : (std::filesystem::path(yaml_path).parent_path() / image_path).string();
  Image img;
  try {
    img = read_image(m.image);
  } catch (const InputError& e) {
    throw InputError(where(yaml_path, y.line("image"), std::string("image: ") + e.what()));
  }

  Grid grid(GridShape({img.width, img.height}));
  for (Index py = 0; py < img.height; ++py)
    for (Index px = 0; px < img.width; ++px) {
      // image_loader.cpp: the mean of the channels of the RGB(A) pixel, 0..255; in trinary mode
      // alpha is averaged in as a fourth channel (a grey pixel counts as R = G = B).
      double color_avg = 255.0 * img.shade(px, py);
      if (m.mode == RosMapMode::Trinary && img.has_alpha()) {
        const double alpha = 255.0 * img.sample(px, py, img.channels - 1) / img.max_value;
        color_avg = (3.0 * color_avg + alpha) / 4.0;
      }
      if (m.negate) color_avg = 255.0 - color_avg;
      bool free = false, occupied = false;
      if (m.mode == RosMapMode::Raw) {
        // Raw: the value itself is the occupancy (0 free, 100 occupied, 255 = -1 unknown).
        const auto value = static_cast<int>(std::floor(color_avg + 1e-9));
        free = value == 0;
        occupied = value == 100;
      } else {
        const double occ = (255.0 - color_avg) / 255.0;  // probability of occupancy
        occupied = occ > m.occupied_thresh;
        free = !occupied && occ < m.free_thresh;
      }
      if (!free && !occupied) ++m.unknown_cells;
      // Row py of the image is row py of the grid (y down); map_server flips it into the
      // OccupancyGrid's row height - 1 - py (see MapMetadata::cell_to_world).
      grid[px + img.width * py] = free ? CellKind::Free : CellKind::DirichletObstacle;
    }
  if (meta) *meta = m;
  return grid;
}

void write_ros_map(const std::string& yaml_path, const Grid& grid, const MapMetadata& meta) {
  if (grid.dims() != 2)
    throw InputError(
        where(yaml_path, 0, "a ROS map holds a 2-D grid, this one is " + std::to_string(grid.dims()) + "-D"));
  if (!(meta.resolution_m > 0))
    throw InputError(
        where(yaml_path, 0, "resolution " + std::to_string(meta.resolution_m) + " is not positive"));
  if (!(meta.free_thresh >= 0 && meta.free_thresh <= meta.occupied_thresh && meta.occupied_thresh < 1))
    throw InputError(where(yaml_path, 0, "thresholds must satisfy 0 <= free_thresh <= occupied_thresh < 1"));
  // map_saver: free 254 (p = 0.004), occupied 0 (p = 1).
  const Image img = io::two_level_image(yaml_path, grid, 254, "a ROS map");
  const std::filesystem::path yaml(yaml_path);
  const std::filesystem::path image = yaml.parent_path() / (yaml.stem().string() + ".pgm");
  write_pgm(image.string(), img);
  char text[512];
  std::snprintf(text, sizeof text,
                "image: %s\nmode: trinary\nresolution: %.17g\norigin: [%.17g, %.17g, %.17g]\nnegate: 0\n"
                "occupied_thresh: %.17g\nfree_thresh: %.17g\n",
                image.filename().string().c_str(), meta.resolution_m, meta.origin[0], meta.origin[1],
                meta.origin[2], meta.occupied_thresh, meta.free_thresh);
  io::write_file(yaml_path, text);
}

}  // namespace hfgrid
