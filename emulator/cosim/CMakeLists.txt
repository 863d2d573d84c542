# hfgrid::cosim — the mixed-signal co-simulation: the analog core (the emulator's RC array and the
# analog half of the SAR ADC, in SystemC) attached to the rtl chip, and the emulated chip with its
# APB bus transport (hfgrid::rtl::BusInterface). docs/cosim.md.
add_library(hfgrid_cosim
  src/dac_mapping.cpp
  src/analog_engine.cpp
  src/apb_transport.cpp
  src/emulated_chip.cpp)
add_library(hfgrid::cosim ALIAS hfgrid_cosim)
set_target_properties(hfgrid_cosim PROPERTIES EXPORT_NAME cosim OUTPUT_NAME hfgrid_cosim)
hfgrid_target_warnings(hfgrid_cosim)
hfgrid_systemc_target(hfgrid_cosim)
target_include_directories(hfgrid_cosim PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(hfgrid_cosim PUBLIC hfgrid::emulator hfgrid::rtl hfgrid::core)
# libsystemc.so's main() references sc_main; src/emulated_chip.cpp defines a weak one for programs
# that drive SystemC through EmulatedChip. Make every consumer pull it from this static library,
# also a program that uses only the analog engine (else the link fails whenever libsystemc.so
# stays on the link line, e.g. in the sanitizer build); a program's own sc_main still wins.
target_link_options(hfgrid_cosim INTERFACE "LINKER:--undefined=sc_main")

install(TARGETS hfgrid_cosim EXPORT hfgridTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
