#include "hfgrid/distributed/local_block.h"

namespace hfgrid::distributed {

LocalBlock::LocalBlock(const BlockPartition& partition, int rank, const Grid& grid)
    : partition_(partition), rank_(rank), box_(partition.box(rank)) {
  const GridShape& shape = partition_.shape();
  const int dims = shape.dims();
  padded_strides_.resize(static_cast<std::size_t>(dims));
  Index size = 1;
  for (int a = 0; a < dims; ++a) {
    padded_strides_[static_cast<std::size_t>(a)] = size;
    size *= box_.extent(a) + 2;
  }
  padded_size_ = size;
  codes_.assign(static_cast<std::size_t>(size), kUnusedCode);
  own_cells_.reserve(static_cast<std::size_t>(box_.size()));

  // Walk the padded box in index order (axis 0 fastest) with an odometer q over [0, e_a + 2).
  std::vector<Index> q(static_cast<std::size_t>(dims), 0);
  Coord g(static_cast<std::size_t>(dims));
  for (Index p = 0; p < size; ++p) {
    int outside = 0, out_axis = -1;
    for (int a = 0; a < dims; ++a) {
      const auto ua = static_cast<std::size_t>(a);
      g[ua] = box_.lo[ua] + q[ua] - 1;
      if (q[ua] == 0 || q[ua] == box_.extent(a) + 1) {
        ++outside;
        out_axis = a;
      }
    }
    if (outside == 0) {
      own_cells_.push_back(p);
      codes_[static_cast<std::size_t>(p)] = cell_kind_code(grid[shape.index(g)]);
    } else if (outside == 1) {  // a face ghost: one step off the box along out_axis
      const auto ua = static_cast<std::size_t>(out_axis);
      const Index e = shape.extent(out_axis);
      if (g[ua] < 0 || g[ua] >= e) {
        if (shape.periodic(out_axis)) {
          g[ua] = (g[ua] + e) % e;
        } else {
          codes_[static_cast<std::size_t>(p)] = kRingCode;
        }
      }
      if (codes_[static_cast<std::size_t>(p)] != kRingCode) {
        codes_[static_cast<std::size_t>(p)] = cell_kind_code(grid[shape.index(g)]);
        halo_cells_.push_back(p);
        halo_coords_.push_back(g);
      }
    }
    for (int a = 0; a < dims; ++a) {  // odometer step
      const auto ua = static_cast<std::size_t>(a);
      if (++q[ua] < box_.extent(a) + 2) break;
      q[ua] = 0;
    }
  }
}

GridShape LocalBlock::padded_shape() const {
  std::vector<Index> extents;
  for (int a = 0; a < box_.dims(); ++a) extents.push_back(box_.extent(a) + 2);
  return GridShape(std::move(extents));
}

void LocalBlock::set_obstacle_kind(CellKind obstacle) {
  const auto d = cell_kind_code(CellKind::DirichletObstacle), n = cell_kind_code(CellKind::NeumannObstacle);
  for (auto& c : codes_)
    if (c == d || c == n) c = cell_kind_code(obstacle);
}

}  // namespace hfgrid::distributed
