#include "hfgrid/core/grid.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>

#include "hfgrid/core/error.h"

namespace hfgrid {

GridShape::GridShape(std::vector<Index> extents, std::vector<bool> periodic)
    : extents_(std::move(extents)), periodic_(std::move(periodic)) {
  if (extents_.empty()) throw InputError("grid shape: no axes");
  if (extents_.size() > static_cast<std::size_t>(kMaxDims))
    throw InputError("grid shape: " + std::to_string(extents_.size()) + " axes, at most " +
                     std::to_string(kMaxDims) + " supported");
  if (periodic_.empty()) periodic_.assign(extents_.size(), false);
  if (periodic_.size() != extents_.size())
    throw InputError("grid shape: periodicity given for " + std::to_string(periodic_.size()) +
                     " axes, grid has " + std::to_string(extents_.size()));
  strides_.resize(extents_.size());
  Index size = 1;
  for (std::size_t a = 0; a < extents_.size(); ++a) {
    if (extents_[a] <= 0)
      throw InputError("grid shape: extent of axis " + std::to_string(a) + " is " +
                       std::to_string(extents_[a]) + ", must be positive");
    strides_[a] = size;
    if (size > kMaxCells / extents_[a])
      throw InputError("grid shape: " + to_string() + " has more than " + std::to_string(kMaxCells) +
                       " cells, too large for memory");
    size *= extents_[a];
  }
  size_ = size;
}

void GridShape::set_periodic(int axis, bool periodic) {
  if (axis < 0 || axis >= dims())
    throw InputError("periodic axis " + std::to_string(axis) + " out of range for a " +
                     std::to_string(dims()) + "-D grid");
  periodic_[static_cast<std::size_t>(axis)] = periodic;
}

bool GridShape::contains(std::span<const Index> coord) const {
  if (coord.size() != extents_.size()) return false;
  for (std::size_t a = 0; a < coord.size(); ++a)
    if (coord[a] < 0 || coord[a] >= extents_[a]) return false;
  return true;
}

Index GridShape::index(std::span<const Index> coord) const {
  Index i = 0;
  for (std::size_t a = 0; a < coord.size(); ++a) i += coord[a] * strides_[a];
  return i;
}

Coord GridShape::coord(Index index) const {
  Coord c(extents_.size());
  for (std::size_t a = 0; a < extents_.size(); ++a) {
    c[a] = index % extents_[a];
    index /= extents_[a];
  }
  return c;
}

Index GridShape::neighbor(Index cell, int axis, int dir) const {
  const auto a = static_cast<std::size_t>(axis);
  const Index x = (cell / strides_[a]) % extents_[a];
  const Index nx = x + dir;
  if (nx >= 0 && nx < extents_[a]) return cell + dir * strides_[a];
  if (!periodic_[a]) return -1;
  const Index wrapped = (nx + extents_[a]) % extents_[a];
  return cell + (wrapped - x) * strides_[a];
}

std::string GridShape::to_string() const {
  std::string s;
  for (std::size_t a = 0; a < extents_.size(); ++a) {
    if (a) s += ",";
    s += std::to_string(extents_[a]);
    if (a < periodic_.size() && periodic_[a]) s += "p";
  }
  return s;
}

Grid::Grid(GridShape shape, CellKind fill)
    : shape_(std::move(shape)), cells_(static_cast<std::size_t>(shape_.size()), fill) {}

Index Grid::count(CellKind kind) const {
  return static_cast<Index>(std::count(cells_.begin(), cells_.end(), kind));
}

void Grid::set_obstacle_kind(CellKind obstacle) {
  // a select, not a branch: the loop vectorises, and obstacles need not be predictable
  for (auto& c : cells_)
    c = (c == CellKind::DirichletObstacle || c == CellKind::NeumannObstacle) ? obstacle : c;
}

namespace {

std::vector<std::string> split_commas(const std::string& text) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(text);
  while (std::getline(in, part, ',')) parts.push_back(part);
  if (!text.empty() && text.back() == ',') parts.emplace_back();
  return parts;
}

Index parse_integer(const std::string& s, const std::string& what, const std::string& whole) {
  Index v = 0;
  const char* first = s.data();
  const char* last = s.data() + s.size();
  while (first < last && *first == ' ') ++first;
  auto [ptr, ec] = std::from_chars(first, last, v);
  if (ec != std::errc() || ptr != last || first == last)
    throw InputError(what + ": '" + whole + "' is not a comma-separated list of integers");
  return v;
}

}  // namespace

Coord parse_coord(const std::string& text, const std::string& what) {
  Coord c;
  for (const auto& p : split_commas(text)) c.push_back(parse_integer(p, what, text));
  if (c.empty()) throw InputError(what + ": empty coordinate");
  return c;
}

std::vector<double> parse_number_list(const std::string& text, const std::string& what) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      throw InputError(what + ": '" + item + "' is not a number (in '" + text + "')");
    }
    if (item.find_first_not_of(" \t", used) != std::string::npos || !std::isfinite(v))
      throw InputError(what + ": '" + item + "' is not a finite number (in '" + text + "')");
    out.push_back(v);
  }
  if (out.empty() || (!text.empty() && text.back() == ','))
    throw InputError(what + ": expected a comma-separated list of numbers, got '" + text + "'");
  return out;
}

std::vector<Index> parse_extents(const std::string& text, const std::string& what) {
  auto e = parse_coord(text, what);
  for (auto v : e)
    if (v <= 0) throw InputError(what + ": '" + text + "' has a non-positive extent");
  return e;
}

std::vector<int> parse_axes(const std::string& text, int dims, const std::string& what) {
  std::vector<int> axes;
  for (auto v : parse_coord(text, what)) {
    if (v < 0 || v >= dims)
      throw InputError(what + ": axis " + std::to_string(v) + " out of range for a " + std::to_string(dims) +
                       "-D grid");
    axes.push_back(static_cast<int>(v));
  }
  return axes;
}

std::string format_coord(std::span<const Index> coord) {
  std::string s;
  for (std::size_t a = 0; a < coord.size(); ++a) {
    if (a) s += ",";
    s += std::to_string(coord[a]);
  }
  return s;
}

}  // namespace hfgrid
