# hfgrid::sweep — settling-time and resolution sweeps of the emulated analog array
# (docs/sweeps.md): config expansion, one measured run, the resumable CSV, the parallel driver,
# gnuplot plots. The co-simulated (ADC-in-the-loop) runs live in hfgrid::chip_emulated.
hfgrid_add_library(sweep
  SOURCES
    src/sweep_config.cpp
    src/sweep_json.cpp
    src/sweep_keys.cpp
    src/sweep_maps.cpp
    src/sweep_sections.cpp
    src/sweep_run.cpp
    src/sweep_csv.cpp
    src/sweep_driver.cpp
    src/sweep_plots.cpp
    src/plot_spec.cpp
  PUBLIC hfgrid::core hfgrid::emulator
  PRIVATE nlohmann_json::nlohmann_json hfgrid::openmp hfgrid::rtl_interface)
