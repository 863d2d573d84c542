# The host chip driver (issue 7): settle bound, placement and scaling without a chip; the driver,
# the field source and the acceptance sample on the emulated chip (hfgrid::cosim).
add_executable(hfgrid_chip_tests test_chip_settle.cpp)
hfgrid_target_warnings(hfgrid_chip_tests)
target_compile_definitions(hfgrid_chip_tests PRIVATE
  HFGRID_MOVINGAI_DIR="${PROJECT_SOURCE_DIR}/../shared/data/maps/movingai")
target_link_libraries(hfgrid_chip_tests PRIVATE hfgrid::host Eigen3::Eigen GTest::gtest_main)
gtest_discover_tests(hfgrid_chip_tests DISCOVERY_TIMEOUT 60)

# One EmulatedChip per process: every test of a binary shares one chip; ctest runs each test as
# its own process. test_chip_driver.cpp builds twice: the driver tests on a 16x16 chip (it
# reconfigures fast), the street-map settle and acceptance tests on the 64x64 chip.
foreach(n 16 64)
  add_executable(hfgrid_chip_cosim${n}_tests test_chip_driver.cpp)
  hfgrid_target_warnings(hfgrid_chip_cosim${n}_tests)
  target_compile_definitions(hfgrid_chip_cosim${n}_tests PRIVATE HFGRID_CHIP_TEST_ARRAY=${n}
    HFGRID_MOVINGAI_DIR="${PROJECT_SOURCE_DIR}/../shared/data/maps/movingai")
  target_link_libraries(hfgrid_chip_cosim${n}_tests PRIVATE hfgrid::host hfgrid::cosim GTest::gtest_main)
  gtest_discover_tests(hfgrid_chip_cosim${n}_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS chip TIMEOUT 300)
endforeach()
