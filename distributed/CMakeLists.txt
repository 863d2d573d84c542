# hfgrid::distributed — the Laplace systems of hfgrid::core solved across MPI ranks with hypre
# (struct PFMG-PCG up to 3-D, IJ BoomerAMG-PCG for any dimension). See docs/scale-out.md.
find_package(MPI REQUIRED COMPONENTS C CXX)
find_package(HYPRE REQUIRED)

add_library(hfgrid_distributed)
add_library(hfgrid::distributed ALIAS hfgrid_distributed)
set_target_properties(hfgrid_distributed PROPERTIES EXPORT_NAME distributed OUTPUT_NAME hfgrid_distributed)
hfgrid_target_warnings(hfgrid_distributed)

target_sources(hfgrid_distributed PRIVATE
  src/mpi_session.cpp
  src/consensus.cpp
  src/block_partition.cpp
  src/local_block.cpp
  src/halo_exchange.cpp
  src/distributed_system.cpp
  src/hypre_solver.cpp
  src/distributed_field.cpp
  src/parallel_npy.cpp)

target_include_directories(hfgrid_distributed PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(hfgrid_distributed
  PUBLIC hfgrid::core MPI::MPI_CXX
  PRIVATE HYPRE::HYPRE)

install(TARGETS hfgrid_distributed EXPORT hfgridTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
