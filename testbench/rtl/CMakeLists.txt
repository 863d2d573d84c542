# SystemC testbenches of the chip's digital part (rtl/), and the checks that keep rtl/ in the
# synthesizable subset and docs/chip.md in step with the register map.

# Chip-level scenarios through the APB bus-functional master, on every built configuration.
add_executable(tb_chip
  tb_chip.cpp
  apb_master.cpp
  tb_util.cpp
  tb_scenarios.cpp
  tb_scenarios_bus.cpp
  tb_scenarios_array.cpp
  tb_scenarios_adc.cpp)
target_link_libraries(tb_chip PRIVATE hfgrid::rtl)
hfgrid_target_warnings(tb_chip)

# The SAR logic alone, every resolution 6..14 in one run.
add_executable(tb_sar_adc tb_sar_adc.cpp)
target_link_libraries(tb_sar_adc PRIVATE hfgrid::rtl)
hfgrid_target_warnings(tb_sar_adc)

add_executable(rtl_subset_check rtl_subset_check.cpp)
hfgrid_target_warnings(rtl_subset_check)

add_executable(regmap_doc regmap_doc.cpp)
target_link_libraries(regmap_doc PRIVATE hfgrid::rtl_interface)  # no SystemC: as the host sees it
hfgrid_target_warnings(regmap_doc)

set(_rtl_scenarios protocol reset irq bad_input cells autoinc shadow adc burst packed descent)
# Every scenario on the six small configurations and on two of the large ones (the paper's 100 x 100,
# and 256 x 256, the size of the shared street maps and the largest the 16-bit node fields allow).
set(_rtl_chips 16x16-adc8 16x16-adc10 16x16-adc12 64x64-adc8 64x64-adc10 64x64-adc12 100x100-adc10
  256x256-adc12)
foreach(_chip IN LISTS _rtl_chips)
  foreach(_scn IN LISTS _rtl_scenarios)
    add_test(NAME rtl_${_scn}_${_chip} COMMAND tb_chip --chip ${_chip} --test ${_scn})
    set_tests_properties(rtl_${_scn}_${_chip} PROPERTIES LABELS "rtl" TIMEOUT 120)
  endforeach()
endforeach()
# Parallel converters (--adcs K): the scenarios that convert, on a few K per size, K = W included
# (a whole row at once).
set(_rtl_lane_scenarios protocol bad_input adc burst packed descent)
foreach(_run IN ITEMS 16x16-adc8:4 16x16-adc12:16 64x64-adc10:8 64x64-adc12:64 100x100-adc10:100
    256x256-adc12:256)
  string(REPLACE ":" ";" _parts "${_run}")
  list(GET _parts 0 _chip)
  list(GET _parts 1 _k)
  foreach(_scn IN LISTS _rtl_lane_scenarios)
    add_test(NAME rtl_${_scn}_${_chip}_k${_k} COMMAND tb_chip --chip ${_chip} --adcs ${_k} --test ${_scn})
    set_tests_properties(rtl_${_scn}_${_chip}_k${_k} PROPERTIES LABELS "rtl" TIMEOUT 120)
  endforeach()
endforeach()
add_test(NAME rtl_bad_adcs COMMAND tb_chip --chip 100x100-adc10 --adcs 8 --test adc)
set_tests_properties(rtl_bad_adcs PROPERTIES LABELS "rtl" WILL_FAIL TRUE)
add_test(NAME rtl_sar_adc COMMAND tb_sar_adc)
add_test(NAME rtl_vcd COMMAND tb_chip --chip 16x16-adc8 --test irq --vcd ${CMAKE_CURRENT_BINARY_DIR}/rtl_irq.vcd)
add_test(NAME rtl_subset COMMAND rtl_subset_check ${PROJECT_SOURCE_DIR}/rtl)
add_test(NAME rtl_subset_detects COMMAND rtl_subset_check --expect 9 ${CMAKE_CURRENT_SOURCE_DIR}/subset_fixtures/violations.h)
add_test(NAME rtl_subset_clean COMMAND rtl_subset_check ${CMAKE_CURRENT_SOURCE_DIR}/subset_fixtures/clean.h)
add_test(NAME rtl_regmap_doc COMMAND regmap_doc --check ${PROJECT_SOURCE_DIR}/docs/chip.md)
set_tests_properties(rtl_sar_adc rtl_vcd rtl_subset rtl_subset_detects rtl_subset_clean rtl_regmap_doc
  PROPERTIES LABELS "rtl")
