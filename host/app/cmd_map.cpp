// hfgrid map: generate a map for users and tests, or edit a copy of one (clear or block boxes;
// parse_grid_box and fill_grid_box of hfgrid/core/map_generator.h).
#include <string>
#include <vector>

#include "cli_common.h"
#include "hfgrid/core/error.h"
#include "hfgrid/core/input_limits.h"
#include "hfgrid/core/map_generator.h"
#include "hfgrid/core/map_io.h"

namespace hfgrid::cli {

namespace {

struct MapGenOptions {
  double density = -1.0;
  Index maze_width = 0;
  bool empty = false;
  std::string size;
  std::string from;
  std::vector<std::string> clear_boxes, block_boxes;
  std::uint64_t seed = 1;
  std::string out;
  bool json = false;
};

int run_map(const MapGenOptions& o, const CLI::App& cmd) {
  const int modes = int(cmd.count("--random")) + int(cmd.count("--maze")) + int(cmd.count("--empty")) +
                    int(cmd.count("--from"));
  if (modes != 1)
    throw InputError("hfgrid map: give exactly one of --random DENSITY, --maze WIDTH, --empty, --from FILE");
  if (!o.from.empty() && cmd.count("--size"))
    throw InputError("hfgrid map: --size does not go with --from (the map has its own size)");
  if (o.from.empty() && !cmd.count("--size")) throw InputError("hfgrid map: --size W,H[,D...] is required");
  if (o.from.empty() && (!o.clear_boxes.empty() || !o.block_boxes.empty()))
    throw InputError("hfgrid map: --clear-box and --block-box edit a map given with --from");
  Grid g;
  if (!o.from.empty()) {
    MapOptions mo;
    mo.path = o.from;
    g = load_grid(mo);
  } else {
    const auto extents = parse_extents(o.size, "--size");
    check_cell_limit("--size", 0, extents, default_input_limits());
    if (cmd.count("--random"))
      g = generate_random(extents, o.density, o.seed);
    else if (cmd.count("--maze"))
      g = generate_maze(extents, o.maze_width, o.seed);
    else
      g = generate_empty(extents);
  }
  // parse every box before changing anything: a bad one leaves no half-edited output
  std::vector<GridBox> clears, blocks;
  for (const auto& t : o.clear_boxes) clears.push_back(parse_grid_box(t, g.shape(), "--clear-box"));
  for (const auto& t : o.block_boxes) blocks.push_back(parse_grid_box(t, g.shape(), "--block-box"));
  Index cleared = 0, blocked = 0;
  for (const auto& b : clears) cleared += fill_grid_box(g, b, CellKind::Free);
  for (const auto& b : blocks) blocked += fill_grid_box(g, b, CellKind::DirichletObstacle);
  save_map(o.out, g);
  note("wrote " + o.out + " (" + g.shape().to_string() + ", " + std::to_string(g.count(CellKind::Free)) +
       " free cells" +
       (o.from.empty()
            ? ""
            : ", " + std::to_string(cleared) + " cleared, " + std::to_string(blocked) + " blocked") +
       ")");
  if (o.json)
    print_json({{"out", o.out},
                {"cells", g.size()},
                {"free_cells", g.count(CellKind::Free)},
                {"cleared", cleared},
                {"blocked", blocked}});
  return kOk;
}

}  // namespace

void add_map_command(CLI::App& app, std::function<int()>& run) {
  auto o = std::make_shared<MapGenOptions>();
  auto* cmd = app.add_subcommand(
      "map", "Generate a map (random obstacles, a serpentine maze, an empty grid) or edit a copy of one");
  cmd->add_option("--random", o->density, "Each cell blocked with this probability (0..1)");
  cmd->add_option("--maze", o->maze_width, "A serpentine maze with corridors this many cells wide");
  cmd->add_flag("--empty", o->empty, "An empty grid");
  cmd->add_option("--from", o->from, "Edit a copy of this map (any format hfgrid reads)");
  cmd->add_option("--size", o->size, "Extents W,H[,D...] (not with --from)");
  cmd->add_option(
      "--clear-box", o->clear_boxes,
      "With --from: make the obstacle cells of box LO:HI,LO:HI[,...] (inclusive) free; repeatable");
  cmd->add_option("--block-box", o->block_boxes,
                  "With --from: make the free cells of box LO:HI,... Dirichlet obstacles (after the clears); "
                  "repeatable");
  cmd->add_option("--seed", o->seed, "Random seed")->capture_default_str();
  cmd->add_option("--out", o->out, "Output file: .npy, .map, .pgm or .png")->required();
  cmd->add_flag("--json", o->json, "Print a JSON summary on stdout");
  cmd->callback([o, cmd, &run] { run = [o, cmd] { return run_map(*o, *cmd); }; });
}

}  // namespace hfgrid::cli
