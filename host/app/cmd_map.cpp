// hfgrid map: generate a map for users and tests.
#include "cli_common.h"
#include "hfgrid/core/error.h"
#include "hfgrid/core/map_generator.h"
#include "hfgrid/core/map_io.h"

namespace hfgrid::cli {

namespace {

struct MapGenOptions {
  double density = -1.0;
  Index maze_width = 0;
  bool empty = false;
  std::string size;
  std::uint64_t seed = 1;
  std::string out;
  bool json = false;
};

int run_map(const MapGenOptions& o, const CLI::App& cmd) {
  const int modes = int(cmd.count("--random")) + int(cmd.count("--maze")) + int(cmd.count("--empty"));
  if (modes != 1) throw InputError("hfgrid map: give exactly one of --random DENSITY, --maze WIDTH, --empty");
  const auto extents = parse_extents(o.size, "--size");
  Grid g;
  if (cmd.count("--random")) g = generate_random(extents, o.density, o.seed);
  else if (cmd.count("--maze")) g = generate_maze(extents, o.maze_width, o.seed);
  else g = generate_empty(extents);
  save_map(o.out, g);
  note("wrote " + o.out + " (" + g.shape().to_string() + ", " + std::to_string(g.count(CellKind::Free)) +
       " free cells)");
  if (o.json)
    print_json({{"out", o.out}, {"cells", g.size()}, {"free_cells", g.count(CellKind::Free)}});
  return kOk;
}

}  // namespace

void add_map_command(CLI::App& app, std::function<int()>& run) {
  auto o = std::make_shared<MapGenOptions>();
  auto* cmd = app.add_subcommand("map", "Generate a map: random obstacles, a serpentine maze, or an empty grid");
  cmd->add_option("--random", o->density, "Each cell blocked with this probability (0..1)");
  cmd->add_option("--maze", o->maze_width, "A serpentine maze with corridors this many cells wide");
  cmd->add_flag("--empty", o->empty, "An empty grid");
  cmd->add_option("--size", o->size, "Extents W,H[,D...]")->required();
  cmd->add_option("--seed", o->seed, "Random seed")->capture_default_str();
  cmd->add_option("--out", o->out, "Output file: .npy, .map, .pgm or .png")->required();
  cmd->add_flag("--json", o->json, "Print a JSON summary on stdout");
  cmd->callback([o, cmd, &run] { run = [o, cmd] { return run_map(*o, *cmd); }; });
}

}  // namespace hfgrid::cli
