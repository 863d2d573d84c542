// Workspaces an arm moves in, with the two queries the C-space construction needs: a lower bound
// on the clearance (distance to the nearest obstacle, metres) at any point, and an exact
// point-in-obstacle test (for checking paths and for the brute-force tests).
//
// Workspace2D: a 2-D map (workspace metric, x right, y up). Cell (x, y) of the grid (row y = 0
// at the top, as every hfgrid map) is the closed square of side `resolution` whose centre is
// MapMetadata::cell_to_world(x, y): the ROS map_server convention, `origin` = the pose of the
// lower-left pixel's lower-left corner. Every cell that is not Free is an obstacle, and so is
// everything outside the map (the map bounds the workcell).
//
// Workspace3D: boxes (axis-aligned, metres; the space outside them is free and unbounded), or a
// voxel grid (axes x, y, z, all pointing up their axis; voxel (i, j, k) is the closed cube
// [origin + (i, j, k) r, origin + (i + 1, j + 1, k + 1) r]; outside the grid is an obstacle).
//
// Clearance bound of a grid (2-D map or voxels): D(c), the exact Euclidean distance between the
// centres of cell c and the nearest occupied cell (Felzenszwalb & Huttenlocher, "Distance
// Transforms of Sampled Functions", Theory of Computing 8 (2012), the separable squared-EDT of
// their §2-3). The nearest occupied cell's points lie within r sqrt(n)/2 of its centre, and
// distance is 1-Lipschitz, so at a point p whose nearest cell centre is c,
//   clearance(p) >= r (D(c) - sqrt(n)/2) - |p - c|,
// also bounded by p's exact distance to the grid's border. It may underestimate by up to
// sqrt(n) r (a cell diagonal): choose the map resolution finer than the link widths.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "hfgrid/core/grid.h"
#include "hfgrid/core/map_io.h"

namespace hfgrid {

class Workspace2D {
 public:
  Workspace2D() = default;
  /// `grid` is 2-D; `meta` gives resolution and origin (MapMetadata of a ROS map, or built from
  /// --resolution/--origin for a plain image).
  Workspace2D(Grid grid, MapMetadata meta);

  const Grid& grid() const { return grid_; }
  const MapMetadata& meta() const { return meta_; }
  double resolution_m() const { return meta_.resolution_m; }

  /// Continuous cell coordinates (centres at integers) of a metric point.
  std::array<double, 2> to_cell(double x_m, double y_m) const;
  /// The cell containing a metric point (MapMetadata::cell_at_world: a point on a face belongs to
  /// the cell above and to the right), or -1 outside the map.
  Index cell_at(double x_m, double y_m) const;
  /// A lower bound on the distance (metres) from the point to the nearest obstacle; <= 0 means
  /// the point may lie in an obstacle.
  double clearance_m(double x_m, double y_m) const;
  /// Exact: the point lies in an occupied cell (a closed square) or outside the map.
  bool blocked(double x_m, double y_m) const;

 private:
  Grid grid_;
  MapMetadata meta_;
  std::vector<float> dist_cells_;  // D(c) per cell, in cells
  Index w_ = 0, h_ = 0;
};

struct Box3 {
  std::array<double, 3> min_m{}, max_m{};
};

class Workspace3D {
 public:
  Workspace3D() = default;
  /// Boxes (min < max on every axis).
  static Workspace3D from_boxes(std::vector<Box3> boxes);
  /// A voxel grid (3-D, x fastest) with voxel size `resolution_m` and the lower corner of voxel
  /// (0, 0, 0) at `origin_m`; every voxel that is not Free is an obstacle.
  static Workspace3D from_voxels(Grid voxels, double resolution_m, std::array<double, 3> origin_m);
  /// Reads a JSON file: `[{"min": [x, y, z], "max": [x, y, z]}, ...]` or `{"boxes": [...]}`
  /// (metres). Errors name the file and the box.
  static Workspace3D read_boxes_json(const std::string& path);

  bool is_voxels() const { return voxels_.size() > 0; }
  const std::vector<Box3>& boxes() const { return boxes_; }
  const Grid& voxels() const { return voxels_; }
  double resolution_m() const { return res_m_; }
  const std::array<double, 3>& origin_m() const { return origin_m_; }

  double clearance_m(const std::array<double, 3>& p_m) const;
  bool blocked(const std::array<double, 3>& p_m) const;
  /// The voxel containing a point (-1 outside or for a box workspace).
  Index voxel_at(const std::array<double, 3>& p_m) const;
  /// Bounding box of the obstacles (boxes) or of the voxel grid.
  Box3 bounds() const;

 private:
  std::vector<Box3> boxes_;
  Grid voxels_;
  std::vector<float> dist_cells_;
  double res_m_ = 1.0;
  std::array<double, 3> origin_m_{};
};

/// The exact Euclidean distance transform of a 2-D or 3-D grid (in cells, between cell centres)
/// to its cells with `occupied[i]` true; +inf everywhere when none is occupied.
std::vector<float> distance_transform(const GridShape& shape, const std::vector<char>& occupied);

}  // namespace hfgrid
