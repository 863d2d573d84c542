# FindSuiteSparse: Debian's SuiteSparse 5.12 ships no CMake config, so this small module finds it.
# Components: CHOLMOD KLU (each also pulls in AMD, COLAMD, CAMD, CCOLAMD, BTF, SuiteSparse_config).
# Imported targets: SuiteSparse::CHOLMOD, SuiteSparse::KLU, SuiteSparse::config, and
# SuiteSparse::headers (the include directory alone, for code that loads CHOLMOD with dlopen).
# Variables: SuiteSparse_CHOLMOD_SONAME, SuiteSparse_CAMD_SONAME, SuiteSparse_OpenBLAS_SONAME (the
# names the dynamic loader finds them by, read from the libraries found).
# CHOLMOD is linked against OpenBLAS: supernodal factorisation is about 2x faster than with the
# reference BLAS on this project's machines.
include(FindPackageHandleStandardArgs)

find_path(SuiteSparse_INCLUDE_DIR NAMES cholmod.h PATH_SUFFIXES suitesparse)
find_library(SuiteSparse_config_LIBRARY NAMES suitesparseconfig)
find_library(SuiteSparse_OpenBLAS_LIBRARY NAMES openblas PATH_SUFFIXES openblas-pthread)

set(_ss_ok TRUE)
foreach(_lib amd camd colamd ccolamd btf cholmod klu)
  string(TOUPPER ${_lib} _LIB)
  find_library(SuiteSparse_${_LIB}_LIBRARY NAMES ${_lib})
  if(NOT SuiteSparse_${_LIB}_LIBRARY)
    set(_ss_ok FALSE)
  endif()
endforeach()

foreach(_comp ${SuiteSparse_FIND_COMPONENTS})
  if(SuiteSparse_${_comp}_LIBRARY)
    set(SuiteSparse_${_comp}_FOUND TRUE)
  endif()
endforeach()

find_package_handle_standard_args(SuiteSparse
  REQUIRED_VARS SuiteSparse_INCLUDE_DIR SuiteSparse_config_LIBRARY SuiteSparse_OpenBLAS_LIBRARY _ss_ok
  HANDLE_COMPONENTS)

# The SONAME of a shared library (objdump -p, "Dynamic Section"), for dlopen.
function(_ss_soname out lib)
  execute_process(COMMAND ${CMAKE_OBJDUMP} -p ${lib} OUTPUT_VARIABLE _dump RESULT_VARIABLE _rc ERROR_QUIET)
  string(REGEX MATCH "SONAME +([^ \n]+)" _m "${_dump}")
  if(NOT _rc EQUAL 0 OR NOT CMAKE_MATCH_1)
    message(FATAL_ERROR "FindSuiteSparse: cannot read the SONAME of ${lib} with '${CMAKE_OBJDUMP} -p'")
  endif()
  set(${out} "${CMAKE_MATCH_1}" PARENT_SCOPE)
endfunction()
if(SuiteSparse_FOUND)
  _ss_soname(SuiteSparse_CHOLMOD_SONAME "${SuiteSparse_CHOLMOD_LIBRARY}")
  _ss_soname(SuiteSparse_CAMD_SONAME "${SuiteSparse_CAMD_LIBRARY}")
  _ss_soname(SuiteSparse_OpenBLAS_SONAME "${SuiteSparse_OpenBLAS_LIBRARY}")
endif()

if(SuiteSparse_FOUND AND NOT TARGET SuiteSparse::config)
  add_library(SuiteSparse::headers INTERFACE IMPORTED)
  set_target_properties(SuiteSparse::headers PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${SuiteSparse_INCLUDE_DIR}")
  add_library(SuiteSparse::config UNKNOWN IMPORTED)
  set_target_properties(SuiteSparse::config PROPERTIES
    IMPORTED_LOCATION "${SuiteSparse_config_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${SuiteSparse_INCLUDE_DIR}")
  foreach(_lib AMD CAMD COLAMD CCOLAMD BTF)
    add_library(SuiteSparse::${_lib} UNKNOWN IMPORTED)
    set_target_properties(SuiteSparse::${_lib} PROPERTIES
      IMPORTED_LOCATION "${SuiteSparse_${_lib}_LIBRARY}"
      INTERFACE_LINK_LIBRARIES SuiteSparse::config)
  endforeach()
  add_library(SuiteSparse::CHOLMOD UNKNOWN IMPORTED)
  set_target_properties(SuiteSparse::CHOLMOD PROPERTIES
    IMPORTED_LOCATION "${SuiteSparse_CHOLMOD_LIBRARY}"
    INTERFACE_LINK_LIBRARIES "SuiteSparse::AMD;SuiteSparse::CAMD;SuiteSparse::COLAMD;SuiteSparse::CCOLAMD;${SuiteSparse_OpenBLAS_LIBRARY}")
  add_library(SuiteSparse::KLU UNKNOWN IMPORTED)
  set_target_properties(SuiteSparse::KLU PROPERTIES
    IMPORTED_LOCATION "${SuiteSparse_KLU_LIBRARY}"
    INTERFACE_LINK_LIBRARIES "SuiteSparse::AMD;SuiteSparse::COLAMD;SuiteSparse::BTF")
endif()
mark_as_advanced(SuiteSparse_INCLUDE_DIR SuiteSparse_config_LIBRARY SuiteSparse_OpenBLAS_LIBRARY)
