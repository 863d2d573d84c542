# Co-simulation testbench: the emulated chip (rtl + analog core) through its APB transport, scored
# against CHOLMOD and the emulator on its own (docs/cosim.md). One scenario per process: SystemC
# elaborates one design per process. Label `cosim`.
add_executable(tb_cosim tb_cosim.cpp chip_ops.cpp scoreboard.cpp bus_transcript.cpp tlm_platform.cpp)
target_link_libraries(tb_cosim PRIVATE hfgrid::cosim hfgrid::chip hfgrid::core CLI11::CLI11 SuiteSparse::CHOLMOD)
# the network DC reference (testbench/support/network_dc.h) calls CHOLMOD through Eigen
target_include_directories(tb_cosim PRIVATE ${SuiteSparse_INCLUDE_DIR})
hfgrid_target_warnings(tb_cosim)

set(_cosim_tests "")
# Scoreboard: both modes, 16x16 and 64x64, Dirichlet and Neumann (12-bit ADC, linear, ideal clamps).
foreach(_n 16 64)
  foreach(_mode time cycle)
    foreach(_bc dirichlet neumann)
      set(_t cosim_scoreboard_${_n}x${_n}_${_mode}_${_bc})
      add_test(NAME ${_t} COMMAND tb_cosim --scenario scoreboard --array ${_n} --mode ${_mode} --bc ${_bc})
      list(APPEND _cosim_tests ${_t})
    endforeach()
  endforeach()
endforeach()
# The large arrays (12-bit ADC, time-stepped, linear, ideal clamps): the paper's 100 x 100 and
# 128 x 128 on the scenario map (walls and 2% random obstacles), 256 x 256 on a shared street map at
# its own size (no downscaling), Dirichlet and Neumann each.
set(_movingai ${PROJECT_SOURCE_DIR}/../shared/data/maps/movingai)
foreach(_n 100 128)
  foreach(_bc dirichlet neumann)
    add_test(NAME cosim_scoreboard_${_n}x${_n}_time_${_bc}
      COMMAND tb_cosim --scenario scoreboard --array ${_n} --bc ${_bc} --seed 5)
    list(APPEND _cosim_tests cosim_scoreboard_${_n}x${_n}_time_${_bc})
  endforeach()
endforeach()
foreach(_bc dirichlet neumann)
  add_test(NAME cosim_scoreboard_256x256_time_${_bc}_berlin
    COMMAND tb_cosim --scenario scoreboard --array 256 --bc ${_bc} --map ${_movingai}/Berlin_1_256.map)
  list(APPEND _cosim_tests cosim_scoreboard_256x256_time_${_bc}_berlin)
endforeach()
# Parallel converters: a whole row at once (K = N) on the large arrays, a few on 64 x 64 (the burst
# through FIFO_DATA here; the driver's FIFO_PACKED path is tested through the CLI).
foreach(_run IN ITEMS 64:8:dirichlet 100:100:neumann 128:32:dirichlet)
  string(REPLACE ":" ";" _parts "${_run}")
  list(GET _parts 0 _n)
  list(GET _parts 1 _k)
  list(GET _parts 2 _bc)
  add_test(NAME cosim_scoreboard_${_n}x${_n}_k${_k}_time_${_bc}
    COMMAND tb_cosim --scenario scoreboard --array ${_n} --adcs ${_k} --bc ${_bc} --seed 5)
  list(APPEND _cosim_tests cosim_scoreboard_${_n}x${_n}_k${_k}_time_${_bc})
endforeach()
add_test(NAME cosim_scoreboard_256x256_k256_time_neumann_berlin
  COMMAND tb_cosim --scenario scoreboard --array 256 --adcs 256 --bc neumann --map ${_movingai}/Berlin_1_256.map)
list(APPEND _cosim_tests cosim_scoreboard_256x256_k256_time_neumann_berlin)
# The other ADC widths.
# With clamp switches: the chip against the exact DC point of its own network (CHOLMOD on its
# nodal equations, switches and mismatch included) within 1 LSB, and against the ideal reference
# within the switch-ratio bound (0 for the rail topology, 0.44 of full scale for the node one).
foreach(_t rail node)
  foreach(_bc dirichlet neumann)
    add_test(NAME cosim_scoreboard_64x64_switches_${_t}_${_bc}
      COMMAND tb_cosim --scenario scoreboard --array 64 --bc ${_bc} --finite-clamps --clamp-topology ${_t})
    list(APPEND _cosim_tests cosim_scoreboard_64x64_switches_${_t}_${_bc})
  endforeach()
endforeach()
add_test(NAME cosim_scoreboard_128x128_switches_rail_mismatch
  COMMAND tb_cosim --scenario scoreboard --array 128 --finite-clamps --mismatch 5)
add_test(NAME cosim_scoreboard_256x256_k16_switches_rail_neumann_berlin
  COMMAND tb_cosim --scenario scoreboard --array 256 --adcs 16 --bc neumann --finite-clamps
          --map ${_movingai}/Berlin_1_256.map)
