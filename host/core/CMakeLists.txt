# hfgrid::cell_codes — the cell-kind encoding, header-only, shared with rtl/ (one table).
add_library(hfgrid_cell_codes INTERFACE)
add_library(hfgrid::cell_codes ALIAS hfgrid_cell_codes)
target_include_directories(hfgrid_cell_codes INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)

# hfgrid::core — grid model, maps, field I/O, digital solvers. Depends on nothing else of ours.
add_library(hfgrid_core)
add_library(hfgrid::core ALIAS hfgrid_core)
set_target_properties(hfgrid_core PROPERTIES EXPORT_NAME core OUTPUT_NAME hfgrid_core)
hfgrid_target_warnings(hfgrid_core)

# grid model and Laplace system
target_sources(hfgrid_core PRIVATE
  src/error.cpp
  src/grid.cpp
  src/laplace_system.cpp
  src/field.cpp)

# digital solvers
target_sources(hfgrid_core PRIVATE
  src/solver.cpp
  src/cholmod_solver.cpp
  src/relaxation_solver.cpp)

# multigrid
target_sources(hfgrid_core PRIVATE
  src/grid_lines.cpp
  src/multigrid_solver.cpp)

# map formats and field I/O
target_sources(hfgrid_core PRIVATE
  src/io_util.cpp
  src/movingai_map.cpp
  src/ros_map.cpp
  src/map_io.cpp
  src/npy.cpp
  src/image.cpp
  src/png_image.cpp
  src/colormap.cpp
  src/picture.cpp
  src/map_generator.cpp)

target_include_directories(hfgrid_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(hfgrid_core
  PUBLIC hfgrid::cell_codes Eigen3::Eigen
  PRIVATE SuiteSparse::CHOLMOD OpenMP::OpenMP_CXX PNG::PNG)

install(TARGETS hfgrid_cell_codes hfgrid_core EXPORT hfgridTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
