# End-to-end tests of the hfgrid CLI: exit codes, JSON output, files, bad input.
add_executable(hfgrid_cli_tests test_cli.cpp)
hfgrid_target_warnings(hfgrid_cli_tests)
target_link_libraries(hfgrid_cli_tests PRIVATE hfgrid::core SuiteSparse::CHOLMOD GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(hfgrid_cli_tests PRIVATE
  HFGRID_BIN="$<TARGET_FILE:hfgrid_cli>"
  HFGRID_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(hfgrid_cli_tests hfgrid_cli)
gtest_discover_tests(hfgrid_cli_tests DISCOVERY_TIMEOUT 60)
# hfgrid arm: paths checked with forward kinematics and the workcell image (test_cli_arm.cpp).
add_executable(hfgrid_cli_arm_tests test_cli_arm.cpp)
hfgrid_target_warnings(hfgrid_cli_arm_tests)
target_link_libraries(hfgrid_cli_arm_tests PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(hfgrid_cli_arm_tests PRIVATE HFGRID_BIN="$<TARGET_FILE:hfgrid_cli>" HFGRID_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(hfgrid_cli_arm_tests hfgrid_cli)
gtest_discover_tests(hfgrid_cli_arm_tests DISCOVERY_TIMEOUT 60)
# hfgrid sweep: bad configs, resume after SIGKILL (test_cli_sweep.cpp).
add_executable(hfgrid_cli_sweep_tests test_cli_sweep.cpp)
hfgrid_target_warnings(hfgrid_cli_sweep_tests)
# (the sweep library for the cosim test's independent bound: the runs' grids and DC fields)
target_link_libraries(hfgrid_cli_sweep_tests PRIVATE hfgrid::sweep hfgrid::emulator GTest::gtest_main)
target_compile_definitions(hfgrid_cli_sweep_tests PRIVATE HFGRID_BIN="$<TARGET_FILE:hfgrid_cli>" HFGRID_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(hfgrid_cli_sweep_tests hfgrid_cli)
gtest_discover_tests(hfgrid_cli_sweep_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 180)
# hfgrid cosim and plan --backend chip (test_cli_chip.cpp; each chip run is its own process).
add_executable(hfgrid_cli_chip_tests test_cli_chip.cpp)
hfgrid_target_warnings(hfgrid_cli_chip_tests)
target_link_libraries(hfgrid_cli_chip_tests PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(hfgrid_cli_chip_tests PRIVATE HFGRID_BIN="$<TARGET_FILE:hfgrid_cli>" HFGRID_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(hfgrid_cli_chip_tests hfgrid_cli)
gtest_discover_tests(hfgrid_cli_chip_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS chip)
# hfgrid react --backend chip (test_cli_react_chip.cpp; paths and fields checked against the maps and CHOLMOD).
add_executable(hfgrid_cli_react_chip_tests test_cli_react_chip.cpp)
hfgrid_target_warnings(hfgrid_cli_react_chip_tests)
target_link_libraries(hfgrid_cli_react_chip_tests PRIVATE hfgrid::core GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(hfgrid_cli_react_chip_tests PRIVATE HFGRID_BIN="$<TARGET_FILE:hfgrid_cli>" HFGRID_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(hfgrid_cli_react_chip_tests hfgrid_cli)
gtest_discover_tests(hfgrid_cli_react_chip_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS chip TIMEOUT 300)