list(APPEND _cosim_tests cosim_scoreboard_128x128_switches_rail_mismatch
  cosim_scoreboard_256x256_k16_switches_rail_neumann_berlin)
add_test(NAME cosim_scoreboard_16x16_adc8_time_neumann
  COMMAND tb_cosim --scenario scoreboard --array 16 --adc-bits 8 --bc neumann --seed 2)
add_test(NAME cosim_scoreboard_64x64_adc10_time_dirichlet
  COMMAND tb_cosim --scenario scoreboard --array 64 --adc-bits 10 --seed 3)
# Time- and cycle-stepped runs agree within 1e-6 V at every sample (each run in its own process).
add_test(NAME cosim_modes_16x16_neumann COMMAND tb_cosim --scenario modes --array 16 --bc neumann)
add_test(NAME cosim_modes_64x64_dirichlet COMMAND tb_cosim --scenario modes --array 64)
# The transport, the chip boundary and one chip per process.
add_test(NAME cosim_bus_16x16 COMMAND tb_cosim --scenario bus --array 16)
add_test(NAME cosim_bus_64x64_adc8 COMMAND tb_cosim --scenario bus --array 64 --adc-bits 8 --mode cycle)
# Realistic arrays (MOSFET, Pelgrom mismatch, kT/C noise, clamp switches): the LSB error
# distribution against CHOLMOD's ideal field, and within 1 LSB + 6 sigma(kT/C) of the same network
# run alone. The rail topology (the default) leaves the MOSFET's nonlinearity and mismatch:
# max |code - CHOLMOD code| measured 199 LSB at 2um and 575 at 65nm (bounds 256 and 640). The node
# topology's switches lift the goals as well: 1393 and 1217 (bound 1536, 3/8 of full scale).
foreach(_p 2um 65nm)
  if(_p STREQUAL "2um")
    set(_rail_lsb 256)
  else()
    set(_rail_lsb 640)
  endif()
  add_test(NAME cosim_realistic_16x16_${_p}
    COMMAND tb_cosim --scenario realistic --array 16 --model mosfet --process ${_p} --mismatch 7 --noise 11
            --finite-clamps --max-lsb ${_rail_lsb})
  add_test(NAME cosim_realistic_16x16_${_p}_node
    COMMAND tb_cosim --scenario realistic --array 16 --model mosfet --process ${_p} --mismatch 7 --noise 11
            --finite-clamps --clamp-topology node --max-lsb 1536)
  list(APPEND _cosim_tests cosim_realistic_16x16_${_p} cosim_realistic_16x16_${_p}_node)
endforeach()
# The TLM-2.0 target socket. The host driver's whole scenario (program, settle, read-out, every
# register, rejected transfers) over the APB transport and over a TLM initiator, each in its own
# process, compared transfer by transfer (values, PSLVERR, wait states, cycles, durations of
# (2 + wait states) PCLK periods) and code by code; a user's platform (TlmChip and an initiator
# under this process's sc_start): timing, response statuses, PSLVERR records, two initiators, irq;
# and a scoreboard run whose every access goes through the socket.
add_test(NAME cosim_tlm_vs_apb_16x16 COMMAND tb_cosim --scenario tlm --array 16)
add_test(NAME cosim_tlm_vs_apb_64x64_neumann COMMAND tb_cosim --scenario tlm --array 64 --bc neumann)
add_test(NAME cosim_tlm_platform_16x16 COMMAND tb_cosim --scenario tlm-platform --array 16)
add_test(NAME cosim_scoreboard_16x16_time_dirichlet_tlm
  COMMAND tb_cosim --scenario scoreboard --array 16 --host-bus tlm)
list(APPEND _cosim_tests cosim_tlm_vs_apb_16x16 cosim_tlm_vs_apb_64x64_neumann cosim_tlm_platform_16x16
  cosim_scoreboard_16x16_time_dirichlet_tlm)
add_test(NAME cosim_vcd COMMAND tb_cosim --scenario vcd --array 16 --vcd ${CMAKE_CURRENT_BINARY_DIR}/cosim_run.vcd)
# Bad arguments exit 2.
add_test(NAME cosim_bad_args COMMAND sh -c "$<TARGET_FILE:tb_cosim> --array 32; test $? -eq 2")
list(APPEND _cosim_tests cosim_scoreboard_16x16_adc8_time_neumann cosim_scoreboard_64x64_adc10_time_dirichlet
  cosim_modes_16x16_neumann cosim_modes_64x64_dirichlet cosim_bus_16x16 cosim_bus_64x64_adc8 cosim_vcd cosim_bad_args)
set_tests_properties(${_cosim_tests} PROPERTIES LABELS "cosim" TIMEOUT 300)

# The engine without SystemC elaboration (many cases in one process).
add_executable(hfgrid_cosim_tests test_analog_engine.cpp)
target_link_libraries(hfgrid_cosim_tests PRIVATE hfgrid::cosim hfgrid::core GTest::gtest_main)
hfgrid_target_warnings(hfgrid_cosim_tests)
gtest_discover_tests(hfgrid_cosim_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "cosim" TIMEOUT 120)
