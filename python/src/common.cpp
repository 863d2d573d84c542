// The shared pieces of the bindings (common.h).
#include "common.h"

#include <algorithm>

#include "hfgrid/core/cell_kind.h"
#include "hfgrid/core/error.h"
#include "hfgrid/planner/plan_request.h"

namespace hfgrid::python {

std::vector<py::ssize_t> numpy_shape(const GridShape& shape) {
  std::vector<py::ssize_t> out(shape.extents().rbegin(), shape.extents().rend());
  return out;
}

py::array_t<std::uint8_t> cells_array(Grid&& grid) {
  const auto shape = numpy_shape(grid.shape());
  // CellKind is a uint8_t enum: its vector is the codes' bytes.
  auto* held = new std::vector<CellKind>(std::move(grid.cells()));
  py::capsule owner(held, [](void* p) { delete static_cast<std::vector<CellKind>*>(p); });
  return py::array_t<std::uint8_t>(shape, reinterpret_cast<const std::uint8_t*>(held->data()), owner);
}

Grid grid_from_array(const py::array& cells, const std::vector<int>& periodic, const std::string& what) {
  const py::dtype dt = cells.dtype();
  if (dt.itemsize() != 1 || (dt.kind() != 'i' && dt.kind() != 'u'))
    throw InputError(what + ": cell-kind codes must be an int8 or uint8 array (docs/maps.md), got dtype " +
                     py::repr(dt).cast<std::string>());
  if (cells.ndim() < 1 || cells.ndim() > kMaxDims)
    throw InputError(what + ": needs 1 to " + std::to_string(kMaxDims) + " axes, got " +
                     std::to_string(cells.ndim()));
  // A C-contiguous array is read in place; another layout is made contiguous once.
  const auto c = py::array::ensure(cells, py::array::c_style);
  if (!c) throw py::error_already_set();
  std::vector<Index> extents;
  for (py::ssize_t a = c.ndim(); a-- > 0;) extents.push_back(static_cast<Index>(c.shape(a)));
  Grid g{GridShape(extents)};
  const auto* bytes = static_cast<const std::uint8_t*>(c.data());
  for (Index i = 0; i < g.size(); ++i) {
    const auto kind = cell_kind_from_code(bytes[i]);
    if (!kind) {
      const int code = dt.kind() == 'i' ? static_cast<int>(static_cast<std::int8_t>(bytes[i])) : bytes[i];
      throw InputError(what + ": cell " + std::to_string(i) + " (" + format_coord(g.shape().coord(i)) +
                       ") has code " + std::to_string(code) + ", not a cell kind 0..4 (docs/maps.md)");
    }
    g[i] = *kind;
  }
  apply_periodic(g, periodic, what);
  return g;
}

namespace {

bool is_integer(const py::handle& h) {
  return !py::isinstance<py::bool_>(h) && (py::isinstance<py::int_>(h) || py::hasattr(h, "__index__"));
}

Coord one_coord(const py::handle& obj, const std::string& what) {
  if (!py::isinstance<py::sequence>(obj) && !py::isinstance<py::array>(obj))
    throw InputError(what + ": a coordinate is a sequence of integers (x, y[, z...])");
  Coord c;
  for (const py::handle item : obj) {
    if (!is_integer(item))
      throw InputError(what + ": coordinates are integers (cells), got " +
                       py::repr(item).cast<std::string>());
    c.push_back(item.attr("__index__")().cast<Index>());
  }
  if (c.empty()) throw InputError(what + ": an empty coordinate");
  return c;
}

}  // namespace

std::vector<Coord> coords_arg(const py::handle& obj, const std::string& what) {
  if (py::isinstance<py::str>(obj) || (!py::isinstance<py::sequence>(obj) && !py::isinstance<py::array>(obj)))
    throw InputError(what + ": a coordinate (x, y[, ...]) or a sequence of them");
  const py::sequence seq = py::isinstance<py::array>(obj) ? py::sequence(obj.attr("tolist")())
                                                          : py::reinterpret_borrow<py::sequence>(obj);
  if (seq.size() == 0) throw InputError(what + ": no coordinate given");
  if (is_integer(seq[0])) return {one_coord(seq, what)};
  std::vector<Coord> out;
  for (const py::handle item : seq) out.push_back(one_coord(item, what));
  return out;
}

Coord coord_arg(const py::handle& obj, const std::string& what) {
  if (py::isinstance<py::array>(obj)) return one_coord(py::sequence(obj.attr("tolist")()), what);
  return one_coord(obj, what);
}

void warn_all(const std::vector<std::string>& warnings) {
  for (const auto& w : warnings)
    if (PyErr_WarnEx(PyExc_UserWarning, w.c_str(), 1) != 0) throw py::error_already_set();
}

py::array_t<double> path_array(std::vector<double>&& points, int dims) {
  const auto n = dims == 0 ? py::ssize_t{0} : static_cast<py::ssize_t>(points.size()) / dims;
  return owning_array(std::move(points), {n, static_cast<py::ssize_t>(std::max(dims, 1))});
}

PyPlanResult to_python(PlanResult&& r, const MapMetadata& meta, const Grid& grid, Index scale) {
  PyPlanResult out;
  out.reachable = r.reachable;
  out.reached = r.reached;
  out.reason = std::move(r.reason);
  out.escapes = r.escapes;
  out.steps = r.path.steps;
  out.length_cells = r.path.length_cells;
  out.query_s = r.query_s;
  out.path_world = py::none();
  if (meta.metric && grid.dims() == 2) {
    const auto world = path_world(r.path, meta, grid.shape().extent(1), scale);
    std::vector<double> flat;
    flat.reserve(world.size() * 2);
    for (const auto& p : world) flat.insert(flat.end(), p.begin(), p.end());
    out.path_world = path_array(std::move(flat), 2);
  }
  out.path = path_array(std::move(r.path.points), r.path.dims);
  return out;
}

}  // namespace hfgrid::python
