# Benchmark of the co-simulation (emulator/cosim): PCLK cycles simulated per second during burst
# readout of a settled 64x64 array in time-stepped mode (docs/cosim.md). Included by
# testbench/bench/CMakeLists.txt.
add_executable(hfgrid_bench_cosim cosim_bench.cpp ${PROJECT_SOURCE_DIR}/testbench/cosim/chip_ops.cpp)
hfgrid_target_warnings(hfgrid_bench_cosim)
target_include_directories(hfgrid_bench_cosim PRIVATE ${PROJECT_SOURCE_DIR}/testbench/cosim)
target_link_libraries(hfgrid_bench_cosim PRIVATE hfgrid::cosim hfgrid::core benchmark::benchmark)
