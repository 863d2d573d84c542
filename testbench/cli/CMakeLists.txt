# End-to-end tests of the hfgrid CLI: exit codes, JSON output, files, bad input. Each runs the
# real binary (hfgrid_add_test ... CLI).
hfgrid_add_test(hfgrid_cli_tests SOURCES test_cli.cpp CLI
  LIBS hfgrid::core SuiteSparse::CHOLMOD nlohmann_json::nlohmann_json
  DEFINES HFGRID_HAVE_EMULATOR=$<BOOL:${HFGRID_WITH_SUNDIALS}> HFGRID_HAVE_COSIM=$<BOOL:${HFGRID_WITH_COSIM}>
          HFGRID_HAVE_MPI=$<BOOL:${HFGRID_WITH_MPI}>)
# hfgrid arm: paths checked with forward kinematics and the workcell image
hfgrid_add_test(hfgrid_cli_arm_tests SOURCES test_cli_arm.cpp CLI LIBS nlohmann_json::nlohmann_json)
if(HFGRID_WITH_COSIM)
# hfgrid sweep: bad configs, resume after SIGKILL (the sweep library for the cosim test's
# independent bound: the runs' grids and DC fields). Label tsan: `make test TSAN=1` runs the
# worker pool and the CSV sink of these under ThreadSanitizer.
hfgrid_add_test(hfgrid_cli_sweep_tests SOURCES test_cli_sweep.cpp CLI LIBS hfgrid::sweep hfgrid::emulator
  LABELS tsan TIMEOUT 180)
# hfgrid cosim and plan --backend chip (each chip run is its own process)
hfgrid_add_test(hfgrid_cli_chip_tests SOURCES test_cli_chip.cpp CLI LIBS hfgrid::core nlohmann_json::nlohmann_json
  LABELS chip)
# hfgrid react --backend chip (paths and fields checked against the maps and CHOLMOD)
hfgrid_add_test(hfgrid_cli_react_chip_tests SOURCES test_cli_react_chip.cpp CLI
  LIBS hfgrid::core nlohmann_json::nlohmann_json LABELS chip TIMEOUT 300)
endif()
