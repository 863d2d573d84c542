# Reactive planning (issue 8): admittance control, contact, field updates while moving.
add_executable(hfgrid_react_tests test_react.cpp)
hfgrid_target_warnings(hfgrid_react_tests)
target_link_libraries(hfgrid_react_tests PRIVATE hfgrid::host GTest::gtest_main)
gtest_discover_tests(hfgrid_react_tests DISCOVERY_TIMEOUT 60)
target_compile_definitions(hfgrid_react_tests PRIVATE HFGRID_DOCS_DATA_DIR="${PROJECT_SOURCE_DIR}/docs/data")
