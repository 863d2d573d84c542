# The hfgrid command-line tool: parse options, one library call, print. Above every library. The
# commands of the optional components (docs/packaging.md) are compiled in where the component is
# built: emulate and sweep with HFGRID_WITH_SUNDIALS, cosim and --backend chip with
# HFGRID_WITH_COSIM, solve --mpi with HFGRID_WITH_MPI; elsewhere they say which option builds them.
#
# Those commands' libraries are heavy to load, so they live in a module, hfgrid_cli_hw, that
# main.cpp loads only for a command line that asks for them; the light module hfgrid_cli_light
# holds the same command-line code (cli_main.cpp and the light commands) compiled without them.
set(_light_sources cli_main.cpp cli_common.cpp cmd_solve.cpp cmd_map.cpp cmd_plan.cpp cmd_arm.cpp cmd_react.cpp)
set(_light_libs hfgrid::core hfgrid::planner hfgrid::arm hfgrid::react hfgrid::chip CLI11::CLI11
  nlohmann_json::nlohmann_json)
set(_sources ${_light_sources})
set(_libs ${_light_libs})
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

# The executable links no hfgrid library (main.cpp): it loads the light module, or the module of
# every component, after it has set up the process.
set(_have_all OFF)
if(HFGRID_WITH_SUNDIALS OR HFGRID_WITH_COSIM OR HFGRID_WITH_MPI)
  set(_have_all ON)
endif()
add_library(hfgrid_cli_light MODULE cli_module.cpp ${_light_sources})
set_target_properties(hfgrid_cli_light PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib
  INSTALL_RPATH "$ORIGIN" CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
hfgrid_runpath(hfgrid_cli_light)
hfgrid_target_warnings(hfgrid_cli_light)
target_compile_definitions(hfgrid_cli_light PRIVATE HFGRID_VERSION="${PROJECT_VERSION}"
  HFGRID_HAVE_EMULATOR=0 HFGRID_HAVE_COSIM=0 HFGRID_HAVE_MPI=0 $<$<BOOL:${_have_all}>:HFGRID_CLI_LIGHT>)
target_link_libraries(hfgrid_cli_light PRIVATE ${_light_libs})
install(TARGETS hfgrid_cli_light LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})

# RUNPATH: the install's library folder, and the build tree's lib/ where that is another one (a
# multiarch libdir); main.cpp also finds the modules by path.
set(_cli_rpath "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
if(NOT CMAKE_INSTALL_LIBDIR STREQUAL "lib")
  list(APPEND _cli_rpath "$ORIGIN/../lib")
endif()
add_executable(hfgrid_cli main.cpp large_pages.cpp)
set_target_properties(hfgrid_cli PROPERTIES OUTPUT_NAME hfgrid RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin
  INSTALL_RPATH "${_cli_rpath}")
hfgrid_runpath(hfgrid_cli)
hfgrid_target_warnings(hfgrid_cli)
target_compile_definitions(hfgrid_cli PRIVATE HFGRID_CLI_MODULE_LIGHT="$<TARGET_FILE_NAME:hfgrid_cli_light>"
  HFGRID_CLI_MODULE_LIBDIR="${CMAKE_INSTALL_LIBDIR}")
target_link_libraries(hfgrid_cli PRIVATE ${CMAKE_DL_LIBS})
add_dependencies(hfgrid_cli hfgrid_cli_light)
install(TARGETS hfgrid_cli)

if(_have_all)
  add_library(hfgrid_cli_hw MODULE cli_module.cpp ${_sources})
  set_target_properties(hfgrid_cli_hw PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib
    INSTALL_RPATH "$ORIGIN" CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  hfgrid_runpath(hfgrid_cli_hw)
  hfgrid_target_warnings(hfgrid_cli_hw)
  target_compile_definitions(hfgrid_cli_hw PRIVATE HFGRID_VERSION="${PROJECT_VERSION}"
    HFGRID_HAVE_EMULATOR=$<BOOL:${HFGRID_WITH_SUNDIALS}> HFGRID_HAVE_COSIM=$<BOOL:${HFGRID_WITH_COSIM}>
    HFGRID_HAVE_MPI=$<BOOL:${HFGRID_WITH_MPI}>)
  target_link_libraries(hfgrid_cli_hw PRIVATE ${_libs})
  target_compile_definitions(hfgrid_cli PRIVATE HFGRID_CLI_MODULE_ALL="$<TARGET_FILE_NAME:hfgrid_cli_hw>")
  add_dependencies(hfgrid_cli hfgrid_cli_hw)
  install(TARGETS hfgrid_cli_hw LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endif()
