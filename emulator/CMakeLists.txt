# hfgrid::emulator — the chip's analog array: the RC network, SUNDIALS CVODE + KLU (or PCG / FGMRES
# preconditioned by a grid multigrid W-cycle), the DC operating point and the SPICE export.
hfgrid_add_library(emulator
  SOURCES
    src/process.cpp
    src/network.cpp
    src/stencil_system.cpp
    src/linear_stencil.cpp
    src/fast_vector_ops.cpp
    src/grid_preconditioner.cpp
    src/dc_operating_point.cpp
    src/emulator.cpp
    src/spice_export.cpp
  PUBLIC hfgrid::core
  PRIVATE SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared SUNDIALS::nvecopenmp_shared
          SUNDIALS::sunmatrixsparse_shared SUNDIALS::sunlinsolklu_shared SUNDIALS::sunlinsolspfgmr_shared
          SUNDIALS::sunlinsolpcg_shared SuiteSparse::KLU hfgrid::openmp)
# sunlinsol_klu.h includes <klu.h> from SuiteSparse's include directory.
target_include_directories(hfgrid_emulator PRIVATE ${SuiteSparse_INCLUDE_DIR})
if(HFGRID_WITH_COSIM)
  add_subdirectory(cosim)
endif()
