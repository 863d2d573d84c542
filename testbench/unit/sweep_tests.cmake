# Unit tests of the sweep library (host/sweep/): config validation, map scaling, resume, the
# settling time against the analytic slowest mode, validity against brute force.
add_executable(hfgrid_sweep_tests
  test_sweep_config.cpp
  test_sweep_measure.cpp
  test_sweep_plot_spec.cpp)
hfgrid_target_warnings(hfgrid_sweep_tests)
target_link_libraries(hfgrid_sweep_tests PRIVATE hfgrid::sweep hfgrid::emulator hfgrid::core GTest::gtest_main)
gtest_discover_tests(hfgrid_sweep_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
