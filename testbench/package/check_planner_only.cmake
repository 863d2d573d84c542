# cmake -P check_planner_only.cmake: hfgrid configured with every optional component off
# (docs/packaging.md, "The planner-only configuration") builds and its own tests pass, with the
# packages of the optional components made unfindable, so none of them can creep back in.
#   -DSOURCE_DIR= hfgrid's source tree   -DWORK= a scratch build folder named planner-only
#   -DJOBS= parallel build and test jobs  -DBUILD_TYPE= the outer build's type
#   -DCXX= the C++ compiler               -DSANITIZE=ON|OFF the outer build's sanitizer setting
cmake_minimum_required(VERSION 3.25)
include(${CMAKE_CURRENT_LIST_DIR}/package_steps.cmake)
hfgrid_require_args(check_planner_only.cmake planner-only SOURCE_DIR WORK JOBS BUILD_TYPE CXX SANITIZE)

# The tree is kept between runs (an incremental rebuild when nothing changed); its configure
# options are given again each time.
step("configure planner-only" ${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${WORK} -DCMAKE_BUILD_TYPE=${BUILD_TYPE}
  -DCMAKE_CXX_COMPILER=${CXX} -DHFGRID_SANITIZE=${SANITIZE}
  -DHFGRID_WITH_SYSTEMC=OFF -DHFGRID_WITH_SUNDIALS=OFF -DHFGRID_WITH_COSIM=OFF -DHFGRID_WITH_MPI=OFF
  -DHFGRID_WITH_PYTHON=OFF -DCMAKE_DISABLE_FIND_PACKAGE_pybind11=ON -DCMAKE_DISABLE_FIND_PACKAGE_Python3=ON
  -DHFGRID_BUILD_BENCHMARKS=OFF -DHFGRID_BUILD_TESTS=ON -DHFGRID_CHECK_PLANNER_ONLY=OFF
  # the core's x86-64-v3 variant is the outer tree's to build and test (it only lengthens this one)
  -DHFGRID_HWCAPS_V3=OFF
  -DCMAKE_DISABLE_FIND_PACKAGE_SUNDIALS=ON -DCMAKE_DISABLE_FIND_PACKAGE_MPI=ON
  -DCMAKE_DISABLE_FIND_PACKAGE_HYPRE=ON -DCMAKE_DISABLE_FIND_PACKAGE_benchmark=ON
  -DCMAKE_DISABLE_FIND_PACKAGE_PkgConfig=ON)
foreach(c SYSTEMC SUNDIALS COSIM MPI PYTHON)
  if(NOT step_out MATCHES "HFGRID_WITH_${c} OFF")
    message(FATAL_ERROR "the planner-only configure does not report HFGRID_WITH_${c} OFF:\n${step_out}")
  endif()
endforeach()
step("build planner-only" ${CMAKE_COMMAND} --build ${WORK} -j ${JOBS})
step("test planner-only" ${CMAKE_CTEST_COMMAND} --test-dir ${WORK} --output-on-failure -j ${JOBS} --timeout 600)
string(REGEX MATCH "[0-9]+% tests passed[^\n]*" summary "${step_out}")
message(STATUS "planner-only: ${summary}")
