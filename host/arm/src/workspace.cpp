// Workspaces of arms: clearance bounds and exact obstacle tests (arm/workspace.h).
#include "hfgrid/arm/workspace.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>

#include "hfgrid/core/error.h"
#include "hfgrid/core/input_limits.h"
#include "hfgrid/core/json_input.h"

namespace hfgrid {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// One 1-D pass of the squared distance transform, the lower envelope of parabolas
// (Felzenszwalb & Huttenlocher 2012, Algorithm 1): d(q) = min_p ((q - p)^2 + f(p)).
void edt_1d(const double* f, Index n, double* d, Index* v, double* z) {
  const double inf = std::numeric_limits<double>::infinity();
  Index first = 0;
  while (first < n && f[first] == inf) ++first;
  if (first == n) {
    for (Index q = 0; q < n; ++q) d[q] = inf;
    return;
  }
  // Parabolas only at finite samples; z[0] = -inf, so the while loop stops at k = 0.
  auto meet = [&](Index q, Index p) {
    return ((f[q] + static_cast<double>(q * q)) - (f[p] + static_cast<double>(p * p))) /
           (2.0 * static_cast<double>(q - p));
  };
  Index k = 0;
  v[0] = first;
  z[0] = -inf;
  z[1] = inf;
  for (Index q = first + 1; q < n; ++q) {
    if (f[q] == inf) continue;
    double s = meet(q, v[k]);
    while (s <= z[k]) {
      --k;
      s = meet(q, v[k]);
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = inf;
  }
  k = 0;
  for (Index q = 0; q < n; ++q) {
    while (z[k + 1] < static_cast<double>(q)) ++k;
    const double dq = static_cast<double>(q - v[k]);
    d[q] = dq * dq + f[v[k]];
  }
}

double box_distance(const Box3& b, const std::array<double, 3>& p) {
  double s = 0;
  for (int a = 0; a < 3; ++a) {
    const double d = std::max({b.min_m[a] - p[a], 0.0, p[a] - b.max_m[a]});
    s += d * d;
  }
  return std::sqrt(s);
}

}  // namespace

std::vector<float> distance_transform(const GridShape& shape, const std::vector<char>& occupied) {
  const int n = shape.dims();
  const Index size = shape.size();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> g(static_cast<std::size_t>(size));
  for (Index i = 0; i < size; ++i)
    g[static_cast<std::size_t>(i)] = occupied[static_cast<std::size_t>(i)] ? 0.0 : inf;
  Index maxe = 0;
  for (int a = 0; a < n; ++a) maxe = std::max(maxe, shape.extent(a));
  // Separable: one 1-D transform along every line of every axis in turn (F&H 2012, §3).
  for (int a = 0; a < n; ++a) {
    const Index e = shape.extent(a), st = shape.stride(a);
    const Index lines = size / e;
    std::vector<double> f(static_cast<std::size_t>(maxe)), d(static_cast<std::size_t>(maxe)),
        z(static_cast<std::size_t>(maxe + 1));
    std::vector<Index> v(static_cast<std::size_t>(maxe));
    for (Index l = 0; l < lines; ++l) {
      // The first cell of line l: l enumerates the other axes' coordinates.
      const Index lo = l % st, hi = l / st;
      const Index first = lo + hi * st * e;
      for (Index q = 0; q < e; ++q)
        f[static_cast<std::size_t>(q)] = g[static_cast<std::size_t>(first + q * st)];
      edt_1d(f.data(), e, d.data(), v.data(), z.data());
      for (Index q = 0; q < e; ++q)
        g[static_cast<std::size_t>(first + q * st)] = d[static_cast<std::size_t>(q)];
    }
  }
  std::vector<float> out(static_cast<std::size_t>(size));
  for (Index i = 0; i < size; ++i) {
    const double v = g[static_cast<std::size_t>(i)];
    out[static_cast<std::size_t>(i)] = v == inf ? kInf : static_cast<float>(std::sqrt(v));
  }
  return out;
}

Workspace2D::Workspace2D(Grid grid, MapMetadata meta) : grid_(std::move(grid)), meta_(std::move(meta)) {
  if (grid_.dims() != 2)
    throw InputError("--workspace: a planar arm needs a 2-D map, got " + std::to_string(grid_.dims()) + "-D");
  if (!(meta_.resolution_m > 0 && std::isfinite(meta_.resolution_m)))
    throw InputError("--resolution: must be a positive number of metres per cell");
  w_ = grid_.shape().extent(0);
  h_ = grid_.shape().extent(1);
  std::vector<char> occ(static_cast<std::size_t>(grid_.size()));
  for (Index i = 0; i < grid_.size(); ++i) occ[static_cast<std::size_t>(i)] = grid_[i] != CellKind::Free;
  dist_cells_ = distance_transform(grid_.shape(), occ);
}

std::array<double, 2> Workspace2D::to_cell(double x_m, double y_m) const {
  return meta_.world_to_cell(x_m, y_m, h_);
}

Index Workspace2D::cell_at(double x_m, double y_m) const {
  const auto c = meta_.cell_at_world(x_m, y_m, w_, h_);
  return c ? (*c)[0] + w_ * (*c)[1] : -1;
}

double Workspace2D::clearance_m(double x_m, double y_m) const {
  const auto c = to_cell(x_m, y_m);
  // Exact distance to the map's border (everything outside is an obstacle), in cells.
  const double border = std::min(
      {c[0] + 0.5, static_cast<double>(w_) - 0.5 - c[0], c[1] + 0.5, static_cast<double>(h_) - 0.5 - c[1]});
  if (border <= 0) return 0.0;
  const Index ix = std::clamp<Index>(static_cast<Index>(std::lround(c[0])), 0, w_ - 1);
  const Index iy = std::clamp<Index>(static_cast<Index>(std::lround(c[1])), 0, h_ - 1);
  const double ex = c[0] - static_cast<double>(ix), ey = c[1] - static_cast<double>(iy);
  // clearance(p) >= r (D(c) - sqrt(2)/2) - |p - c| (arm/workspace.h).
  const double dc = static_cast<double>(dist_cells_[static_cast<std::size_t>(ix + w_ * iy)]);
  const double bound = dc - 0.70710678118654757 - std::sqrt(ex * ex + ey * ey);
  return std::min(bound, border) * meta_.resolution_m;
}

bool Workspace2D::blocked(double x_m, double y_m) const {
  const auto c = to_cell(x_m, y_m);
  const double fx = std::floor(c[0] + 0.5), fy = std::floor(c[1] + 0.5);
  if (!(fx >= 0 && fy >= 0 && fx < static_cast<double>(w_) && fy < static_cast<double>(h_))) return true;
  return grid_[static_cast<Index>(fx) + w_ * static_cast<Index>(fy)] != CellKind::Free;
}

Workspace3D Workspace3D::from_boxes(std::vector<Box3> boxes) {
  for (std::size_t i = 0; i < boxes.size(); ++i)
    for (int a = 0; a < 3; ++a)
      if (!(std::isfinite(boxes[i].min_m[a]) && std::isfinite(boxes[i].max_m[a]) &&
            boxes[i].min_m[a] < boxes[i].max_m[a]))
        throw InputError("box " + std::to_string(i) + ": needs finite min < max on every axis");
  Workspace3D w;
  w.boxes_ = std::move(boxes);
  return w;
}

Workspace3D Workspace3D::from_voxels(Grid voxels, double resolution_m, std::array<double, 3> origin_m) {
  if (voxels.dims() != 3)
    throw InputError("--voxels: needs a 3-D grid, got " + std::to_string(voxels.dims()) + "-D");
  if (!(resolution_m > 0 && std::isfinite(resolution_m)))
    throw InputError("--resolution: must be a positive number of metres");
  Workspace3D w;
  w.voxels_ = std::move(voxels);
  w.res_m_ = resolution_m;
  w.origin_m_ = origin_m;
  std::vector<char> occ(static_cast<std::size_t>(w.voxels_.size()));
  for (Index i = 0; i < w.voxels_.size(); ++i)
    occ[static_cast<std::size_t>(i)] = w.voxels_[i] != CellKind::Free;
  w.dist_cells_ = distance_transform(w.voxels_.shape(), occ);
  return w;
}

Workspace3D Workspace3D::read_boxes_json(const std::string& path) {
  nlohmann::json j = parse_json_input(read_input_file(path, default_input_limits().max_text_bytes), path);
  if (j.is_object()) {
    if (!j.contains("boxes"))
      throw InputError(where(path, 0, "expected a list of boxes or an object with \"boxes\""));
    j = j["boxes"];
  }
  if (!j.is_array()) throw InputError(where(path, 0, "\"boxes\" must be a list"));
  std::vector<Box3> boxes;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const auto& b = j[i];
    const std::string name = "box " + std::to_string(i);
    if (!b.is_object() || !b.contains("min") || !b.contains("max"))
      throw InputError(where(path, 0, name + ": needs \"min\": [x, y, z] and \"max\": [x, y, z] (metres)"));
    Box3 box;
    for (const char* key : {"min", "max"}) {
      const auto& v = b[key];
      if (!v.is_array() || v.size() != 3)
        throw InputError(where(path, 0, name + ": \"" + key + "\" must be [x, y, z]"));
      for (int a = 0; a < 3; ++a) {
        if (!v[static_cast<std::size_t>(a)].is_number())
          throw InputError(where(path, 0, name + ": \"" + key + "\" holds a non-number"));
        (std::string(key) == "min" ? box.min_m : box.max_m)[static_cast<std::size_t>(a)] =
            v[static_cast<std::size_t>(a)].get<double>();
      }
    }
    for (int a = 0; a < 3; ++a)
      if (!(box.min_m[a] < box.max_m[a]))
        throw InputError(where(path, 0, name + ": min must be below max on every axis"));
    boxes.push_back(box);
  }
  return from_boxes(std::move(boxes));
}

