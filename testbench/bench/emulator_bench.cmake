# Benchmarks of the analog emulator: side by side with ngspice on the same exported netlist, and
# a 1024^2 array to settled on the Krylov path. Included by testbench/bench/CMakeLists.txt.
add_executable(hfgrid_bench_emulator emulator_bench.cpp)
hfgrid_target_warnings(hfgrid_bench_emulator)
target_link_libraries(hfgrid_bench_emulator PRIVATE hfgrid::emulator hfgrid::core benchmark::benchmark)
