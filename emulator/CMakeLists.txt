# hfgrid::emulator — the chip's analog array: the RC network, SUNDIALS CVODE + KLU (or PCG / FGMRES
# preconditioned by a grid multigrid W-cycle), the DC operating point and the SPICE export.
add_library(hfgrid_emulator
  src/process.cpp
  src/network.cpp
  src/stencil_system.cpp
  src/linear_stencil.cpp
  src/fast_vector_ops.cpp
  src/grid_preconditioner.cpp
  src/dc_operating_point.cpp
  src/emulator.cpp
  src/spice_export.cpp)
add_library(hfgrid::emulator ALIAS hfgrid_emulator)
set_target_properties(hfgrid_emulator PROPERTIES EXPORT_NAME emulator OUTPUT_NAME hfgrid_emulator)
hfgrid_target_warnings(hfgrid_emulator)
target_include_directories(hfgrid_emulator PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(hfgrid_emulator
  PUBLIC hfgrid::core
  PRIVATE SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared SUNDIALS::nvecopenmp_shared
          SUNDIALS::sunmatrixsparse_shared SUNDIALS::sunlinsolklu_shared SUNDIALS::sunlinsolspfgmr_shared
          SUNDIALS::sunlinsolpcg_shared SuiteSparse::KLU OpenMP::OpenMP_CXX)
# sunlinsol_klu.h includes <klu.h> from SuiteSparse's include directory.
target_include_directories(hfgrid_emulator PRIVATE ${SuiteSparse_INCLUDE_DIR})

install(TARGETS hfgrid_emulator EXPORT hfgridTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
add_subdirectory(cosim)