Index Workspace3D::voxel_at(const std::array<double, 3>& p) const {
  if (!is_voxels()) return -1;
  Coord c(3);
  for (int a = 0; a < 3; ++a) {
    const double f = std::floor((p[a] - origin_m_[a]) / res_m_);
    if (!(f >= 0 && f < static_cast<double>(voxels_.shape().extent(a)))) return -1;
    c[static_cast<std::size_t>(a)] = static_cast<Index>(f);
  }
  return voxels_.shape().index(c);
}

double Workspace3D::clearance_m(const std::array<double, 3>& p) const {
  if (!is_voxels()) {
    double d = std::numeric_limits<double>::infinity();
    for (const auto& b : boxes_) d = std::min(d, box_distance(b, p));
    return d;
  }
  // The same bound as in 2-D with sqrt(3)/2 (arm/workspace.h); voxel centres at integers.
  const auto& sh = voxels_.shape();
  double border = std::numeric_limits<double>::infinity();
  std::array<Index, 3> ic{};
  double e2 = 0;
  for (int a = 0; a < 3; ++a) {
    const double c = (p[a] - origin_m_[a]) / res_m_ - 0.5;
    const double ext = static_cast<double>(sh.extent(a));
    border = std::min({border, c + 0.5, ext - 0.5 - c});
    ic[a] = std::clamp<Index>(static_cast<Index>(std::lround(c)), 0, sh.extent(a) - 1);
    const double e = c - static_cast<double>(ic[a]);
    e2 += e * e;
  }
  if (border <= 0) return 0.0;
  const double dc = static_cast<double>(
      dist_cells_[static_cast<std::size_t>(ic[0] + sh.stride(1) * ic[1] + sh.stride(2) * ic[2])]);
  return std::min(dc - 0.86602540378443860 - std::sqrt(e2), border) * res_m_;
}

