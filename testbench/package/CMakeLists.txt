# The installable package and the optional components (docs/packaging.md), checked as a user
# meets them. Label `package`.

# cmake --install into a scratch prefix, then a project outside the tree that finds the planner
# component (with every other package made unfindable), builds and plans on the shipped Berlin map
# with its own independent checks; the same program built from `pkg-config hfgrid`.
set(_sanitize_flags "")
set(_python "")
if(HFGRID_SANITIZE)
  set(_sanitize_flags "-fsanitize=address,undefined")
elseif(HFGRID_WITH_PYTHON)
  # (a sanitized module needs ASan preloaded into the interpreter: the python.* tests do that)
  set(_python ${Python3_EXECUTABLE})
endif()
add_test(NAME package.install_and_consume
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/package-check -DMAP=${PROJECT_SOURCE_DIR}/data/maps/Berlin_1_256.map
          -DSCEN=${PROJECT_SOURCE_DIR}/data/maps/Berlin_1_256.map.scen -DCXX=${CMAKE_CXX_COMPILER}
          "-DCXX_FLAGS=${_sanitize_flags}" "-DPYTHON=${_python}" -DHWCAPS_V3=${HFGRID_HWCAPS_V3}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_package.cmake)
set_tests_properties(package.install_and_consume PROPERTIES LABELS package TIMEOUT 300)

# The build tree's RUNPATHs name folders only (cmake/HfgridTargets.cmake, hfgrid_runpath).
set(_runpath_files $<TARGET_FILE:hfgrid_cli> $<TARGET_FILE:hfgrid_cli_light> $<TARGET_FILE:hfgrid_core>
  $<TARGET_FILE:hfgrid_planner>)
if(TARGET hfgrid_cli_hw)
  list(APPEND _runpath_files $<TARGET_FILE:hfgrid_cli_hw>)
endif()
if(TARGET hfgrid_python)
  list(APPEND _runpath_files $<TARGET_FILE:hfgrid_python>)
endif()
add_test(NAME package.runpath_names_no_current_folder
  COMMAND ${CMAKE_COMMAND} -DOBJDUMP=${CMAKE_OBJDUMP} "-DFILES=${_runpath_files}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_runpath.cmake)
set_tests_properties(package.runpath_names_no_current_folder PROPERTIES LABELS package TIMEOUT 60)

# The planner-only configuration (every optional component off, their packages unfindable) in
# its own tree under this folder: it builds and its tests pass. Not run inside that tree itself.
option(HFGRID_CHECK_PLANNER_ONLY "Test the planner-only configuration (a second, smaller build tree)" ON)
if(HFGRID_CHECK_PLANNER_ONLY)
  cmake_host_system_information(RESULT _cores QUERY NUMBER_OF_PHYSICAL_CORES)
  add_test(NAME package.planner_only_configuration
    COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/planner-only
            -DJOBS=${_cores} -DBUILD_TYPE=${CMAKE_BUILD_TYPE} -DCXX=${CMAKE_CXX_COMPILER} -DSANITIZE=${HFGRID_SANITIZE}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_planner_only.cmake)
  set_tests_properties(package.planner_only_configuration PROPERTIES LABELS package TIMEOUT 1500 PROCESSORS 2)
endif()

# Configurations that cannot work are refused at configure time with the reason: the emulated chip
# without the emulator, an option value that is not AUTO|ON|OFF, a component asked for ON whose
# package is made unfindable.
add_test(NAME package.impossible_configurations_are_refused
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/refused-configs
          -DCXX=${CMAKE_CXX_COMPILER} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_refused_configs.cmake)
set_tests_properties(package.impossible_configurations_are_refused PROPERTIES LABELS package TIMEOUT 300)
