# hfgrid::rtl_interface — the register map and the host-facing bus interface alone: plain C++,
# no SystemC, for the host driver (built in every configuration).
add_library(hfgrid_rtl_interface INTERFACE)
add_library(hfgrid::rtl_interface ALIAS hfgrid_rtl_interface)
set_target_properties(hfgrid_rtl_interface PROPERTIES EXPORT_NAME rtl_interface)
target_include_directories(hfgrid_rtl_interface INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
install(TARGETS hfgrid_rtl_interface EXPORT hfgrid-rtl_interface-targets)
install(EXPORT hfgrid-rtl_interface-targets NAMESPACE hfgrid:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hfgrid)
set_property(GLOBAL APPEND PROPERTY HFGRID_INSTALLED_COMPONENTS rtl_interface)
# Its headers (the rest of include/ is the SystemC chip, installed with hfgrid::rtl).
install(FILES include/hfgrid/rtl/bus_interface.h include/hfgrid/rtl/register_map.h include/hfgrid/rtl/cell_codes.h
  include/hfgrid/rtl/built_chips.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hfgrid/rtl)

if(NOT HFGRID_WITH_SYSTEMC)
  return()
endif()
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
