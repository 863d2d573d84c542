# hfgrid_bench_planner: the planner's wide-exponent field and path queries, side by side with a
# log-space Gauss-Seidel peer (Wray, Ruiken, Grupen & Zilberstein, IROS 2016). Included by
# testbench/bench/CMakeLists.txt; docs/planner.md holds the measured table.
add_executable(hfgrid_bench_planner planner_bench.cpp)
hfgrid_target_warnings(hfgrid_bench_planner)
target_compile_definitions(hfgrid_bench_planner PRIVATE
  HFGRID_MOVINGAI_DIR="${PROJECT_SOURCE_DIR}/../shared/data/maps/movingai")
target_link_libraries(hfgrid_bench_planner PRIVATE hfgrid::host benchmark::benchmark)
