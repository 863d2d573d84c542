# hfgrid::sweep — settling-time and resolution sweeps of the emulated analog array (issue 9):
# config expansion, one measured run, the resumable CSV, the parallel driver, gnuplot plots.
# Its own target because hfgrid::host does not link the emulator.
add_library(hfgrid_sweep)
add_library(hfgrid::sweep ALIAS hfgrid_sweep)
set_target_properties(hfgrid_sweep PROPERTIES EXPORT_NAME sweep OUTPUT_NAME hfgrid_sweep)
hfgrid_target_warnings(hfgrid_sweep)
target_sources(hfgrid_sweep PRIVATE
  src/sweep_config.cpp
  src/sweep_run.cpp
  src/sweep_csv.cpp
  src/sweep_driver.cpp
  src/sweep_plots.cpp
  src/plot_spec.cpp)
target_include_directories(hfgrid_sweep PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(hfgrid_sweep
  PUBLIC hfgrid::core hfgrid::emulator
  PRIVATE nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
install(TARGETS hfgrid_sweep EXPORT hfgridTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
