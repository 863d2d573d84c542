# cmake -P check_refused_configs.cmake: each impossible configuration fails its configure and says
# why (docs/packaging.md, "Components and their packages").
#   -DSOURCE_DIR= hfgrid's source tree   -DWORK= a scratch folder named refused-configs   -DCXX=
cmake_minimum_required(VERSION 3.25)
include(${CMAKE_CURRENT_LIST_DIR}/package_steps.cmake)
hfgrid_require_args(check_refused_configs.cmake refused-configs SOURCE_DIR WORK CXX)

# refused(<expected message regex> <cache options>...): the configure fails with that message.
function(refused expect)
  file(REMOVE_RECURSE ${WORK})
  execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${WORK} -DCMAKE_CXX_COMPILER=${CXX}
                          -DHFGRID_BUILD_TESTS=OFF -DHFGRID_BUILD_BENCHMARKS=OFF ${ARGN}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  string(REGEX REPLACE "[ \t\r\n]+" " " flat "${err}")
  if(rc EQUAL 0 OR NOT flat MATCHES "${expect}")
    message(FATAL_ERROR "${ARGN}: expected a failed configure matching '${expect}', got (${rc}):\n${out}\n${err}")
  endif()
  message(STATUS "refused as expected: ${ARGN}")
endfunction()

refused("HFGRID_WITH_COSIM=ON needs HFGRID_WITH_SYSTEMC and HFGRID_WITH_SUNDIALS .*Switch both on"
        -DHFGRID_WITH_SUNDIALS=OFF -DHFGRID_WITH_COSIM=ON)
refused("HFGRID_WITH_SYSTEMC='maybe': must be AUTO, ON or OFF" -DHFGRID_WITH_SYSTEMC=maybe)
refused("HFGRID_WITH_SUNDIALS=ON needs SUNDIALS 6.4 \\(libsundials-dev\\)" -DHFGRID_WITH_SUNDIALS=ON
        -DCMAKE_DISABLE_FIND_PACKAGE_SUNDIALS=ON)
refused("HFGRID_WITH_MPI=ON needs MPI" -DHFGRID_WITH_MPI=ON -DCMAKE_DISABLE_FIND_PACKAGE_MPI=ON)
file(REMOVE_RECURSE ${WORK})
