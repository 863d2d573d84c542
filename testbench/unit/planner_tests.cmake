# Unit and acceptance tests of the planner (host/): wide-exponent fields, streamlines, path
# queries (included by testbench/unit/CMakeLists.txt).
add_executable(hfgrid_planner_tests
  test_planner_field.cpp
  test_planner_paths.cpp
  test_planner_accept.cpp)
hfgrid_target_warnings(hfgrid_planner_tests)
target_compile_definitions(hfgrid_planner_tests PRIVATE
  HFGRID_MOVINGAI_DIR="${PROJECT_SOURCE_DIR}/../shared/data/maps/movingai")
target_link_libraries(hfgrid_planner_tests PRIVATE hfgrid::host SuiteSparse::CHOLMOD GTest::gtest_main)
gtest_discover_tests(hfgrid_planner_tests DISCOVERY_TIMEOUT 60)
