# Unit tests of the analog emulator (emulator/): CHOLMOD, ngspice and analytic references.
add_executable(hfgrid_emulator_tests
  test_emulator.cpp
  test_emulator_spice.cpp)
hfgrid_target_warnings(hfgrid_emulator_tests)
target_link_libraries(hfgrid_emulator_tests PRIVATE hfgrid::emulator hfgrid::core SuiteSparse::CHOLMOD GTest::gtest_main)
target_include_directories(hfgrid_emulator_tests PRIVATE ${SuiteSparse_INCLUDE_DIR})
# The CLI's exit codes are part of the contract: the tests run the real binary.
add_dependencies(hfgrid_emulator_tests hfgrid_cli)
target_compile_definitions(hfgrid_emulator_tests PRIVATE HFGRID_CLI="$<TARGET_FILE:hfgrid_cli>")
gtest_discover_tests(hfgrid_emulator_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
