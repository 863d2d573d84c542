# hfgrid::arm — arm models, workspaces, conservative C-spaces and arm planning (docs/paper-figures.md).
hfgrid_add_library(arm
  SOURCES
    src/model.cpp
    src/workspace.cpp
    src/cspace.cpp
    src/plan.cpp
    src/render.cpp
    src/problem.cpp
  PUBLIC hfgrid::planner
  PRIVATE hfgrid::openmp nlohmann_json::nlohmann_json)
