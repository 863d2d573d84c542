# Distributed solves (hfgrid::distributed) under `mpirun -np 2 --oversubscribe`, and the
# `hfgrid solve --mpi` command line. mpirun refuses to run as root without the two
# OMPI_ALLOW_RUN_AS_ROOT variables (CI runs as root); oversubscription lets 2 ranks share fewer cores.
find_package(MPI REQUIRED COMPONENTS CXX)
set(HFGRID_MPI_TEST_ENV
  OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
  OMPI_MCA_mca_base_component_disable_dlclose=1)
if(HFGRID_SANITIZE)
  # OpenMPI's libraries have no frame pointers: ASan's fast unwinder returns garbage frames for
  # their allocations, which no suppression can match. The slow (DWARF) unwinder gives full stacks,
  # so testbench/sanitize/lsan.supp can suppress OpenMPI's leaks at exit by library name.
  list(APPEND HFGRID_MPI_TEST_ENV ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:fast_unwind_on_malloc=0)
endif()

add_executable(hfgrid_mpi_tests mpi_test_main.cpp test_distributed.cpp)
hfgrid_target_warnings(hfgrid_mpi_tests)
target_link_libraries(hfgrid_mpi_tests PRIVATE hfgrid::distributed hfgrid::core GTest::gtest)
target_compile_definitions(hfgrid_mpi_tests PRIVATE HFGRID_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")

# One ctest entry per group, each a 2-rank run of the same executable.
foreach(group Partition Field2D Field3DPeriodic Field4D Components BadInput ParallelNpy)
  add_test(NAME mpi.${group}
    COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 --oversubscribe ${MPIEXEC_PREFLAGS}
            $<TARGET_FILE:hfgrid_mpi_tests> --gtest_filter=${group}.* ${MPIEXEC_POSTFLAGS})
  set_tests_properties(mpi.${group} PROPERTIES ENVIRONMENT "${HFGRID_MPI_TEST_ENV}" TIMEOUT 120 PROCESSORS 2)
endforeach()

# The CLI: `mpirun -np 2 hfgrid solve --mpi ...` run as a user would (the test itself is serial).
add_executable(hfgrid_mpi_cli_tests test_mpi_cli.cpp)
hfgrid_target_warnings(hfgrid_mpi_cli_tests)
target_link_libraries(hfgrid_mpi_cli_tests PRIVATE hfgrid::core GTest::gtest_main nlohmann_json::nlohmann_json)
target_include_directories(hfgrid_mpi_cli_tests PRIVATE ${PROJECT_SOURCE_DIR}/testbench/cli)
target_compile_definitions(hfgrid_mpi_cli_tests PRIVATE
  HFGRID_BIN="$<TARGET_FILE:hfgrid_cli>"
  HFGRID_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  HFGRID_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
  HFGRID_MPIEXEC="${MPIEXEC_EXECUTABLE}")
add_dependencies(hfgrid_mpi_cli_tests hfgrid_cli)
add_test(NAME mpi.cli COMMAND hfgrid_mpi_cli_tests)
set_tests_properties(mpi.cli PROPERTIES ENVIRONMENT "${HFGRID_MPI_TEST_ENV}" TIMEOUT 180 PROCESSORS 2)
