// An independent check of a planned 2-D path: does any segment cross a blocked cell or the ghost
// ring? Written apart from the streamline's own segment test (streamline.cpp) so that the
// planner's acceptance (`hfgrid plan --scen --verify`, docs/planner.md) does not grade itself.
#pragma once

#include "hfgrid/core/grid.h"
#include "hfgrid/planner/streamline.h"

namespace hfgrid {

/// The number of segments of `path` that meet the open square of a blocked cell (or of a ghost
/// cell past a non-periodic edge), by the separating-axis test of a segment against an
/// axis-aligned box (Ericson, "Real-Time Collision Detection", 2005, §5.3.3). Touching a cell's
/// boundary does not count. Periodic axes: each segment is taken the short way round.
/// InputError for a grid that is not 2-D.
Index blocked_crossings(const Grid& grid, const Streamline& path);

}  // namespace hfgrid
