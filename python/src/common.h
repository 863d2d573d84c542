// Shared pieces of the Python bindings (docs/python.md): NumPy arrays to and from hfgrid's grids,
// coordinate arguments, warnings, the Python Map (a grid and its metadata) and a plan's result.
//
// Axis order: an hfgrid grid stores x fastest (grid.h), so its NumPy array has the reversed
// extents, (H, W) in 2-D and (Z, Y, X) in 3-D: C order, the layout of the project's .npy files.
// Arrays built from a result own the moved std::vector through a capsule (no copy).
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "hfgrid/core/grid.h"
#include "hfgrid/core/map_io.h"
#include "hfgrid/planner/planner.h"

namespace hfgrid::python {

namespace py = pybind11;

/// A map in Python: its cells and what its file said (resolution and origin of a ROS map).
struct PyMap {
  Grid grid;
  MapMetadata meta;
};

/// A path query's answer as Python sees it (PlanResult with its path as NumPy arrays).
struct PyPlanResult {
  bool reachable = false;
  bool reached = false;
  std::string reason;
  Index escapes = 0;
  Index steps = 0;
  double length_cells = 0.0;
  double query_s = 0.0;
  py::object path;        ///< (n, dims) float64, cell coordinates
  py::object path_world;  ///< (n, 2) float64 metres on a metric 2-D map, else None
};

/// The NumPy shape of a grid: its extents reversed.
std::vector<py::ssize_t> numpy_shape(const GridShape& shape);

/// A NumPy array that owns `values` (moved into a capsule), of the given shape.
template <class T>
py::array_t<T> owning_array(std::vector<T>&& values, std::vector<py::ssize_t> shape) {
  auto* held = new std::vector<T>(std::move(values));
  py::capsule owner(held, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>(std::move(shape), held->data(), owner);
}

/// The cell codes of a grid as a uint8 array (the grid's vector moved, no copy).
py::array_t<std::uint8_t> cells_array(Grid&& grid);
/// A grid from an int8 or uint8 array of cell-kind codes (docs/maps.md): one copy into the grid,
/// none before it when the array is C-contiguous. InputError for another dtype or an invalid code
/// (naming its index and coordinate).
Grid grid_from_array(const py::array& cells, const std::vector<int>& periodic, const std::string& what);

/// One coordinate (a sequence of ints) or several (a sequence of them, or an (n, dims) integer
/// array). `what` names the argument in errors.
std::vector<Coord> coords_arg(const py::handle& obj, const std::string& what);
/// Exactly one coordinate.
Coord coord_arg(const py::handle& obj, const std::string& what);

/// Issues each message as a Python UserWarning (the CLI prints them as "warning: ...").
void warn_all(const std::vector<std::string>& warnings);

/// The streamline's points as an (n, dims) array.
py::array_t<double> path_array(std::vector<double>&& points, int dims);
/// PlanResult -> PyPlanResult; `meta` adds the metric path when it has a frame and the map is 2-D
/// (`height_cells` rows, `scale` as path_world's).
PyPlanResult to_python(PlanResult&& r, const MapMetadata& meta, const Grid& grid, Index scale = 1);

/// Where the GIL-free part of a binding runs: the arguments are converted, then `f` runs without
/// the GIL (other Python threads proceed), and its value is converted back with the GIL held.
template <class F>
auto without_gil(F&& f) {
  py::gil_scoped_release release;
  return f();
}

void bind_maps(py::module_& m);
void bind_solve(py::module_& m);
void bind_planner(py::module_& m);
void bind_arm(py::module_& m);
#if HFGRID_HAVE_EMULATOR
void bind_emulator(py::module_& m);
void bind_sweep(py::module_& m);
#endif
#if HFGRID_HAVE_COSIM
void bind_chip(py::module_& m);
#endif

}  // namespace hfgrid::python
