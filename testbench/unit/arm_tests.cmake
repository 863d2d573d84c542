# Unit and acceptance tests of the arm C-spaces and arm planning (host/, issue 4); included by
# testbench/unit/CMakeLists.txt.
add_executable(hfgrid_arm_tests
  test_arm_model.cpp
  test_arm_cspace.cpp
  test_arm_plan.cpp)
hfgrid_target_warnings(hfgrid_arm_tests)
target_link_libraries(hfgrid_arm_tests PRIVATE hfgrid::host GTest::gtest_main)
gtest_discover_tests(hfgrid_arm_tests DISCOVERY_TIMEOUT 60)
