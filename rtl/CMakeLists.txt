# hfgrid::rtl_interface — the register map and the host-facing bus interface alone: plain C++,
# no SystemC, for the host driver.
add_library(hfgrid_rtl_interface INTERFACE)
add_library(hfgrid::rtl_interface ALIAS hfgrid_rtl_interface)
set_target_properties(hfgrid_rtl_interface PROPERTIES EXPORT_NAME rtl_interface)
target_include_directories(hfgrid_rtl_interface INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)

# hfgrid::rtl — the chip's digital part in SystemC (synthesizable subset), its register map and
# the host-facing bus interface. Depends on nothing of ours except the cell-code table.
add_library(hfgrid_rtl)
add_library(hfgrid::rtl ALIAS hfgrid_rtl)
set_target_properties(hfgrid_rtl PROPERTIES EXPORT_NAME rtl OUTPUT_NAME hfgrid_rtl)
hfgrid_target_warnings(hfgrid_rtl)
hfgrid_systemc_target(hfgrid_rtl)

target_sources(hfgrid_rtl PRIVATE
  src/apb_slave.cpp
  src/settle_timer.cpp
  src/chip_16x16.cpp
  src/chip_64x64.cpp)

target_include_directories(hfgrid_rtl PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(hfgrid_rtl PUBLIC hfgrid::cell_codes hfgrid::rtl_interface)

install(TARGETS hfgrid_rtl_interface hfgrid_rtl EXPORT hfgridTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
