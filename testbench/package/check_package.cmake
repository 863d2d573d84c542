# cmake -P check_package.cmake: the installed package as a user meets it (docs/packaging.md).
#   -DBUILD_DIR=   the configured and built hfgrid tree to install from
#   -DSOURCE_DIR=  hfgrid's source tree (for the consumer project)
#   -DWORK=        a scratch folder of this test's own (emptied first)
#   -DMAP= -DSCEN= the shipped street map and its scenarios
#   -DCXX=         the C++ compiler; -DCXX_FLAGS= flags the hfgrid build used that a consumer
#                  must share (the sanitizer runtimes)
#   -DPYTHON=      the interpreter the Python module was built for (empty: no module to check)
#   -DHWCAPS_V3=   ON when the build has the core's x86-64-v3 variant (host/core/CMakeLists.txt)
# Every step is an argument list (no shell); the first that fails stops the test with its output.
cmake_minimum_required(VERSION 3.25)
include(${CMAKE_CURRENT_LIST_DIR}/package_steps.cmake)
hfgrid_require_args(check_package.cmake package-check BUILD_DIR SOURCE_DIR WORK MAP SCEN CXX)
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
set(prefix ${WORK}/prefix)

step("cmake --install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
foreach(f lib/cmake/hfgrid/hfgridConfig.cmake lib/cmake/hfgrid/hfgridConfigVersion.cmake
          lib/cmake/hfgrid/hfgrid-planner-targets.cmake lib/pkgconfig/hfgrid.pc include/hfgrid/planner/plan_request.h
          bin/hfgrid)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "the install has no ${f}")
  endif()
endforeach()
# the core's x86-64-v3 build where the loader looks for it, under the baseline's file name
if(HWCAPS_V3 AND NOT EXISTS ${prefix}/lib/glibc-hwcaps/x86-64-v3/libhfgrid_core.so.0.1)
  message(FATAL_ERROR "the install has no lib/glibc-hwcaps/x86-64-v3/libhfgrid_core.so.0.1")
endif()

# The planner component must need only the planner's public dependencies: the packages of the
# other components and the planner's own private ones are made unfindable for the consumer.
set(flags "")
if(CXX_FLAGS)
  set(flags "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${CXX_FLAGS}")
endif()
set(consumer_args -S ${SOURCE_DIR}/testbench/package/consumer -DCMAKE_PREFIX_PATH=${prefix}
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=${CXX} ${flags}
  -DCMAKE_DISABLE_FIND_PACKAGE_SUNDIALS=ON -DCMAKE_DISABLE_FIND_PACKAGE_MPI=ON
  -DCMAKE_DISABLE_FIND_PACKAGE_PkgConfig=ON -DCMAKE_DISABLE_FIND_PACKAGE_HYPRE=ON
  -DCMAKE_DISABLE_FIND_PACKAGE_SuiteSparse=ON -DCMAKE_DISABLE_FIND_PACKAGE_PNG=ON
  -DCMAKE_DISABLE_FIND_PACKAGE_yaml-cpp=ON -DCMAKE_DISABLE_FIND_PACKAGE_OpenMP=ON)
step("configure the consumer" ${CMAKE_COMMAND} ${consumer_args} -B ${WORK}/consumer)
step("build the consumer" ${CMAKE_COMMAND} --build ${WORK}/consumer)
step("run the consumer" ${WORK}/consumer/plan_berlin ${MAP} ${SCEN} 40)
message(STATUS "${step_out}")

# A component that is not installed: the configure fails and says which ones are.
execute_process(COMMAND ${CMAKE_COMMAND} ${consumer_args} -B ${WORK}/consumer-bad -DHFGRID_COMPONENTS=warp_drive
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "component 'warp_drive' is not installed here")
  message(FATAL_ERROR "asking for a missing component: expected a failed configure naming it, got (${rc}):\n${out}\n${err}")
endif()
message(STATUS "a missing component is refused: ok")

# pkg-config: the same program with plain compiler flags.
find_program(PKG_CONFIG_EXE pkg-config REQUIRED)
set(ENV{PKG_CONFIG_PATH} ${prefix}/lib/pkgconfig)
step("pkg-config hfgrid" ${PKG_CONFIG_EXE} --cflags --libs hfgrid)
string(STRIP "${step_out}" pc_flags)
separate_arguments(pc_flags UNIX_COMMAND "${pc_flags}")
separate_arguments(extra UNIX_COMMAND "${CXX_FLAGS}")
step("compile with pkg-config's flags" ${CXX} -std=c++20 -O1 ${extra} ${SOURCE_DIR}/testbench/package/consumer/plan_berlin.cpp
  ${pc_flags} -o ${WORK}/plan_berlin_pc)
step("run the pkg-config build" ${WORK}/plan_berlin_pc ${MAP} ${SCEN} 10)
message(STATUS "${step_out}")

# The Python module from the prefix alone: PYTHONPATH names the install's package folder, and the
# module finds libhfgrid_*.so through its own RPATH (no LD_LIBRARY_PATH).
if(PYTHON)
  set(py_dir ${prefix}/lib/python3/dist-packages)
  if(NOT EXISTS ${py_dir}/hfgrid/__init__.pyi)
    message(FATAL_ERROR "the install has no Python package with its stubs in ${py_dir}/hfgrid")
  endif()
  unset(ENV{LD_LIBRARY_PATH})
  set(ENV{PYTHONPATH} ${py_dir})
  step("the installed Python module" ${PYTHON} ${SOURCE_DIR}/testbench/package/consumer/plan_berlin.py ${MAP} ${SCEN} 10)
  message(STATUS "${step_out}")
endif()
