cmake_minimum_required(VERSION 3.25)
project(hfgrid VERSION 0.1.0 DESCRIPTION "Harmonic-function path planning on grids and its analog chip" LANGUAGES C CXX)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(HFGRID_BUILD_TESTS "Build the unit tests and testbenches" ON)
option(HFGRID_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HFGRID_TSAN "Build with ThreadSanitizer (and OpenMP off: libgomp is not instrumented)" OFF)
option(HFGRID_OPENMP "Parallelise the grid kernels with OpenMP" ON)
if(HFGRID_TSAN)
  set(HFGRID_OPENMP OFF)
endif()
# Shared libraries: a user's find_package(hfgrid COMPONENTS planner) then needs only the planner's
# public dependencies (Eigen, nlohmann-json: its headers use them); the private ones (CHOLMOD,
# libpng, yaml-cpp, SUNDIALS, hypre...) stay behind the libraries' own DT_NEEDED entries instead of
# leaking into every consumer's link line as static libraries' do. The Python module links the
# same libraries. docs/packaging.md.
option(HFGRID_SHARED_LIBS "Build hfgrid's libraries as shared libraries" ON)
include(HfgridWarnings)
include(HfgridTargets)
include(GNUInstallDirs)

if(HFGRID_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# HFGRID_FUZZ (clang only, `make fuzz`): the libFuzzer targets of testbench/fuzz, the code they
# link instrumented for coverage and sanitized (docs/fuzzing.md).
option(HFGRID_FUZZ "Build testbench/fuzz as libFuzzer targets (clang)" OFF)
if(HFGRID_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(HFGRID_TSAN)
  # ThreadSanitizer checks the threads hfgrid starts itself (the sweep's worker pool and CSV sink,
  # the MPI-free thread code); docs/fuzzing.md "ThreadSanitizer" says what is covered.
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

# hfgrid::core a second time for x86-64-v3 CPUs, which the loader picks by itself
# (host/core/CMakeLists.txt): on by default for GCC builds of shared libraries on x86-64 Linux
# without a sanitizer (an instrumented variant would only double the build). GCC only: the variant
# is made by `#pragma GCC target`, which Clang does not implement.
set(_hwcaps_v3_default OFF)
if(CMAKE_SYSTEM_NAME STREQUAL "Linux" AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64)$" AND HFGRID_SHARED_LIBS
   AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND NOT HFGRID_SANITIZE AND NOT HFGRID_TSAN AND NOT HFGRID_FUZZ)
  set(_hwcaps_v3_default ON)
endif()
option(HFGRID_HWCAPS_V3 "Also build hfgrid::core for x86-64-v3 CPUs (AVX2, FMA), loaded by glibc-hwcaps"
  ${_hwcaps_v3_default})
if(HFGRID_HWCAPS_V3 AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  message(FATAL_ERROR "HFGRID_HWCAPS_V3: needs GCC (the variant is made by #pragma GCC target); "
                      "this is ${CMAKE_CXX_COMPILER_ID}")
endif()

# ---- dependencies (all Debian packages, see scripts/debian-packages.txt) ----
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SuiteSparse REQUIRED COMPONENTS CHOLMOD KLU)
# hfgrid::openmp: OpenMP for the grid kernels, or with HFGRID_OPENMP=OFF an empty stand-in under
# which their `#pragma omp` loops compile as plain loops (OpenMP 5.2 §3.2: without OpenMP the
# pragmas are ignored).
add_library(hfgrid_openmp INTERFACE)
add_library(hfgrid::openmp ALIAS hfgrid_openmp)
if(HFGRID_OPENMP)
  find_package(OpenMP REQUIRED COMPONENTS CXX)
  target_link_libraries(hfgrid_openmp INTERFACE OpenMP::OpenMP_CXX)
else()
  target_compile_options(hfgrid_openmp INTERFACE -Wno-unknown-pragmas)
endif()
find_package(PNG REQUIRED)
find_package(yaml-cpp 0.7 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)

# ---- optional components (docs/packaging.md): AUTO builds a component where its packages are
# installed, ON requires them (configure fails naming the package), OFF leaves it out. `make run`
# and `make test` pass ON for all of them, so a missing package there is an error, not a smaller build.
include(HfgridComponents)
hfgrid_component_option(HFGRID_WITH_SYSTEMC "the chip's digital part in SystemC (rtl, its testbenches)")
hfgrid_component_option(HFGRID_WITH_SUNDIALS "the analog array emulator (SUNDIALS CVODE + KLU) and its sweeps")
hfgrid_component_option(HFGRID_WITH_COSIM
  "the emulated chip: the co-simulation, plan/react --backend chip, co-simulated sweeps (needs SystemC and SUNDIALS)")
hfgrid_component_option(HFGRID_WITH_MPI "distributed solves with hypre over MPI (solve --mpi)")
hfgrid_component_option(HFGRID_WITH_PYTHON
  "the Python module hfgrid (pybind11, NumPy arrays; docs/python.md)")
hfgrid_component_option(HFGRID_BUILD_BENCHMARKS "the Google Benchmark cases (make bench; needs hypre for the peer)")

if(NOT HFGRID_WITH_SYSTEMC STREQUAL "OFF")
  find_package(PkgConfig QUIET)
  if(PkgConfig_FOUND)
    pkg_check_modules(SystemC QUIET IMPORTED_TARGET systemc>=2.3.4)
  endif()
  hfgrid_component_resolve(HFGRID_WITH_SYSTEMC SystemC_FOUND "SystemC 2.3.4 (libsystemc-dev, pkg-config systemc)")
endif()
if(NOT HFGRID_WITH_SUNDIALS STREQUAL "OFF")
  find_package(SUNDIALS 6.4 QUIET)
  hfgrid_component_resolve(HFGRID_WITH_SUNDIALS SUNDIALS_FOUND "SUNDIALS 6.4 (libsundials-dev)")
endif()
if(NOT HFGRID_WITH_COSIM STREQUAL "OFF")
  # The emulated chip is the rtl and the emulator in one simulation: it needs both components.
  set(_cosim_ok FALSE)
  if(HFGRID_WITH_SYSTEMC AND HFGRID_WITH_SUNDIALS)
    set(_cosim_ok TRUE)
  endif()
  hfgrid_component_resolve(HFGRID_WITH_COSIM _cosim_ok
    "HFGRID_WITH_SYSTEMC and HFGRID_WITH_SUNDIALS (the emulated chip is the rtl and the analog emulator in one SystemC simulation)"
    "Switch both on (their packages installed)")
endif()
if(NOT HFGRID_WITH_MPI STREQUAL "OFF")
  find_package(MPI QUIET COMPONENTS C CXX)
  find_package(HYPRE QUIET)
  set(_mpi_ok FALSE)
  if(MPI_FOUND AND HYPRE_FOUND)
    set(_mpi_ok TRUE)
  endif()
  hfgrid_component_resolve(HFGRID_WITH_MPI _mpi_ok "MPI (libopenmpi-dev) and hypre (libhypre-dev)")
endif()
if(NOT HFGRID_WITH_PYTHON STREQUAL "OFF")
  # Debian's interpreter, where python3-numpy and python3-pytest install: a pyenv or virtualenv
  # python3 earlier on PATH often has neither. -DPython3_EXECUTABLE=... chooses another one.
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python interpreter the module is built for")
  endif()
  find_package(Python3 3.9 QUIET COMPONENTS Interpreter Development.Module NumPy)
  # found after Python3, pybind11 builds for that interpreter (pybind11's FindPython mode)
  find_package(pybind11 2.6 CONFIG QUIET)
  set(_python_ok FALSE)
  if(Python3_Interpreter_FOUND AND Python3_Development.Module_FOUND AND Python3_NumPy_FOUND AND pybind11_FOUND)
    set(_python_ok TRUE)
  endif()
  hfgrid_component_resolve(HFGRID_WITH_PYTHON _python_ok
    "pybind11 (pybind11-dev), the Python 3 headers (python3-dev) and NumPy (python3-numpy) of ${Python3_EXECUTABLE}")
endif()
if(NOT HFGRID_BUILD_BENCHMARKS STREQUAL "OFF")
  find_package(benchmark QUIET)
  find_package(HYPRE QUIET)
  set(_bench_ok FALSE)
  if(benchmark_FOUND AND HYPRE_FOUND)
    set(_bench_ok TRUE)
  endif()
  hfgrid_component_resolve(HFGRID_BUILD_BENCHMARKS _bench_ok "Google Benchmark (libbenchmark-dev) and hypre (libhypre-dev)")
endif()

# ---- components, bottom to top (docs/architecture.md) ----
add_subdirectory(host/core)
add_subdirectory(rtl)  # the register map (hfgrid::rtl_interface) always; the SystemC chip with HFGRID_WITH_SYSTEMC
if(HFGRID_WITH_SUNDIALS)
  add_subdirectory(emulator)  # hfgrid::emulator; hfgrid::cosim with HFGRID_WITH_COSIM
endif()
add_subdirectory(host/planner)
add_subdirectory(host/arm)
add_subdirectory(host/react)
add_subdirectory(host/chip)
if(HFGRID_WITH_SUNDIALS)
  add_subdirectory(host/sweep)
endif()
if(HFGRID_WITH_COSIM)
  add_subdirectory(host/chip/emulated)
endif()
if(HFGRID_WITH_MPI)
  add_subdirectory(host/distributed)
endif()
add_subdirectory(host/app)

if(HFGRID_BUILD_TESTS)
  enable_testing()
endif()
if(HFGRID_WITH_PYTHON)
  add_subdirectory(python)  # binds the library calls of host/app; after enable_testing for its pytest runs
endif()
if(HFGRID_BUILD_TESTS OR HFGRID_BUILD_BENCHMARKS)
  add_subdirectory(testbench)
endif()
include(HfgridPackage)
hfgrid_component_summary()
