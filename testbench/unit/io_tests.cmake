# Unit tests of the map formats, field I/O, pictures and the map generator (included by
# testbench/unit/CMakeLists.txt). The tests write PNG variants with libpng directly.
add_executable(hfgrid_io_tests
  test_map_io.cpp
  test_npy.cpp
  test_png.cpp
  test_map_generator.cpp)
hfgrid_target_warnings(hfgrid_io_tests)
target_compile_definitions(hfgrid_io_tests PRIVATE
  HFGRID_MOVINGAI_DIR="${PROJECT_SOURCE_DIR}/../shared/data/maps/movingai")
target_link_libraries(hfgrid_io_tests PRIVATE hfgrid::core PNG::PNG GTest::gtest_main)
gtest_discover_tests(hfgrid_io_tests DISCOVERY_TIMEOUT 60)
