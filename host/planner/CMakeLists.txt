# hfgrid::planner — the complete wide-range field (docs/planner.md), streamlines and path queries
# on any grid of hfgrid::core.
hfgrid_add_library(planner
  SOURCES
    src/map_factor.cpp
    src/wide_cholesky.cpp
    src/wide_field.cpp
    src/wide_multigrid.cpp
    src/planning_field.cpp
    src/streamline.cpp
    src/planner.cpp
    src/scenario_runner.cpp
    src/path_check.cpp
    src/plan_request.cpp
    src/plan_picture.cpp
  PUBLIC hfgrid::core
  # CHOLMOD and CAMD are loaded on first use (hfgrid/core/suitesparse_library.h); OpenMP for the
  # per-thread team sizes of hfgrid/core/parallel_for.h (ThreadLimit)
  PRIVATE SuiteSparse::headers hfgrid::openmp)
