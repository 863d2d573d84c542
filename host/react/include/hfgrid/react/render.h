// Pictures of reactive-planning episodes (react/simulation.h): one frame shows the model's field
// log10(u), u = 1 - phi (viridis), the obstacles the model knew from the start (black), the ones
// sensed on contact (blue), the true obstacles still unknown to the model (orange), the goal (red)
// and the effector's trail (magenta); a strip puts frames side by side.
#pragma once

#include <string>
#include <vector>

#include "hfgrid/core/image.h"
#include "hfgrid/react/simulation.h"

namespace hfgrid {

/// Renders one frame. For 3-D and higher grids the slice through `slice` (axes 2, 3, ...) is drawn.
Image render_react_frame(const Grid& truth, const Grid& known, const ReactFrame& frame, int scale,
                         const std::vector<Index>& slice = {});

/// Places 8-bit RGB images side by side, `gap_px` white pixels apart (heights may differ).
Image frame_strip(const std::vector<Image>& images, int gap_px = 6);

/// Writes frame_NNNN.png for every frame into `dir` (created if missing) and `strip.png` with up
/// to `strip_frames` evenly chosen frames (first and last included). Returns the strip's path.
std::string write_react_frames(const std::string& dir, const Grid& truth, const Grid& known,
                               const std::vector<ReactFrame>& frames, int scale, std::size_t strip_frames = 6,
                               const std::vector<Index>& slice = {});

}  // namespace hfgrid
