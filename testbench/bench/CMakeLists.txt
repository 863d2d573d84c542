# Google Benchmark cases (`make bench`). hfgrid_bench_solvers runs hfgrid's solvers and hypre's
# PFMG-preconditioned CG side by side; docs/performance.md holds the measured table.
find_package(HYPRE REQUIRED)

hfgrid_add_benchmark(hfgrid_bench_solvers SOURCES bench_solvers.cpp LIBS hfgrid::core SuiteSparse::CHOLMOD HYPRE::HYPRE)

# hfgrid_bench_planner: the planner's wide-exponent field and path queries, side by side with a
# log-space Gauss-Seidel peer (Wray, Ruiken, Grupen & Zilberstein, IROS 2016); docs/planner.md
# holds the measured table.
hfgrid_add_benchmark(hfgrid_bench_planner SOURCES planner_bench.cpp LIBS hfgrid::planner)
if(HFGRID_WITH_SUNDIALS)
# hfgrid_bench_emulator: the analog emulator side by side with ngspice on the same exported
# netlist, and a 1024^2 array settled on the Krylov path.
hfgrid_add_benchmark(hfgrid_bench_emulator SOURCES emulator_bench.cpp LIBS hfgrid::emulator hfgrid::core)
endif()
# hfgrid_bench_arm: conservative arm C-space construction (2-link 256^2, 3-link 128^3);
# docs/paper-figures.md holds the numbers.
hfgrid_add_benchmark(hfgrid_bench_arm SOURCES arm_bench.cpp LIBS hfgrid::arm)
if(HFGRID_WITH_COSIM)
# hfgrid_bench_cosim: PCLK cycles simulated per second during burst readout of a settled 64x64
# array in time-stepped mode, and programming a 64x64 map through the driver, applied once vs
# after every word (docs/cosim.md).
hfgrid_add_benchmark(hfgrid_bench_cosim SOURCES cosim_bench.cpp ${PROJECT_SOURCE_DIR}/testbench/cosim/chip_ops.cpp
  LIBS hfgrid::cosim hfgrid::chip hfgrid::core)
target_include_directories(hfgrid_bench_cosim PRIVATE ${PROJECT_SOURCE_DIR}/testbench/cosim)
endif()
# hfgrid_bench_process: the whole `hfgrid solve` process next to the solve time it reports
# (docs/performance.md, "Whole process").
hfgrid_add_benchmark(hfgrid_bench_process SOURCES process_bench.cpp LIBS hfgrid::core nlohmann_json::nlohmann_json)
target_compile_definitions(hfgrid_bench_process PRIVATE HFGRID_CLI="$<TARGET_FILE:hfgrid_cli>")
add_dependencies(hfgrid_bench_process hfgrid_cli)
