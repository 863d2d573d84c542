#include "cli_common.h"

#include <iostream>

#include "hfgrid/core/map_io.h"

namespace hfgrid::cli {

void add_map_options(CLI::App& cmd, MapOptions& opts, bool required) {
  auto* m = cmd.add_option("--map", opts.path,
                           "Map file: MovingAI .map, ROS .yaml, .pgm, .png, or .npy cell codes");
  if (required) m->required();
  cmd.add_option("--periodic", opts.periodic, "Axes that wrap around, e.g. 0,1 (revolute joints)");
  cmd.add_flag("--invert", opts.invert, "Images: bright pixels are blocked");
  cmd.add_option("--threshold", opts.threshold, "Images: grey level (0..1] below which a pixel is blocked")
      ->capture_default_str();
}

Grid load_grid(const MapOptions& opts) {
  MapLoadOptions lo;
  lo.invert = opts.invert;
  lo.threshold = opts.threshold;
  Grid probe = load_map(opts.path, lo);
  if (!opts.periodic.empty())
    apply_periodic(probe, parse_axes(opts.periodic, probe.dims(), "--periodic"), opts.path);
  return probe;
}

void note(const std::string& text) { std::cerr << text << "\n"; }

// JSON is UTF-8 (RFC 8259 §8.1); a string that is not (a file name is bytes) is printed with each
// bad byte replaced by U+FFFD rather than failing after the work is done.
void print_json(const nlohmann::json& j) {
  std::cout << j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) << std::endl;
}

}  // namespace hfgrid::cli
