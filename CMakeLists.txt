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

include(HfgridWarnings)
include(GNUInstallDirs)

if(HFGRID_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# ---- dependencies (all Debian packages, see scripts/debian-packages.txt) ----
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SuiteSparse REQUIRED COMPONENTS CHOLMOD KLU)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(PNG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SystemC REQUIRED IMPORTED_TARGET systemc)
find_package(SUNDIALS 6.4 REQUIRED)

# ---- components, bottom to top (see ../shared/STYLE.md) ----
add_subdirectory(host/core)
add_subdirectory(distributed)
add_subdirectory(rtl)
add_subdirectory(emulator)
add_subdirectory(host)
add_subdirectory(host/sweep)
add_subdirectory(host/app)

if(HFGRID_BUILD_TESTS)
  enable_testing()
endif()
if(HFGRID_BUILD_TESTS OR HFGRID_BUILD_BENCHMARKS)
  add_subdirectory(testbench)
endif()
