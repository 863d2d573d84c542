# The hfgrid command-line tool: parse options, one library call, print. Above every library.
add_executable(hfgrid_cli main.cpp cli_common.cpp cli_chip.cpp cmd_solve.cpp cmd_map.cpp cmd_emulate.cpp cmd_plan.cpp cmd_plan_chip.cpp
  cmd_arm.cpp cmd_react.cpp cmd_cosim.cpp cmd_sweep.cpp)
set_target_properties(hfgrid_cli PROPERTIES OUTPUT_NAME hfgrid RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
hfgrid_target_warnings(hfgrid_cli)
target_compile_definitions(hfgrid_cli PRIVATE HFGRID_VERSION="${PROJECT_VERSION}")
target_link_libraries(hfgrid_cli PRIVATE hfgrid::core hfgrid::planner hfgrid::arm hfgrid::react hfgrid::chip
  hfgrid::chip_emulated hfgrid::sweep hfgrid::distributed hfgrid::emulator CLI11::CLI11 nlohmann_json::nlohmann_json)
install(TARGETS hfgrid_cli)
