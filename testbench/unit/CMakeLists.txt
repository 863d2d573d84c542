# Unit tests of the core: grid model, Laplace assembly, solvers.
add_executable(hfgrid_core_tests
  test_grid.cpp
  test_laplace_system.cpp
  test_solvers.cpp
  test_field.cpp)
hfgrid_target_warnings(hfgrid_core_tests)
target_link_libraries(hfgrid_core_tests PRIVATE hfgrid::core SuiteSparse::CHOLMOD GTest::gtest_main)
gtest_discover_tests(hfgrid_core_tests DISCOVERY_TIMEOUT 60)

foreach(part io multigrid planner emulator arm react sweep chip)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}_tests.cmake)
    include(${CMAKE_CURRENT_SOURCE_DIR}/${part}_tests.cmake)
  endif()
endforeach()
