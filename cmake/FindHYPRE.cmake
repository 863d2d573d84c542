# FindHYPRE: Debian's libhypre-dev (2.26) ships no CMake config, so this small module finds it.
# hypre is built against MPI (OpenMPI on Debian): its headers include mpi.h and its library
# needs libmpi, so HYPRE::HYPRE carries MPI::MPI_C and MPI::MPI_CXX.
# Imported target: HYPRE::HYPRE. Result variables: HYPRE_FOUND, HYPRE_INCLUDE_DIR, HYPRE_LIBRARY.
include(FindPackageHandleStandardArgs)

find_package(MPI QUIET COMPONENTS C CXX)
find_path(HYPRE_INCLUDE_DIR NAMES HYPRE_struct_ls.h PATH_SUFFIXES hypre)
find_library(HYPRE_LIBRARY NAMES HYPRE)

find_package_handle_standard_args(HYPRE REQUIRED_VARS HYPRE_LIBRARY HYPRE_INCLUDE_DIR MPI_C_FOUND MPI_CXX_FOUND)

if(HYPRE_FOUND AND NOT TARGET HYPRE::HYPRE)
  add_library(HYPRE::HYPRE UNKNOWN IMPORTED)
  set_target_properties(HYPRE::HYPRE PROPERTIES
    IMPORTED_LOCATION "${HYPRE_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${HYPRE_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "MPI::MPI_C;MPI::MPI_CXX")
endif()
mark_as_advanced(HYPRE_INCLUDE_DIR HYPRE_LIBRARY)
