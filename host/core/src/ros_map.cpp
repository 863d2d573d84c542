// ROS map_server maps: a YAML file naming an image and how to read it (wiki.ros.org/map_server,
// "YAML format" and "Value Interpretation"; the pixel loop follows map_server's image_loader.cpp).
//
// The YAML is parsed by yaml-cpp (as map_server itself does); the document must be a mapping of
// map_server's keys to scalars or lists of scalars. Anything else is an error naming its line.
#include <yaml-cpp/yaml.h>

#include <algorithm>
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

/// The keys of a map_server YAML (wiki.ros.org/map_server, "YAML format"; nav2_map_server reads
/// the same ones). Any other key is an error, so a misspelt `Mode: raw` cannot silently mean the
/// default trinary mode.
constexpr const char* kRosKeys[] = {"image",           "resolution",  "origin", "negate",
                                    "occupied_thresh", "free_thresh", "mode"};

/// yaml-cpp's marks count lines from 0.
long yaml_line(const YAML::Mark& mark) { return mark.line >= 0 ? mark.line + 1 : 0; }

/// The YAML document as key -> value, parsed by yaml-cpp (YAML 1.2: flow or block lists, quoted
/// or plain scalars, comments, a `---` marker). Errors name the line: a syntax error, a document
/// that is not a mapping, a key that is not a scalar, a duplicate or unknown key, a value that
/// is neither a scalar nor a list of scalars.
std::map<std::string, YamlValue> parse_yaml(const std::string& text, const std::string& path) {
  YAML::Node doc;
  try {
    doc = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(where(path, yaml_line(e.mark), "YAML syntax: " + e.msg));
  }
  if (!doc.IsMap())
    throw InputError(where(path, doc.IsDefined() && !doc.IsNull() ? yaml_line(doc.Mark()) : 0,
                           "expected a mapping of the keys image, resolution, origin, negate, "
                           "occupied_thresh, free_thresh (and mode)"));
  std::map<std::string, YamlValue> out;
  for (auto it = doc.begin(); it != doc.end(); ++it) {
    const YAML::Node k = it->first;  // copies: operator-> returns a proxy
    const YAML::Node value = it->second;
    const long line = yaml_line(k.Mark());
    if (!k.IsScalar()) throw InputError(where(path, line, "a key must be a plain name"));
    const std::string key = k.Scalar();
    if (std::find_if(std::begin(kRosKeys), std::end(kRosKeys),
                     [&](const char* known) { return key == known; }) == std::end(kRosKeys))
      throw InputError(where(path, line,
                             "unknown key " + io::quote(key) +
                                 " (map_server's keys: image, resolution, origin, negate, occupied_thresh, "
                                 "free_thresh, mode; keys are case-sensitive)"));
    if (out.count(key)) throw InputError(where(path, line, "duplicate key '" + key + "'"));
    YamlValue v;
    v.line = line;
    if (value.IsSequence()) {
      v.is_list = true;
      for (const YAML::Node& item : value) {
        if (!item.IsScalar())
          throw InputError(where(path, yaml_line(item.Mark()), key + ": list elements must be plain values"));
        v.list.push_back(item.Scalar());
      }
    } else if (value.IsScalar()) {
      v.scalar = value.Scalar();
    } else if (!value.IsNull()) {
      throw InputError(where(path, line, key + ": expected a value or a list, found a mapping"));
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

Grid read_ros_map(const std::string& yaml_path, MapMetadata* meta, const InputLimits& limits) {
  const RosYaml y(parse_yaml(io::read_file(yaml_path, limits.max_text_bytes), yaml_path), yaml_path);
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
    img = read_image(m.image, limits);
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
