# The installable package (docs/packaging.md): hfgridConfig.cmake with one component per library,
# hfgridConfigVersion.cmake, and hfgrid.pc. Included at the end of the top CMakeLists.txt, when
# every library exists, so the components' dependencies are read from the targets themselves
# (their INTERFACE_LINK_LIBRARIES) and cannot drift from what the libraries link.
include(CMakePackageConfigHelpers)

# The find call a consumer needs for each external target a library's interface names. A library
# that gains a public dependency not in this table fails the configure here, not in a user's build.
set(_hfgrid_find_Eigen3::Eigen "find_dependency(Eigen3 3.4 NO_MODULE)")
set(_hfgrid_find_nlohmann_json::nlohmann_json "find_dependency(nlohmann_json 3)")
set(_hfgrid_find_MPI::MPI_CXX "find_dependency(MPI COMPONENTS CXX)")
set(_hfgrid_find_PkgConfig::SystemC "_hfgrid_find_systemc()")

get_property(_components GLOBAL PROPERTY HFGRID_INSTALLED_COMPONENTS)
set(_table "")
foreach(_c IN LISTS _components)
  get_target_property(_libs hfgrid_${_c} INTERFACE_LINK_LIBRARIES)
  set(_deps "")
  set(_finds "")
  foreach(_l IN LISTS _libs)
    if(NOT _l OR _l MATCHES "^\\$<LINK_ONLY:")
      continue()
    elseif(_l MATCHES "^hfgrid::(.+)$")
      list(APPEND _deps ${CMAKE_MATCH_1})
    elseif(DEFINED _hfgrid_find_${_l})
      list(APPEND _finds "${_l}")
    else()
      message(FATAL_ERROR "hfgrid::${_c} names ${_l} in its interface: add the find call a consumer needs "
                          "to cmake/HfgridPackage.cmake")
    endif()
  endforeach()
  string(APPEND _table "set(_hfgrid_deps_${_c} \"${_deps}\")\nset(_hfgrid_ext_${_c} \"${_finds}\")\n")
endforeach()
set(HFGRID_PACKAGE_COMPONENTS "${_components}")
set(HFGRID_PACKAGE_TABLE "${_table}")
set(_finds_code "")
foreach(_t Eigen3::Eigen nlohmann_json::nlohmann_json MPI::MPI_CXX PkgConfig::SystemC)
  string(APPEND _finds_code "    elseif(_e STREQUAL \"${_t}\")\n      ${_hfgrid_find_${_t}}\n")
endforeach()
set(HFGRID_PACKAGE_FINDS "${_finds_code}")

set(_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/hfgrid)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/package/hfgridConfig.cmake.in
  ${PROJECT_BINARY_DIR}/package/hfgridConfig.cmake INSTALL_DESTINATION ${_cmake_dir})
# 0.x: a minor release may change the interface, so only the same major.minor is compatible.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/package/hfgridConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/package/hfgridConfig.cmake ${PROJECT_BINARY_DIR}/package/hfgridConfigVersion.cmake
  DESTINATION ${_cmake_dir})

# hfgrid.pc: the libraries every configuration builds (core, planner, arm, react, chip); the
# optional ones are reached through CMake's components. ${pcfiledir} keeps it relocatable.
configure_file(${PROJECT_SOURCE_DIR}/cmake/package/hfgrid.pc.in ${PROJECT_BINARY_DIR}/package/hfgrid.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/package/hfgrid.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
