// Map formats: MovingAI `.map` and `.scen`, ROS map_server YAML + PGM/PNG, plain PGM/PNG images
// and n-D `.npy` grids of cell-kind codes, behind one entry point, load_map(). docs/maps.md
// describes every format, the coordinate conventions and the error behaviour.
//
// Coordinates (see grid.h): (0,0) is the upper-left cell, x is the column, y grows downwards;
// an image's top row is y = 0. Every loader throws InputError with a "FILE:LINE: what" message
// for bad input (a missing file, a malformed header, a row of the wrong length, an unknown
// character, a truncated file, a non-numeric value, a size above the InputLimits, a file that is
// not a regular file).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "hfgrid/core/grid.h"
#include "hfgrid/core/input_limits.h"

namespace hfgrid {

/// ROS map_server's interpretation modes (wiki.ros.org/map_server, "Value Interpretation").
enum class RosMapMode { Trinary, Scale, Raw };

/// What a map file says beyond its cells. For formats without a metric frame (.map, images,
/// .npy) `metric` is false, the resolution is 1 metre per cell and the origin is (0, 0, 0).
struct MapMetadata {
  std::string path;                       ///< the file that was loaded
  std::string format;                     ///< "movingai", "ros", "pgm", "png", "npy"
  bool metric = false;                    ///< true when the file gives resolution and origin
  double resolution_m = 1.0;              ///< metres per cell (ROS `resolution`)
  std::array<double, 3> origin{0, 0, 0};  ///< ROS `origin`: x, y (metres), yaw (radians) of
                                          ///< the lower-left corner of the lower-left pixel
  std::string image;                      ///< ROS `image`, resolved against the YAML's folder
  double occupied_thresh = 0.65;          ///< ROS `occupied_thresh` (probability)
  double free_thresh = 0.196;             ///< ROS `free_thresh` (probability)
  bool negate = false;                    ///< ROS `negate`
  RosMapMode mode = RosMapMode::Trinary;  ///< ROS `mode`
  Index unknown_cells = 0;                ///< ROS cells neither free nor occupied (made obstacles)

  /// The metric position (metres) of a point in continuous cell coordinates, where integer
  /// (x, y) is the centre of cell (x, y) of a 2-D grid of height `height_cells`. Cell row y is
  /// ROS map row (height - 1 - y), so X = ox + (x + 0.5) r, Y = oy + (height - y - 0.5) r, both
  /// rotated by yaw about (ox, oy) (REP 103 / map_server's origin convention).
  std::array<double, 2> cell_to_world(double x, double y, Index height_cells) const;
  /// The inverse of cell_to_world: continuous cell coordinates of a metric point.
  std::array<double, 2> world_to_cell(double x_m, double y_m, Index height_cells) const;
  /// The cell (x, y) of a `width_cells` x `height_cells` grid that contains a metric point, by
  /// map_server's rule (map_server's world-to-map: floor of the offset from the origin over the
  /// resolution, in the map's own axes): a point on a cell face belongs to the cell above and to
  /// the right of it. std::nullopt outside the map.
  std::optional<Coord> cell_at_world(double x_m, double y_m, Index width_cells, Index height_cells) const;
};

/// Options of load_map(). `invert` and `threshold` apply to plain PGM/PNG images only (a ROS map
/// brings its own `negate` and thresholds).
struct MapLoadOptions {
  std::vector<int> periodic;  ///< axes that wrap around (`--periodic AXES`); no file format stores it
  bool invert = false;        ///< plain images: bright = blocked instead of dark = blocked
  double threshold = 0.5;     ///< plain images: blocked when grey / max < threshold (dark), in (0, 1]
  InputLimits limits = default_input_limits();  ///< sizes the reader accepts (input_limits.h)
};

/// One MovingAI scenario row: `bucket map width height sx sy gx gy optimal_length`.
struct Scenario {
  int bucket = 0;
  std::string map;
  Index width = 0, height = 0;
  Coord start, goal;            ///< x, y
  double optimal_length = 0.0;  ///< octile length (diagonal sqrt 2, no corner cutting), cells
  long line = 0;                ///< the line of the .scen file it came from
};

/// Reads a MovingAI `.map` file (Sturtevant 2012): `.` `G` `S` are Free, `@` `O` `T` `W` are
/// DirichletObstacle.
Grid read_movingai_map(const std::string& path, const InputLimits& limits = default_input_limits());
/// Writes a 2-D grid of Free and DirichletObstacle cells as a MovingAI `.map` ('.' and '@').
void write_movingai_map(const std::string& path, const Grid& grid);

/// Reads a MovingAI `.scen` file (first line `version 1` or `version 1.0`).
std::vector<Scenario> read_scenarios(const std::string& path,
                                     const InputLimits& limits = default_input_limits());
/// read_scenarios for the map at `map_path`: every scenario must name that map's file (file names
/// are compared, not directories: a .scen names its map without a path). InputError naming the
/// .scen file, the line, and both names otherwise.
std::vector<Scenario> read_scenarios_for(const std::string& scen_path, const std::string& map_path,
                                         const InputLimits& limits = default_input_limits());
/// Checks a scenario against its map: the sizes agree and start and goal are free cells inside.
/// The error names the .scen file and the scenario's line.
void check_scenario(const Scenario& scenario, const Grid& grid, const std::string& scen_path);

/// Reads a ROS map_server YAML file and its image; cells map_server would write as free (0)
/// become Free, everything else (occupied, unknown, and the scaled values 1..99 of mode scale)
/// becomes DirichletObstacle. `meta`, when given, receives the YAML's metadata.
Grid read_ros_map(const std::string& yaml_path, MapMetadata* meta = nullptr,
                  const InputLimits& limits = default_input_limits());
/// Writes a 2-D grid of Free and DirichletObstacle cells as a ROS map: YAML at `yaml_path` and
/// beside it a PGM of the same stem (map_saver's values: free 254, occupied 0), mode trinary,
/// with the resolution and origin of `meta` (default 1 m per cell at the origin) and its
/// thresholds. read_ros_map reads it back cell for cell.
void write_ros_map(const std::string& yaml_path, const Grid& grid, const MapMetadata& meta = {});

/// A plain PGM or PNG image as a map: a pixel is blocked when its grey level (the mean of its
/// colour channels, alpha ignored, over the maximum value) is below `threshold` (dark), or above
/// it with `invert`.
Grid load_image_map(const std::string& path, bool invert = false, double threshold = 0.5,
                    const InputLimits& limits = default_input_limits());

/// Loads a map by its extension: .map, .yaml/.yml, .pgm, .png, .npy (case-insensitive); sets the
/// periodic axes. An unknown extension is an InputError.
Grid load_map(const std::string& path, const MapLoadOptions& opts = {}, MapMetadata* meta = nullptr);

/// Writes a grid by its extension: .npy (any grid), .map (2-D, Free/DirichletObstacle only),
/// .pgm and .png (2-D, Free/DirichletObstacle only: free 255, obstacle 0, readable by
/// load_image_map), .yaml/.yml (write_ros_map with default metadata). Other kinds or dimensions that the
/// format cannot hold are an InputError.
void save_map(const std::string& path, const Grid& grid);

/// Sets `axes` periodic on `grid`; an axis out of range is an InputError naming `path`.
void apply_periodic(Grid& grid, const std::vector<int>& axes, const std::string& path);

}  // namespace hfgrid
