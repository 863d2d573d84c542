# hfgrid::cell_codes — the cell-kind encoding, header-only, shared with rtl/ (one table).
add_library(hfgrid_cell_codes INTERFACE)
add_library(hfgrid::cell_codes ALIAS hfgrid_cell_codes)
set_target_properties(hfgrid_cell_codes PROPERTIES EXPORT_NAME cell_codes)
target_include_directories(hfgrid_cell_codes INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
hfgrid_install_component(cell_codes hfgrid_cell_codes)

# hfgrid::core — grid model and grid algorithms, maps, field I/O, pictures, digital solvers.
# Depends on nothing else of ours.
set(_core_sources
    # grid model, grid algorithms and the Laplace system
    src/error.cpp
    src/grid.cpp
    src/grid_algorithms.cpp
    src/laplace_system.cpp
    src/field.cpp
    # digital solvers
    src/solver.cpp
    src/cholmod_solver.cpp
    src/suitesparse_library.cpp
    src/relaxation_solver.cpp
    # multigrid (the outer solve; the hierarchy and the cycle in src/multigrid/, the parts shared
    # with the emulator's W-cycle in multigrid_parts.h)
    src/grid_lines.cpp
    src/parallel_for.cpp
    src/multigrid_parts.cpp
    src/multigrid/fine_level.cpp
    src/multigrid/hierarchy.cpp
    src/multigrid/cycle.cpp
    src/multigrid_solver.cpp
    # map formats, field I/O and pictures
    src/input_limits.cpp
    src/io_util.cpp
    src/json_input.cpp
    src/process.cpp
    src/progress.cpp
    src/csv.cpp
    src/movingai_map.cpp
    src/ros_map.cpp
    src/occupancy_grid.cpp
    src/map_io.cpp
    src/npy.cpp
    src/image.cpp
    src/png_image.cpp
    src/colormap.cpp
    src/picture.cpp
    src/map_generator.cpp)
set(_core_public hfgrid::cell_codes Eigen3::Eigen nlohmann_json::nlohmann_json)
set(_core_private SuiteSparse::headers ${CMAKE_DL_LIBS} hfgrid::openmp PNG::PNG yaml-cpp)
# CHOLMOD, CAMD and OpenBLAS are loaded on first use, by these names (hfgrid/core/suitesparse_library.h)
set(_core_defs HFGRID_CHOLMOD_SONAME="${SuiteSparse_CHOLMOD_SONAME}" HFGRID_CAMD_SONAME="${SuiteSparse_CAMD_SONAME}"
  HFGRID_OPENBLAS_SONAME="${SuiteSparse_OpenBLAS_SONAME}")
hfgrid_add_library(core SOURCES ${_core_sources} PUBLIC ${_core_public} PRIVATE ${_core_private})
target_compile_definitions(hfgrid_core PRIVATE ${_core_defs})

# The same library built for x86-64-v3 CPUs (AVX2, FMA, BMI2: level 3 of the x86-64 psABI), in
# lib/glibc-hwcaps/x86-64-v3/ beside the baseline one. The dynamic loader loads it instead of
# lib/libhfgrid_core.so on a CPU that supports the level (glibc 2.33 and later, ld.so(8),
# "glibc-hwcaps"), so every program and library linked to hfgrid::core gets the wider kernels
# without a dispatch of its own; GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX2 makes it load the baseline.
# Eigen stays baseline code in it, for the ABI: src/isa_v3_prelude.h, included first.
if(HFGRID_HWCAPS_V3)
  hfgrid_add_library_variant(core v3 FOLDER glibc-hwcaps/x86-64-v3
    OPTIONS -include ${CMAKE_CURRENT_SOURCE_DIR}/src/isa_v3_prelude.h)
endif()
