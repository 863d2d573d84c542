# Unit tests of the libraries, one executable per capability (the CMake helper hfgrid_add_test
# is in cmake/HfgridTargets.cmake).

# core: grid model, grid algorithms, Laplace assembly, solvers
hfgrid_add_test(hfgrid_core_tests
  SOURCES test_grid.cpp test_grid_algorithms.cpp test_laplace_system.cpp test_solvers.cpp test_field.cpp
    test_process.cpp test_csv_progress.cpp test_core_variant.cpp
  LIBS hfgrid::core SuiteSparse::CHOLMOD LABELS tsan
  DEFINES HFGRID_HWCAPS_V3=$<BOOL:${HFGRID_HWCAPS_V3}>)
# core: map formats, field I/O, pictures and the map generator (the tests write PNG variants with
# libpng directly)
hfgrid_add_test(hfgrid_io_tests
  SOURCES test_map_io.cpp test_npy.cpp test_png.cpp test_map_generator.cpp test_input_limits.cpp
  LIBS hfgrid::core PNG::PNG)
# core: the multigrid solver (against CHOLMOD, iteration bounds, reporting)
hfgrid_add_test(hfgrid_multigrid_tests SOURCES test_multigrid.cpp LIBS hfgrid::core SuiteSparse::CHOLMOD hfgrid::openmp)

# planner: wide-exponent fields, streamlines, path queries, the acceptance sample
hfgrid_add_test(hfgrid_planner_tests
  SOURCES test_planner_field.cpp test_planner_paths.cpp test_planner_accept.cpp test_planner_map_factor.cpp
  LIBS hfgrid::planner SuiteSparse::CHOLMOD)
# The core's baseline build as well as its x86-64-v3 variant (host/core/CMakeLists.txt), which
# is what a CPU of that level loads: the core's, the multigrid's and the planner's tests once more
# with AVX2 masked from the dynamic loader.
if(HFGRID_HWCAPS_V3)
  foreach(t hfgrid_core_tests hfgrid_multigrid_tests hfgrid_planner_tests)
    add_test(NAME ${t}.baseline_core COMMAND ${t})
    set_tests_properties(${t}.baseline_core PROPERTIES ENVIRONMENT "GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX2"
      LABELS baseline_core TIMEOUT 600)
  endforeach()
endif()
# arm: C-spaces and arm planning
hfgrid_add_test(hfgrid_arm_tests SOURCES test_arm_model.cpp test_arm_cspace.cpp test_arm_plan.cpp LIBS hfgrid::arm)
# react: admittance control, contact, field updates while moving
hfgrid_add_test(hfgrid_react_tests SOURCES test_react.cpp LIBS hfgrid::react)

if(HFGRID_WITH_SUNDIALS)
# emulator: CHOLMOD, ngspice and analytic references; the CLI's exit codes are part of the
# contract, so some tests run the real binary
hfgrid_add_test(hfgrid_emulator_tests
  SOURCES test_emulator.cpp test_emulator_spice.cpp
  LIBS hfgrid::emulator hfgrid::core SuiteSparse::CHOLMOD
  DEFINES HFGRID_CLI="$<TARGET_FILE:hfgrid_cli>"
  TIMEOUT 120)
target_include_directories(hfgrid_emulator_tests PRIVATE ${SuiteSparse_INCLUDE_DIR})
add_dependencies(hfgrid_emulator_tests hfgrid_cli)

# sweep: config validation, map scaling, resume, the settling time against the analytic slowest
# mode, validity against brute force
hfgrid_add_test(hfgrid_sweep_tests
  SOURCES test_sweep_config.cpp test_sweep_measure.cpp test_sweep_plot_spec.cpp
  LIBS hfgrid::sweep hfgrid::emulator hfgrid::core
  DEFINES HFGRID_SWEEPS_DIR="${PROJECT_SOURCE_DIR}/testbench/sweeps"
  LABELS tsan TIMEOUT 120)

endif()

# chip: settle bound, placement and scaling without a chip (no SystemC)
hfgrid_add_test(hfgrid_chip_tests SOURCES test_chip_settle.cpp LIBS hfgrid::chip Eigen3::Eigen)
if(HFGRID_WITH_COSIM)
# chip on the emulated chip. One EmulatedChip per process: every test of a binary shares one
# chip; ctest runs each test as its own process. test_chip_driver.cpp builds twice: the driver
# tests on a 16x16 chip (it reconfigures fast), the street-map settle and acceptance tests on the
# 64x64 chip.
foreach(n 16 64)
  hfgrid_add_test(hfgrid_chip_cosim${n}_tests
    SOURCES test_chip_driver.cpp
    LIBS hfgrid::chip hfgrid::cosim
    DEFINES HFGRID_CHIP_TEST_ARRAY=${n}
    LABELS chip TIMEOUT 300)
endforeach()
endif()
