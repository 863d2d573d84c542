# Google Benchmark cases (`make bench`). hfgrid_bench_solvers runs hfgrid's solvers and hypre's
# PFMG-preconditioned CG side by side; docs/performance.md holds the measured table.
find_package(HYPRE REQUIRED)

add_executable(hfgrid_bench_solvers bench_solvers.cpp)
hfgrid_target_warnings(hfgrid_bench_solvers)
target_link_libraries(hfgrid_bench_solvers PRIVATE hfgrid::core SuiteSparse::CHOLMOD HYPRE::HYPRE benchmark::benchmark)

# The other components' benchmark binaries (hfgrid_bench_<part>), one file each.
foreach(part planner emulator arm cosim)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}_bench.cmake)
    include(${CMAKE_CURRENT_SOURCE_DIR}/${part}_bench.cmake)
  endif()
endforeach()
