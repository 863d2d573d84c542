# hfgrid::chip_emulated — the host's chip on the emulated chip: the chip session (the
# co-simulated EmulatedChip with the host driver and field source, and its analog datasheet), the
# `hfgrid cosim` run as a library call, and the co-simulated sweep runs (one chip per child
# process). Above hfgrid::chip and hfgrid::cosim, so that a user of the driver alone needs neither
# SystemC nor SUNDIALS (docs/architecture.md).
hfgrid_add_library(chip_emulated
  SOURCES
    src/emulated_session.cpp
    src/cosim_run.cpp
    src/sweep_on_chip.cpp
  PUBLIC hfgrid::chip hfgrid::cosim hfgrid::sweep
  PRIVATE nlohmann_json::nlohmann_json)
