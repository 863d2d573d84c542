// Pictures of a planner's field (plan_picture.h).
#include "hfgrid/planner/plan_picture.h"

#include <algorithm>
#include <cmath>

namespace hfgrid {

Polyline to_polyline(const Streamline& s) {
  Polyline p;
  for (Index i = 0; i < s.size(); ++i) p.push_back({s.point(i)[0], s.dims > 1 ? s.point(i)[1] : 0.0});
  return p;
}

void write_plan_png(const std::string& path, const Planner& pl, const std::vector<Polyline>& paths,
                    const std::vector<Index>& slice) {
  std::vector<double> lg = pl.field().log_values();
  for (double& v : lg) v /= std::log(10.0);
  write_cells_png(path, pl.grid(), lg, paths, slice);
}

void write_cells_png(const std::string& path, const Grid& grid, const std::vector<double>& values,
                     const std::vector<Polyline>& paths, const std::vector<Index>& slice) {
  FieldPngOptions po;
  po.scale = FieldScale::Linear;
  po.paths = paths;
  const Index longest = *std::max_element(grid.shape().extents().begin(), grid.shape().extents().end());
  po.view.scale = static_cast<int>(std::clamp<Index>(1024 / std::max<Index>(longest, 1), 1, 16));
  po.view.slice = slice;
  write_field_png(path, grid, values, po);
}

}  // namespace hfgrid
