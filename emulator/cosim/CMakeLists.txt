# hfgrid::cosim — the mixed-signal co-simulation: the analog core (the emulator's RC array and the
# analog half of the SAR ADC, in SystemC) attached to the rtl chip, the emulated chip with its
# APB bus transport (hfgrid::rtl::BusInterface, hfgrid::rtl::ChipIrq), and its TLM-2.0 target
# socket (TlmChip; TLM-2.0 is part of SystemC's library). docs/cosim.md.
hfgrid_add_library(cosim SYSTEMC
  SOURCES
    src/dac_mapping.cpp
    src/analog_engine.cpp
    src/apb_transport.cpp
    src/tlm_apb_bridge.cpp
    src/tlm_host_initiator.cpp
    src/tlm_chip.cpp
    src/emulated_chip.cpp
    src/emulated_chip_16.cpp
    src/emulated_chip_64.cpp
    src/emulated_chip_100.cpp
    src/emulated_chip_128.cpp
    src/emulated_chip_256.cpp
  PUBLIC hfgrid::emulator hfgrid::rtl hfgrid::core)
# libsystemc.so's main() references sc_main; src/emulated_chip.cpp defines a weak one for programs
# that drive SystemC through EmulatedChip. Make every consumer pull it from this static library,
# also a program that uses only the analog engine (else the link fails whenever libsystemc.so
# stays on the link line, e.g. in the sanitizer build); a program's own sc_main still wins.
target_link_options(hfgrid_cosim INTERFACE "LINKER:--undefined=sc_main")
