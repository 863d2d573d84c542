# hfgrid::rtl_interface — the register map and the host-facing bus interface alone: plain C++,
# no SystemC, for the host driver.
add_library(hfgrid_rtl_interface INTERFACE)
add_library(hfgrid::rtl_interface ALIAS hfgrid_rtl_interface)
set_target_properties(hfgrid_rtl_interface PROPERTIES EXPORT_NAME rtl_interface)
target_include_directories(hfgrid_rtl_interface INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)

# hfgrid::rtl — the chip's digital part in SystemC (synthesizable subset). Depends on nothing of
# ours except the cell-code table and the register map above.
hfgrid_add_library(rtl SYSTEMC
  SOURCES
    src/apb_slave.cpp
    src/settle_timer.cpp
    src/chip_16x16.cpp
    src/chip_64x64.cpp
    src/chip_100x100.cpp
    src/chip_128x128.cpp
    src/chip_256x256.cpp
  PUBLIC hfgrid::cell_codes hfgrid::rtl_interface)
install(TARGETS hfgrid_rtl_interface EXPORT hfgridTargets)
