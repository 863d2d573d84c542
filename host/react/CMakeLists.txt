# hfgrid::react — admittance control and reactive runs around unsensed obstacles (docs/reactive.md, §4).
hfgrid_add_library(react
  SOURCES
    src/admittance.cpp
    src/simulation.cpp
    src/render.cpp
    src/scenarios.cpp
  PUBLIC hfgrid::planner)
