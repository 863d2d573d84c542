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
option(HFGRID_BUILD_BENCHMARKS "Build the Google Benchmark cases" ON)
option(HFGRID_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HFGRID_TSAN "Build with ThreadSanitizer (and OpenMP off: libgomp is not instrumented)" OFF)
option(HFGRID_OPENMP "Parallelise the grid kernels with OpenMP" ON)
if(HFGRID_TSAN)
  set(HFGRID_OPENMP OFF)
endif()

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
install(TARGETS hfgrid_openmp EXPORT hfgridTargets)
find_package(PNG REQUIRED)
find_package(yaml-cpp 0.7 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SystemC REQUIRED IMPORTED_TARGET systemc)
find_package(SUNDIALS 6.4 REQUIRED)

# ---- components, bottom to top (docs/architecture.md) ----
add_subdirectory(host/core)
add_subdirectory(rtl)
add_subdirectory(emulator)
add_subdirectory(host/planner)
add_subdirectory(host/arm)
add_subdirectory(host/react)
add_subdirectory(host/chip)
add_subdirectory(host/sweep)
add_subdirectory(host/chip/emulated)
add_subdirectory(host/distributed)
add_subdirectory(host/app)

if(HFGRID_BUILD_TESTS)
  enable_testing()
endif()
if(HFGRID_BUILD_TESTS OR HFGRID_BUILD_BENCHMARKS)
  add_subdirectory(testbench)
endif()
