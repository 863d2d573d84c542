// libFuzzer target: hfgrid::Workspace3D::read_boxes_json (host/arm/src/workspace.cpp), the arm
// workspace's obstacle boxes, on arbitrary bytes. Expected outcomes: a box workspace, or
// InputError (workspace.h; the JSON itself through core's parse_json_input). Checked on
// success: every box is finite with min < max on every axis, the workspace's bounds hold every
// box, and the centre of every box is blocked with a clearance bound <= 0 (blocked() is exact,
// clearance_m() a lower bound on the distance to the nearest obstacle).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "fuzz_util.h"
#include "hfgrid/arm/workspace.h"
#include "hfgrid/core/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hfgrid;
  const std::string path = fuzz::write_input("boxes.json", data, size);
  std::optional<Workspace3D> ws;
  try {
    ws = Workspace3D::read_boxes_json(path);
  } catch (const InputError&) {
    return 0;
  }
  fuzz::check(!ws->is_voxels(), "a boxes file makes a box workspace");
  if (ws->boxes().empty()) return 0;
  const Box3 bounds = ws->bounds();
  std::size_t checked = 0;
  for (const Box3& b : ws->boxes()) {
    std::array<double, 3> centre{};
    for (std::size_t a = 0; a < 3; ++a) {
      fuzz::check(std::isfinite(b.min_m[a]) && std::isfinite(b.max_m[a]), "box corners are finite");
      fuzz::check(b.min_m[a] < b.max_m[a], "min < max on every axis");
      fuzz::check(bounds.min_m[a] <= b.min_m[a] && b.max_m[a] <= bounds.max_m[a],
                  "the bounds hold every box");
      centre[a] = b.min_m[a] / 2 + b.max_m[a] / 2;  // no overflow for corners near the largest double
    }
    // Each query is linear in the boxes: a few hundred keep a 64-KiB input within the time limit.
    if (++checked > 256) continue;
    fuzz::check(ws->blocked(centre), "the centre of a box is blocked");
    fuzz::check(!(ws->clearance_m(centre) > 0), "the clearance bound at a box's centre is <= 0");
  }
  return 0;
}
