# Unit tests of the multigrid solver (against CHOLMOD, iteration bounds, reporting).
add_executable(hfgrid_multigrid_tests ${CMAKE_CURRENT_LIST_DIR}/test_multigrid.cpp)
hfgrid_target_warnings(hfgrid_multigrid_tests)
target_link_libraries(hfgrid_multigrid_tests PRIVATE hfgrid::core SuiteSparse::CHOLMOD GTest::gtest_main)
gtest_discover_tests(hfgrid_multigrid_tests DISCOVERY_TIMEOUT 60)
