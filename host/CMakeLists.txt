# hfgrid::host — the planner: wide-exponent harmonic fields, streamlines, path queries.
add_library(hfgrid_host)
add_library(hfgrid::host ALIAS hfgrid_host)
set_target_properties(hfgrid_host PROPERTIES EXPORT_NAME host OUTPUT_NAME hfgrid_host)
hfgrid_target_warnings(hfgrid_host)

target_sources(hfgrid_host PRIVATE
  src/wide_cholesky.cpp
  src/wide_field.cpp
  src/planning_field.cpp
  src/streamline.cpp
  src/planner.cpp
  src/scenario_runner.cpp)

target_include_directories(hfgrid_host PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(hfgrid_host
  PUBLIC hfgrid::core
  PRIVATE SuiteSparse::CHOLMOD SuiteSparse::CAMD)

install(TARGETS hfgrid_host EXPORT hfgridTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# C-spaces and arms (issue 4)
target_sources(hfgrid_host PRIVATE
  src/arm_model.cpp
  src/arm_workspace.cpp
  src/arm_cspace.cpp
  src/arm_plan.cpp
  src/arm_render.cpp)
target_link_libraries(hfgrid_host PRIVATE OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json)

# reactive planning (issue 8)
target_sources(hfgrid_host PRIVATE
  src/react_admittance.cpp
  src/react_sim.cpp
  src/react_render.cpp
  src/react_scenarios.cpp
  src/react_chip.cpp)

# the chip driver (issue 7): talks to the chip through rtl::BusInterface only
target_sources(hfgrid_host PRIVATE src/chip_driver.cpp src/chip_settle.cpp src/chip_map.cpp src/chip_field_source.cpp
  src/chip_scenarios.cpp)
target_link_libraries(hfgrid_host PUBLIC hfgrid::rtl_interface PRIVATE Eigen3::Eigen)
