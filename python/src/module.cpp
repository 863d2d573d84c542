// The Python module hfgrid (docs/python.md): the library calls the CLI makes (host/app), with
// NumPy arrays for grids, fields and paths. The package hfgrid/ re-exports this extension.
//
// Errors: hfgrid::InputError (bad input) becomes hfgrid.InputError, a ValueError; hfgrid::Error
// and any other C++ exception become hfgrid.ComputationError, a RuntimeError. pybind11's own
// exceptions (argument types, Python errors passing through) keep their Python types.
#include <new>

#include "common.h"
#include "hfgrid/core/cell_kind.h"
#include "hfgrid/core/error.h"

namespace {

// Owned references, kept for the life of the process: the module holds the types too, and a
// static py::object would be released after the interpreter is gone.
PyObject* g_input_error = nullptr;
PyObject* g_computation_error = nullptr;

}  // namespace

PYBIND11_MODULE(_hfgrid, m) {
  namespace py = pybind11;
  using namespace hfgrid::python;
  m.doc() = "Harmonic-function path planning on grids (Connolly & Grupen 1993) and its emulated analog chip";

  g_input_error = py::exception<hfgrid::InputError>(m, "InputError", PyExc_ValueError).release().ptr();
  g_computation_error =
      py::exception<hfgrid::Error>(m, "ComputationError", PyExc_RuntimeError).release().ptr();
  m.attr("InputError").attr("__doc__") =
      "Bad input: a file, argument, coordinate or option hfgrid cannot use (hfgrid::InputError).";
  m.attr("ComputationError").attr("__doc__") =
      "A computation that failed (hfgrid::Error, or another C++ exception).";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const hfgrid::InputError& e) {
      PyErr_SetString(g_input_error, e.what());
    } catch (const py::builtin_exception&) {
      throw;
    } catch (const py::error_already_set&) {
      throw;
    } catch (const std::bad_alloc&) {
      throw;
    } catch (const std::exception& e) {
      PyErr_SetString(g_computation_error, e.what());
    }
  });

  m.attr("__version__") = HFGRID_VERSION;
  m.attr("has_emulator") = static_cast<bool>(HFGRID_HAVE_EMULATOR);
  m.attr("has_sweep") = static_cast<bool>(HFGRID_HAVE_EMULATOR);
  m.attr("has_chip") = static_cast<bool>(HFGRID_HAVE_COSIM);
  // The cell-kind codes (cell_kind.h, docs/maps.md "Cell-kind codes").
  m.attr("FREE") = hfgrid::cell_kind_code(hfgrid::CellKind::Free);
  m.attr("DIRICHLET_OBSTACLE") = hfgrid::cell_kind_code(hfgrid::CellKind::DirichletObstacle);
  m.attr("NEUMANN_OBSTACLE") = hfgrid::cell_kind_code(hfgrid::CellKind::NeumannObstacle);
  m.attr("GOAL") = hfgrid::cell_kind_code(hfgrid::CellKind::Goal);
  m.attr("SOURCE") = hfgrid::cell_kind_code(hfgrid::CellKind::Source);

  bind_maps(m);
  bind_solve(m);
  bind_planner(m);
  bind_arm(m);
#if HFGRID_HAVE_EMULATOR
  bind_emulator(m);
  bind_sweep(m);
#endif
#if HFGRID_HAVE_COSIM
  bind_chip(m);
#endif
}
