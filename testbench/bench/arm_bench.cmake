# hfgrid_bench_arm: conservative arm C-space construction (issue 4: 2-link 256^2 < 1 s, 3-link
# 128^3 < 20 s). Included by testbench/bench/CMakeLists.txt; docs/paper-figures.md holds the numbers.
add_executable(hfgrid_bench_arm arm_bench.cpp)
hfgrid_target_warnings(hfgrid_bench_arm)
target_link_libraries(hfgrid_bench_arm PRIVATE hfgrid::host benchmark::benchmark)
