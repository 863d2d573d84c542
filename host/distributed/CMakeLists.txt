# hfgrid::distributed — the Laplace systems of hfgrid::core solved across MPI ranks with hypre
# (struct PFMG-PCG up to 3-D, IJ BoomerAMG-PCG for any dimension). See docs/scale-out.md.
# MPI and hypre are found by the top CMakeLists.txt (HFGRID_WITH_MPI).
hfgrid_add_library(distributed
  SOURCES
    src/mpi_session.cpp
    src/consensus.cpp
    src/block_partition.cpp
    src/local_block.cpp
    src/halo_exchange.cpp
    src/distributed_system.cpp
    src/hypre_solver.cpp
    src/distributed_field.cpp
    src/parallel_npy.cpp
  PUBLIC hfgrid::core MPI::MPI_CXX
  PRIVATE HYPRE::HYPRE)
