#include "cli_common.h"

#include <iostream>

#include "hfgrid/core/error.h"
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

Grid load_grid(const MapOptions& opts, MapMetadata* meta) {
  MapLoadOptions lo;
  lo.invert = opts.invert;
  lo.threshold = opts.threshold;
  Grid probe = load_map(opts.path, lo, meta);
  if (!opts.periodic.empty())
    apply_periodic(probe, parse_axes(opts.periodic, probe.dims(), "--periodic"), opts.path);
  return probe;
}

void throw_unbuilt(const std::string& what, const std::string& cmake_option) {
  throw InputError(what + ": this hfgrid was configured without it (cmake -D" + cmake_option +
                   "=ON builds it; docs/packaging.md)");
}

void add_unbuilt_command(CLI::App& app, std::function<int()>& run, const std::string& name,
                         const std::string& what, const std::string& cmake_option) {
  auto* cmd = app.add_subcommand(name, what + " (not built: " + cmake_option + "=OFF)");
  // every argument after the name is kept here unparsed, not passed up to the main options
  cmd->fallthrough(false);
  cmd->allow_extras();
  cmd->callback([&run, name, cmake_option] {
    run = [name, cmake_option]() -> int { throw_unbuilt("hfgrid " + name, cmake_option); };
  });
}

void note(const std::string& text) { std::cerr << text << "\n"; }

// JSON is UTF-8 (RFC 8259 §8.1); a string that is not (a file name is bytes) is printed with each
// bad byte replaced by U+FFFD rather than failing after the work is done.
void print_json(const nlohmann::json& j) {
  std::cout << j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) << std::endl;
}

}  // namespace hfgrid::cli
