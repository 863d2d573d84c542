// Pictures of grids and fields: one 2-D slice, scale x scale pixels per cell, 8-bit RGB.
#include <algorithm>
#include <cmath>
#include <limits>

#include "hfgrid/core/colormap.h"
#include "hfgrid/core/error.h"
#include "hfgrid/core/png_image.h"

namespace hfgrid {

namespace {

constexpr Index kMaxPixels = Index{1} << 28;  // 256 Mpixel, 768 MiB of RGB

/// The cells of the drawn slice: cell(x, y) -> linear index.
struct SliceView {
  Index width = 0, height = 0;
  Index base = 0;  // linear index of (0, 0, slice...)
  Index stride_y = 0;
  int scale = 1;

  Index cell(Index x, Index y) const { return base + x + y * stride_y; }
};

SliceView make_view(const GridShape& shape, const SliceOptions& opt, const std::string& what) {
  if (shape.dims() < 1) throw InputError(what + ": empty grid");
  if (opt.scale < 1 || opt.scale > 64)
    throw InputError(what + ": scale " + std::to_string(opt.scale) + " is outside 1..64");
  const int extra = std::max(0, shape.dims() - 2);
  if (static_cast<int>(opt.slice.size()) > extra)
    throw InputError(what + ": " + std::to_string(opt.slice.size()) + " slice coordinates given, a " +
                     std::to_string(shape.dims()) + "-D grid has " + std::to_string(extra) +
                     " axes beyond x and y");
  SliceView v;
  v.width = shape.extent(0);
  v.height = shape.dims() >= 2 ? shape.extent(1) : 1;
  v.stride_y = shape.dims() >= 2 ? shape.stride(1) : 0;
  v.scale = opt.scale;
  for (std::size_t i = 0; i < opt.slice.size(); ++i) {
    const int axis = static_cast<int>(i) + 2;
    const Index c = opt.slice[i];
    if (c < 0 || c >= shape.extent(axis))
      throw InputError(what + ": slice coordinate " + std::to_string(c) + " of axis " + std::to_string(axis) +
                       " is outside 0.." + std::to_string(shape.extent(axis) - 1));
    v.base += c * shape.stride(axis);
  }
  if (v.width * v.height > kMaxPixels / (Index{opt.scale} * opt.scale))
    throw InputError(what + ": picture of " + std::to_string(v.width * opt.scale) + "x" +
                     std::to_string(v.height * opt.scale) + " pixels is too large");
  return v;
}

Image blank_rgb(const SliceView& v) {
  Image img;
  img.width = v.width * v.scale;
  img.height = v.height * v.scale;
  img.channels = 3;
  img.max_value = 255;
  img.samples.assign(static_cast<std::size_t>(img.width * img.height * 3), 0);
  return img;
}

void fill_cell(Image& img, const SliceView& v, Index x, Index y, const Rgb& c) {
  for (Index py = y * v.scale; py < (y + 1) * v.scale; ++py)
    for (Index px = x * v.scale; px < (x + 1) * v.scale; ++px) {
      const auto o = static_cast<std::size_t>((py * img.width + px) * 3);
      img.samples[o] = c[0];
      img.samples[o + 1] = c[1];
      img.samples[o + 2] = c[2];
    }
}

const Rgb* kind_colour(CellKind k, const CellPalette& p) {
  switch (k) {
    case CellKind::Free: return &p.free;
    case CellKind::DirichletObstacle: return &p.dirichlet;
    case CellKind::NeumannObstacle: return &p.neumann;
    case CellKind::Goal: return &p.goal;
    case CellKind::Source: return &p.source;
  }
  return &p.free;
}

/// Paints the pixels whose centres lie within width/2 of segment a-b (pixel coordinates, a pixel
/// p covering [p, p + 1)), and the pixels containing a and b.
void draw_segment(Image& img, std::array<double, 2> a, std::array<double, 2> b, double width_px,
                  const Rgb& c) {
  const double r = width_px / 2;
  // Clip to the picture grown by the line's half width (Liang & Barsky, "A new concept and method
  // for line clipping", ACM TOG 3(1), 1984), so far-away end points keep their precision.
  {
    const double lo[2] = {-r - 1, -r - 1};
    const double hi[2] = {static_cast<double>(img.width) + r + 1, static_cast<double>(img.height) + r + 1};
    const double d[2] = {b[0] - a[0], b[1] - a[1]};
    double t0 = 0, t1 = 1;
    for (std::size_t k = 0; k < 2; ++k) {
      const double pk[2] = {-d[k], d[k]};
      const double qk[2] = {a[k] - lo[k], hi[k] - a[k]};
      for (int e = 0; e < 2; ++e) {
        if (pk[e] == 0) {
          if (qk[e] < 0) return;  // parallel to this edge and outside it
        } else if (pk[e] < 0) {
          t0 = std::max(t0, qk[e] / pk[e]);
        } else {
          t1 = std::min(t1, qk[e] / pk[e]);
        }
      }
    }
    if (t0 > t1) return;
    const std::array<double, 2> a0 = a;
    a = {a0[0] + t0 * d[0], a0[1] + t0 * d[1]};
    b = {a0[0] + t1 * d[0], a0[1] + t1 * d[1]};
  }
  auto paint = [&](Index px, Index py) {
    if (px < 0 || py < 0 || px >= img.width || py >= img.height) return;
    const auto o = static_cast<std::size_t>((py * img.width + px) * 3);
    img.samples[o] = c[0];
    img.samples[o + 1] = c[1];
    img.samples[o + 2] = c[2];
  };
  const double x0 = std::floor(std::min(a[0], b[0]) - r - 1), x1 = std::ceil(std::max(a[0], b[0]) + r + 1);
  const double y0 = std::floor(std::min(a[1], b[1]) - r - 1), y1 = std::ceil(std::max(a[1], b[1]) + r + 1);
  const double dx = b[0] - a[0], dy = b[1] - a[1];
  const double len2 = dx * dx + dy * dy;
  for (double py = std::max(y0, 0.0); py <= std::min(y1, static_cast<double>(img.height - 1)); ++py)
    for (double px = std::max(x0, 0.0); px <= std::min(x1, static_cast<double>(img.width - 1)); ++px) {
      const double cx = px + 0.5, cy = py + 0.5;
      double t = len2 > 0 ? ((cx - a[0]) * dx + (cy - a[1]) * dy) / len2 : 0.0;
      t = std::clamp(t, 0.0, 1.0);
      const double ex = a[0] + t * dx - cx, ey = a[1] + t * dy - cy;
      if (ex * ex + ey * ey <= r * r) paint(static_cast<Index>(px), static_cast<Index>(py));
    }
  for (const auto& p : {a, b})
    if (p[0] >= 0 && p[1] >= 0 && p[0] < static_cast<double>(img.width) &&
        p[1] < static_cast<double>(img.height))
      paint(static_cast<Index>(p[0]), static_cast<Index>(p[1]));
}

/// Circles every goal cell of the slice (at most kMaxRings of them) so a single goal is visible
/// at any scale: a ring of radius max(5, 3 scale) pixels about the cell centre.
void mark_goals(Image& img, const SliceView& v, const Grid& grid, const Rgb& c) {
  constexpr int kMaxRings = 256;
  std::vector<std::array<Index, 2>> goals;
  for (Index y = 0; y < v.height && goals.size() <= kMaxRings; ++y)
    for (Index x = 0; x < v.width; ++x)
      if (grid[v.cell(x, y)] == CellKind::Goal) goals.push_back({x, y});
  if (goals.size() > kMaxRings) return;  // a goal region: its cells are coloured already
  const double r = std::max(5.0, 3.0 * v.scale), t = std::max(2.0, 0.6 * v.scale);
  for (const auto& g : goals) {
    const double cx = (static_cast<double>(g[0]) + 0.5) * v.scale,
                 cy = (static_cast<double>(g[1]) + 0.5) * v.scale;
    for (Index py = std::max<Index>(0, static_cast<Index>(cy - r) - 1);
         py <= std::min<Index>(img.height - 1, static_cast<Index>(cy + r) + 1); ++py)
      for (Index px = std::max<Index>(0, static_cast<Index>(cx - r) - 1);
           px <= std::min<Index>(img.width - 1, static_cast<Index>(cx + r) + 1); ++px) {
        const double d = std::hypot(static_cast<double>(px) + 0.5 - cx, static_cast<double>(py) + 0.5 - cy);
        if (d > r || d < r - t) continue;
        const auto o = static_cast<std::size_t>((py * img.width + px) * 3);
        img.samples[o] = c[0];
        img.samples[o + 1] = c[1];
        img.samples[o + 2] = c[2];
      }
  }
}

}  // namespace

Image render_grid(const Grid& grid, const SliceOptions& view, const CellPalette& palette) {
  const SliceView v = make_view(grid.shape(), view, "grid picture");
  Image img = blank_rgb(v);
  for (Index y = 0; y < v.height; ++y)
    for (Index x = 0; x < v.width; ++x) fill_cell(img, v, x, y, *kind_colour(grid[v.cell(x, y)], palette));
  mark_goals(img, v, grid, palette.goal);
  return img;
}

Image render_field(const Grid& grid, std::span<const double> values, const FieldPngOptions& options) {
  if (values.size() != static_cast<std::size_t>(grid.size()))
    throw InputError("field picture: " + std::to_string(values.size()) + " values for a grid of " +
                     std::to_string(grid.size()) + " cells");
  const SliceView v = make_view(grid.shape(), options.view, "field picture");
  auto transform = [&](double value) {
    constexpr double kMinusInf = -std::numeric_limits<double>::infinity();
    switch (options.scale) {
      case FieldScale::Linear: return value;
      case FieldScale::LogOneMinus: return 1.0 - value > 0 ? std::log10(1.0 - value) : kMinusInf;
      case FieldScale::Log10: return value > 0 ? std::log10(value) : kMinusInf;
    }
    return value;
  };
  auto coloured = [&](CellKind k) {
    return !options.mark_obstacles || k == CellKind::Free || k == CellKind::Goal;
  };
  // Colour range over the drawn cells that take a colour from the map (finite values only).
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (Index y = 0; y < v.height; ++y)
    for (Index x = 0; x < v.width; ++x) {
      const Index i = v.cell(x, y);
      if (!coloured(grid[i])) continue;
      const double t = transform(values[static_cast<std::size_t>(i)]);
      if (!std::isfinite(t)) continue;
      lo = std::min(lo, t);
      hi = std::max(hi, t);
    }
  if (options.vmin) lo = *options.vmin;
  if (options.vmax) hi = *options.vmax;
  if (!std::isfinite(lo) || !std::isfinite(hi)) lo = hi = 0;
  if (options.vmin && options.vmax && !(*options.vmin < *options.vmax))
    throw InputError("field picture: vmin " + std::to_string(*options.vmin) + " is not below vmax " +
                     std::to_string(*options.vmax));

  Image img = blank_rgb(v);
  const Rgb nan_colour{128, 128, 128};
  for (Index y = 0; y < v.height; ++y)
    for (Index x = 0; x < v.width; ++x) {
      const Index i = v.cell(x, y);
      const CellKind k = grid[i];
      if (options.mark_obstacles && k != CellKind::Free) {
        fill_cell(img, v, x, y, *kind_colour(k, options.palette));
        continue;
      }
      const double raw = values[static_cast<std::size_t>(i)];
      if (std::isnan(raw)) {
        fill_cell(img, v, x, y, nan_colour);
        continue;
      }
      const double t = transform(raw);
      // t = -inf (log of 0) clips to the low end; a constant field takes the middle colour.
      const double s = hi > lo ? (t - lo) / (hi - lo) : 0.5;
      fill_cell(img, v, x, y, viridis_rgb8(std::isnan(s) ? 0.0 : s));
    }

  if (options.mark_obstacles) mark_goals(img, v, grid, options.palette.goal);
  const double width_px =
      options.path_width_px > 0 ? options.path_width_px : std::max(1, (options.view.scale + 1) / 2);
  for (const auto& line : options.paths) {
    for (const auto& p : line)
      if (!(std::abs(p[0]) <= 1e15 && std::abs(p[1]) <= 1e15))
        throw InputError("field picture: path point " + std::to_string(p[0]) + "," + std::to_string(p[1]) +
                         " is not finite or beyond 1e15 cells");
    auto to_px = [&](const std::array<double, 2>& p) {
      return std::array<double, 2>{(p[0] + 0.5) * v.scale, (p[1] + 0.5) * v.scale};
    };
    if (line.size() == 1) draw_segment(img, to_px(line[0]), to_px(line[0]), width_px, options.path_colour);
    for (std::size_t j = 1; j < line.size(); ++j)
      draw_segment(img, to_px(line[j - 1]), to_px(line[j]), width_px, options.path_colour);
  }
  return img;
}

void write_grid_png(const std::string& path, const Grid& grid, int scale, const std::vector<Index>& slice) {
  SliceOptions view;
  view.scale = scale;
  view.slice = slice;
  Image img;
  try {
    img = render_grid(grid, view);
  } catch (const InputError& e) {
    throw InputError(where(path, 0, e.what()));
  }
  write_png(path, img);
}

void write_field_png(const std::string& path, const Grid& grid, std::span<const double> values,
                     const FieldPngOptions& options) {
  Image img;
  try {
    img = render_field(grid, values, options);
  } catch (const InputError& e) {
    throw InputError(where(path, 0, e.what()));
  }
  write_png(path, img);
}

}  // namespace hfgrid
