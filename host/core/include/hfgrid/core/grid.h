// The n-dimensional regular grid shared by every part of hfgrid.
//
// Coordinates: a point is written x,y[,z,...]; axis 0 (x) is the fastest-varying axis. In 2-D,
// (0,0) is the upper-left cell and y grows downwards (the MovingAI convention); the linear
// index of (x0, x1, ..., x_{n-1}) is x0 + e0 * (x1 + e1 * (x2 + ...)). Arrays are stored in C
// order with x fastest, so a 2-D `.npy` has shape (H, W) and a 3-D one (Z, Y, X).
//
// Neighbourhood: the 2n Manhattan neighbours (Connolly & Grupen 1993, §3.1). A periodic axis
// wraps around (revolute joints). Outside every non-periodic axis lies a ghost ring of cells
// held at 1: the obstacle boundary of a Dirichlet solution (§3.2) and the flow source of a
// Neumann solution (§3.1.2).
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "hfgrid/core/cell_kind.h"

namespace hfgrid {

inline constexpr int kMaxDims = 8;

using Index = std::int64_t;
using Coord = std::vector<Index>;

/// Extents and periodicity of an n-D grid (1 <= n <= kMaxDims).
class GridShape {
 public:
  GridShape() = default;
  /// Throws InputError on an empty shape, more than kMaxDims axes, a non-positive extent, or
  /// more cells than fit in memory (the limit is kMaxCells).
  explicit GridShape(std::vector<Index> extents, std::vector<bool> periodic = {});

  static constexpr Index kMaxCells = Index{1} << 34;

  int dims() const { return static_cast<int>(extents_.size()); }
  Index extent(int axis) const { return extents_[static_cast<std::size_t>(axis)]; }
  const std::vector<Index>& extents() const { return extents_; }
  bool periodic(int axis) const { return periodic_[static_cast<std::size_t>(axis)]; }
  const std::vector<bool>& periodic_axes() const { return periodic_; }
  void set_periodic(int axis, bool periodic);
  Index stride(int axis) const { return strides_[static_cast<std::size_t>(axis)]; }
  Index size() const { return size_; }

  bool contains(std::span<const Index> coord) const;
  Index index(std::span<const Index> coord) const;
  Coord coord(Index index) const;

  /// The neighbour of `cell` one step along `axis` in direction `dir` (+1 or -1), wrapped on a
  /// periodic axis; -1 when the step leaves the grid (the neighbour is the ghost ring).
  Index neighbor(Index cell, int axis, int dir) const;

  /// "W,H[,D...]" with "p" after periodic extents, e.g. "256,256" or "64p,64p,32".
  std::string to_string() const;

  bool operator==(const GridShape&) const = default;

 private:
  std::vector<Index> extents_;
  std::vector<bool> periodic_;
  std::vector<Index> strides_;
  Index size_ = 0;
};

/// Walks the cells of a shape in index order keeping their coordinates, so that a neighbour
/// step costs a comparison instead of the division GridShape::neighbor needs to find the
/// coordinate. `neighbor` has GridShape::neighbor's meaning (periodic axes wrap; -1 for the ring).
///
///   for (CellCursor c(shape); c.valid(); c.next()) ... c.cell() ... c.neighbor(axis, dir) ...
class CellCursor {
 public:
  explicit CellCursor(const GridShape& shape) : dims_(shape.dims()), size_(shape.size()) {
    for (int a = 0; a < dims_; ++a) {
      const auto k = static_cast<std::size_t>(a);
      e_[k] = shape.extent(a);
      s_[k] = shape.stride(a);
      per_[k] = shape.periodic(a);
    }
  }
  bool valid() const { return cell_ < size_; }
  Index cell() const { return cell_; }
  Index coord(int axis) const { return x_[static_cast<std::size_t>(axis)]; }
  void next() {
    ++cell_;
    for (std::size_t a = 0; a < static_cast<std::size_t>(dims_); ++a) {
      if (++x_[a] < e_[a]) return;
      x_[a] = 0;
    }
  }
  Index neighbor(int axis, int dir) const {
    const auto a = static_cast<std::size_t>(axis);
    const Index nx = x_[a] + dir;
    if (nx >= 0 && nx < e_[a]) return cell_ + dir * s_[a];
    if (!per_[a]) return -1;
    return cell_ + (dir > 0 ? -(e_[a] - 1) : e_[a] - 1) * s_[a];  // the wrap to the far face
  }

 private:
  int dims_;
  Index size_;
  Index cell_ = 0;
  std::array<Index, kMaxDims> x_{}, e_{}, s_{};
  std::array<bool, kMaxDims> per_{};
};

/// A grid of cell kinds.
class Grid {
 public:
  Grid() = default;
  explicit Grid(GridShape shape, CellKind fill = CellKind::Free);

  const GridShape& shape() const { return shape_; }
  GridShape& shape() { return shape_; }
  int dims() const { return shape_.dims(); }
  Index size() const { return shape_.size(); }

  CellKind operator[](Index i) const { return cells_[static_cast<std::size_t>(i)]; }
  CellKind& operator[](Index i) { return cells_[static_cast<std::size_t>(i)]; }
  CellKind at(std::span<const Index> coord) const { return (*this)[shape_.index(coord)]; }
  void set(std::span<const Index> coord, CellKind kind) { (*this)[shape_.index(coord)] = kind; }

  const std::vector<CellKind>& cells() const { return cells_; }
  std::vector<CellKind>& cells() { return cells_; }

  Index count(CellKind kind) const;

  /// Every obstacle (Dirichlet or Neumann) becomes `obstacle` (the `--bc` option).
  void set_obstacle_kind(CellKind obstacle);

  bool operator==(const Grid&) const = default;

 private:
  GridShape shape_;
  std::vector<CellKind> cells_;
};

/// Parses "X,Y[,Z...]" into a coordinate; `what` names the option in the error message.
Coord parse_coord(const std::string& text, const std::string& what);
/// Parses a comma-separated list of finite numbers ("1.0,0.5"); `what` names the option in errors.
std::vector<double> parse_number_list(const std::string& text, const std::string& what);
/// Parses "W,H[,D...]" (positive integers).
std::vector<Index> parse_extents(const std::string& text, const std::string& what);
/// Parses a comma-separated list of axis numbers, e.g. "0,1".
std::vector<int> parse_axes(const std::string& text, int dims, const std::string& what);
std::string format_coord(std::span<const Index> coord);

}  // namespace hfgrid