bool Workspace3D::blocked(const std::array<double, 3>& p) const {
  if (!is_voxels()) {
    for (const auto& b : boxes_)
      if (p[0] >= b.min_m[0] && p[0] <= b.max_m[0] && p[1] >= b.min_m[1] && p[1] <= b.max_m[1] &&
          p[2] >= b.min_m[2] && p[2] <= b.max_m[2])
        return true;
    return false;
  }
  // Closed voxels: a point on a face belongs to both neighbours.
  const auto& sh = voxels_.shape();
  std::array<Index, 3> lo{}, hi{};
  for (int a = 0; a < 3; ++a) {
    const double c = (p[a] - origin_m_[a]) / res_m_;
    if (!(c >= 0 && c <= static_cast<double>(sh.extent(a)))) return true;
    lo[a] = std::clamp<Index>(static_cast<Index>(std::ceil(c)) - 1, 0, sh.extent(a) - 1);
    hi[a] = std::clamp<Index>(static_cast<Index>(std::floor(c)), 0, sh.extent(a) - 1);
  }
  for (Index z = lo[2]; z <= hi[2]; ++z)
    for (Index y = lo[1]; y <= hi[1]; ++y)
      for (Index x = lo[0]; x <= hi[0]; ++x)
        if (voxels_[x + sh.stride(1) * y + sh.stride(2) * z] != CellKind::Free) return true;
  return false;
}

Box3 Workspace3D::bounds() const {
  if (is_voxels()) {
    Box3 b;
    for (int a = 0; a < 3; ++a) {
      b.min_m[a] = origin_m_[a];
      b.max_m[a] = origin_m_[a] + res_m_ * static_cast<double>(voxels_.shape().extent(a));
    }
    return b;
  }
  Box3 b{{0, 0, 0}, {0, 0, 0}};
  if (boxes_.empty()) return b;
  b = boxes_[0];
  for (const auto& x : boxes_)
    for (int a = 0; a < 3; ++a) {
      b.min_m[a] = std::min(b.min_m[a], x.min_m[a]);
      b.max_m[a] = std::max(b.max_m[a], x.max_m[a]);
    }
  return b;
}

}  // namespace hfgrid
