# hfgrid::chip — the host side of the chip: the driver, the settle bound, maps on the array, the
# chip's field as a planning field, scenarios and the chip-backed reactive field. It reaches the
# chip only through hfgrid::rtl_interface (BusInterface, ChipIrq, the register map): no SystemC,
# no SUNDIALS. docs/chip-driver.md.
hfgrid_add_library(chip
  SOURCES
    src/driver.cpp
    src/settle.cpp
    src/array_map.cpp
    src/field_source.cpp
    src/scenarios.cpp
    src/react_field.cpp
    src/plan.cpp
    src/complete.cpp
  PUBLIC hfgrid::planner hfgrid::react hfgrid::rtl_interface
  PRIVATE Eigen3::Eigen)
