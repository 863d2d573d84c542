# The hfgrid command-line tool: parse options, one library call, print. Above every library. The
# commands of the optional components (docs/packaging.md) are compiled in where the component is
# built: emulate and sweep with HFGRID_WITH_SUNDIALS, cosim and --backend chip with
# HFGRID_WITH_COSIM, solve --mpi with HFGRID_WITH_MPI; elsewhere they say which option builds them.
set(_sources main.cpp cli_common.cpp cmd_solve.cpp cmd_map.cpp cmd_plan.cpp cmd_arm.cpp cmd_react.cpp)
set(_libs hfgrid::core hfgrid::planner hfgrid::arm hfgrid::react hfgrid::chip CLI11::CLI11 nlohmann_json::nlohmann_json)
if(HFGRID_WITH_SUNDIALS)
  list(APPEND _sources cmd_emulate.cpp cmd_sweep.cpp)
  list(APPEND _libs hfgrid::emulator hfgrid::sweep)
endif()
if(HFGRID_WITH_COSIM)
  list(APPEND _sources cli_chip.cpp cmd_plan_chip.cpp cmd_cosim.cpp)
  list(APPEND _libs hfgrid::chip_emulated)
endif()
if(HFGRID_WITH_MPI)
  list(APPEND _libs hfgrid::distributed)
endif()
add_executable(hfgrid_cli ${_sources})
set_target_properties(hfgrid_cli PROPERTIES OUTPUT_NAME hfgrid RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin
  INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
hfgrid_target_warnings(hfgrid_cli)
target_compile_definitions(hfgrid_cli PRIVATE HFGRID_VERSION="${PROJECT_VERSION}"
  HFGRID_HAVE_EMULATOR=$<BOOL:${HFGRID_WITH_SUNDIALS}> HFGRID_HAVE_COSIM=$<BOOL:${HFGRID_WITH_COSIM}>
  HFGRID_HAVE_MPI=$<BOOL:${HFGRID_WITH_MPI}>)
target_link_libraries(hfgrid_cli PRIVATE ${_libs})
install(TARGETS hfgrid_cli)
