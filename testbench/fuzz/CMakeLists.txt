# Fuzz targets of the parsers and of the chip's bus (docs/fuzzing.md), one executable each.
# HFGRID_FUZZ=ON (clang, `make fuzz`): libFuzzer binaries, -fsanitize=fuzzer,address,undefined
# (the rest of the tree gets -fsanitize=fuzzer-no-link,address,undefined from the top
# CMakeLists.txt). Otherwise (the ordinary GCC build): the same targets over replay_main.cpp,
# which runs every file of the seed corpus; either way each is a ctest test (label fuzz) that
# replays corpus/<target>/.

set(HFGRID_FUZZ_CORPUS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/corpus)

# hfgrid_add_fuzz_target(<name> LIBS ...): testbench/fuzz/<name>.cpp with fuzz_util.cpp as a fuzz
# target, and its replay test.
function(hfgrid_add_fuzz_target name)
  cmake_parse_arguments(A "" "" "LIBS" ${ARGN})
  if(HFGRID_FUZZ)
    add_executable(${name} ${name}.cpp fuzz_util.cpp)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    # libFuzzer replays a folder without fuzzing it with -runs=0; the limits of `make fuzz`.
    add_test(NAME ${name} COMMAND ${name} -runs=0 -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=1024
      ${HFGRID_FUZZ_CORPUS_DIR}/${name})
  else()
    add_executable(${name} ${name}.cpp fuzz_util.cpp replay_main.cpp)
    add_test(NAME ${name} COMMAND ${name} ${HFGRID_FUZZ_CORPUS_DIR}/${name})
  endif()
  hfgrid_target_warnings(${name})
  target_link_libraries(${name} PRIVATE ${A_LIBS})
  set_tests_properties(${name} PROPERTIES LABELS fuzz TIMEOUT 60)
endfunction()

foreach(_t fuzz_movingai_map fuzz_scen fuzz_ros_map fuzz_pgm fuzz_png fuzz_npy)
  hfgrid_add_fuzz_target(${_t} LIBS hfgrid::core)
endforeach()
hfgrid_add_fuzz_target(fuzz_arm_boxes LIBS hfgrid::arm)
if(HFGRID_WITH_SUNDIALS)
  hfgrid_add_fuzz_target(fuzz_sweep_config LIBS hfgrid::sweep)
  hfgrid_add_fuzz_target(fuzz_sweep_csv LIBS hfgrid::sweep)
endif()
if(HFGRID_WITH_SYSTEMC)
  hfgrid_add_fuzz_target(fuzz_apb_bus LIBS hfgrid::rtl)
  # SystemC 2.3.4's sc_vector iterators compare with operators that C++20 also tries reversed; the
  # rtl headers' range-for loops over sc_vector warn under clang (not GCC).
  target_compile_options(fuzz_apb_bus PRIVATE $<$<CXX_COMPILER_ID:Clang>:-Wno-ambiguous-reversed-operator>)
endif()
