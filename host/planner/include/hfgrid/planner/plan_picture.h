// Pictures of a planner's field with paths over it (`hfgrid plan --png`).
#pragma once

#include <string>
#include <vector>

#include "hfgrid/core/png_image.h"
#include "hfgrid/planner/planner.h"

namespace hfgrid {

/// The first two coordinates of each point of a path (a 1-D path gets y = 0).
Polyline to_polyline(const Streamline& path);

/// Writes the field as log10(1 - phi) (finite wherever a goal is reachable) with `paths` over it;
/// `slice` fixes the axes past the second of an n-D grid. Scaled to about 1024 pixels.
void write_plan_png(const std::string& path, const Planner& planner, const std::vector<Polyline>& paths,
                    const std::vector<Index>& slice);
/// The same picture of any per-cell `values` of `grid` (linear colour scale), e.g. the rounds of
/// goal expansion on the chip (chip/complete.h).
void write_cells_png(const std::string& path, const Grid& grid, const std::vector<double>& values,
                     const std::vector<Polyline>& paths, const std::vector<Index>& slice);

}  // namespace hfgrid
