// Shared pieces of the hfgrid subcommands: map options, exit codes, output helpers.
#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_entry.h"
#include "hfgrid/core/grid.h"
#include "hfgrid/core/map_io.h"

namespace hfgrid::cli {

/// The options that say how a map file becomes a grid.
struct MapOptions {
  std::string path;
  std::string periodic;    ///< "--periodic AXES", e.g. "0,1"
  bool invert = false;     ///< images: light = blocked
  double threshold = 0.5;  ///< images: grey level (0..1) below which a pixel is blocked
};

void add_map_options(CLI::App& cmd, MapOptions& opts, bool required = true);
/// The map of `opts`; with `meta`, also its metadata (resolution and origin of a ROS map).
Grid load_grid(const MapOptions& opts, MapMetadata* meta = nullptr);

/// Human-readable text goes to stderr; JSON to stdout.
void note(const std::string& text);
void print_json(const nlohmann::json& j);

/// The whole command line (cli_main.cpp): parse argv, run the command, map errors to exit codes.
/// With `defer_parse_errors` a parse error returns kParseDeferred instead of being reported.
int run_main(int argc, char** argv, bool defer_parse_errors = false);

/// Registers the subcommands; each sets `run` to the function that executes it.
void add_solve_command(CLI::App& app, std::function<int()>& run);
void add_map_command(CLI::App& app, std::function<int()>& run);
void add_emulate_command(CLI::App& app, std::function<int()>& run);
void add_plan_command(CLI::App& app, std::function<int()>& run);
void add_arm_command(CLI::App& app, std::function<int()>& run);
void add_react_command(CLI::App& app, std::function<int()>& run);
void add_cosim_command(CLI::App& app, std::function<int()>& run);
void add_sweep_command(CLI::App& app, std::function<int()>& run);
/// A command of an optional component this hfgrid was configured without (docs/packaging.md):
/// it takes any arguments and exits kBadInput saying which CMake option builds it.
void add_unbuilt_command(CLI::App& app, std::function<int()>& run, const std::string& name,
                         const std::string& what, const std::string& cmake_option);
/// The same message, for an option of a built command (e.g. --backend chip, --mpi).
[[noreturn]] void throw_unbuilt(const std::string& what, const std::string& cmake_option);

}  // namespace hfgrid::cli
