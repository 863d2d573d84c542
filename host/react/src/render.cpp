#include "hfgrid/react/render.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "hfgrid/core/error.h"
#include "hfgrid/core/png_image.h"

namespace hfgrid {

Image render_react_frame(const Grid& truth, const Grid& known, const ReactFrame& frame, int scale,
                         const std::vector<Index>& slice) {
  // Cell kinds chosen only for their palette colours: known obstacles Dirichlet (black), sensed
  // obstacles Neumann (blue), true obstacles still unknown Source (orange).
  Grid view = frame.model;
  for (Index i = 0; i < view.size(); ++i) {
    if (is_blocked(known[i]))
      view[i] = CellKind::DirichletObstacle;
    else if (is_blocked(frame.model[i]))
      view[i] = CellKind::NeumannObstacle;
    else if (is_blocked(truth[i]))
      view[i] = CellKind::Source;
  }
  FieldPngOptions po;
  po.view.scale = scale;
  po.view.slice = slice;
  po.scale = FieldScale::Log10;  // u = 1 - phi spans many decades; u = 0 clips to the low end
  po.palette.neumann = {40, 90, 230};
  po.palette.source = {255, 170, 60};
  po.paths.push_back(frame.trail);
  return render_field(view, frame.u, po);
}

Image frame_strip(const std::vector<Image>& images, int gap_px) {
  Image out;
  out.channels = 3;
  out.max_value = 255;
  for (const auto& im : images) {
    if (im.channels != 3 || im.max_value != 255) throw InputError("frame_strip: frames must be 8-bit RGB");
    out.width += im.width;
    out.height = std::max(out.height, im.height);
  }
  if (!images.empty()) out.width += gap_px * static_cast<Index>(images.size() - 1);
  out.samples.assign(static_cast<std::size_t>(out.width * out.height * 3), 255);
  Index x0 = 0;
  for (const auto& im : images) {
    for (Index y = 0; y < im.height; ++y)
      for (Index x = 0; x < im.width; ++x)
        for (int c = 0; c < 3; ++c)
          out.samples[static_cast<std::size_t>((y * out.width + x0 + x) * 3 + c)] = im.sample(x, y, c);
    x0 += im.width + gap_px;
  }
  return out;
}

std::string write_react_frames(const std::string& dir, const Grid& truth, const Grid& known,
                               const std::vector<ReactFrame>& frames, int scale, std::size_t strip_frames,
                               const std::vector<Index>& slice) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError("--frames: cannot create directory " + dir + ": " + ec.message());
  std::vector<Image> all;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    all.push_back(render_react_frame(truth, known, frames[i], scale, slice));
    char name[32];
    std::snprintf(name, sizeof name, "frame_%04zu.png", i);
    write_png((std::filesystem::path(dir) / name).string(), all.back());
  }
  std::vector<Image> pick;
  const std::size_t m = std::min(strip_frames, all.size());
  for (std::size_t k = 0; k < m; ++k) {
    const std::size_t i = m == 1 ? all.size() - 1 : k * (all.size() - 1) / (m - 1);
    pick.push_back(all[i]);
  }
  const std::string strip = (std::filesystem::path(dir) / "strip.png").string();
  if (!pick.empty()) write_png(strip, frame_strip(pick));
  return strip;
}

}  // namespace hfgrid
