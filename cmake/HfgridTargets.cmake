# The per-target boilerplate of hfgrid's libraries and tests in one place.
include(CMakeParseArguments)

# hfgrid_runpath(<target>): the target's RUNPATH in the build tree is its INSTALL_RPATH (relative
#   to $ORIGIN, which holds there too: libraries and modules in lib/, the executable in bin/) with
#   the folders of the libraries it links from outside the tree and the system's. Otherwise CMake
#   links an installed target with its build-tree RUNPATH padded by empty entries, to make room
#   for the install one (cmComputeLinkInformation::GetRPathString: a trailing ':' and one more per
#   missing character), and ld.so reads an empty entry as the current folder (ld.so(8)): every
#   program of the build tree then looked for its libraries in the folder it was started from,
#   libhfgrid_core's dependencies seven times over.
function(hfgrid_runpath target)
  set_target_properties(${target} PROPERTIES BUILD_WITH_INSTALL_RPATH ON INSTALL_RPATH_USE_LINK_PATH ON)
endfunction()

# hfgrid_add_library(<name> [SYSTEMC] SOURCES ... [PUBLIC ...] [PRIVATE ...])
#   A shared library hfgrid_<name> (libhfgrid_<name>.so.<major.minor>) with the alias hfgrid::<name>
#   (export name <name>), its headers in <folder>/include (BUILD_INTERFACE) or the install include
#   dir, the project's warning set, and the install rules of its own export set
#   hfgrid-<name>-targets, which hfgridConfig.cmake loads per requested component (hfgrid_package.cmake).
#   SYSTEMC: compiled against SystemC (hfgrid_systemc_target).
function(hfgrid_add_library name)
  cmake_parse_arguments(A "SYSTEMC" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  set(t hfgrid_${name})
  add_library(${t} SHARED ${A_SOURCES})
  add_library(hfgrid::${name} ALIAS ${t})
  set_target_properties(${t} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME ${t}
    VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
    LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib INSTALL_RPATH "$ORIGIN")
  hfgrid_runpath(${t})
  hfgrid_target_warnings(${t})
  # Calls inside one library are not interposed (GCC -fno-semantic-interposition): the compiler
  # inlines and calls them directly as in a static library; symbols stay exported for the tests.
  target_compile_options(${t} PRIVATE -fno-semantic-interposition)
  if(A_SYSTEMC)
    hfgrid_systemc_target(${t})
  endif()
  target_include_directories(${t} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${t} PUBLIC ${A_PUBLIC} PRIVATE ${A_PRIVATE})
  hfgrid_install_component(${name} ${t})
endfunction()

# hfgrid_add_library_variant(<name> <variant> FOLDER <dir> OPTIONS <flag>...)
#   hfgrid_<name>_<variant>: the library hfgrid_<name> as it stands when this is called (its
#   sources, compile options and definitions, include folders, links, file name and version)
#   compiled once more with OPTIONS added, into lib/<dir>/ of the build tree and of the install
#   tree (no export set and no namelink: only the dynamic loader looks for it there). Call it after
#   the library's last target_* call. The library depends on its variant, so whatever builds the
#   one builds the other and the loader never finds a stale variant beside a new library.
function(hfgrid_add_library_variant name variant)
  cmake_parse_arguments(A "" "FOLDER" "OPTIONS" ${ARGN})
  set(base hfgrid_${name})
  set(t ${base}_${variant})
  get_target_property(sources ${base} SOURCES)
  add_library(${t} SHARED ${sources})
  foreach(p COMPILE_OPTIONS COMPILE_DEFINITIONS INCLUDE_DIRECTORIES LINK_LIBRARIES OUTPUT_NAME VERSION SOVERSION)
    get_target_property(v ${base} ${p})
    if(v)
      set_property(TARGET ${t} PROPERTY ${p} "${v}")
    endif()
  endforeach()
  set_target_properties(${t} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib/${A_FOLDER})
  target_compile_options(${t} PRIVATE ${A_OPTIONS})
  add_dependencies(${base} ${t})
  install(TARGETS ${t} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/${A_FOLDER} NAMELINK_SKIP)
endfunction()

# hfgrid_install_component(<name> <target>): installs <target> (and the headers of the current
# folder's include/) in the export set hfgrid-<name>-targets and records the component, so that
# hfgrid_package.cmake writes its targets file and its dependencies into hfgridConfig.cmake.
function(hfgrid_install_component name target)
  install(TARGETS ${target} EXPORT hfgrid-${name}-targets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(EXPORT hfgrid-${name}-targets NAMESPACE hfgrid:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hfgrid)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/include)
    install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endif()
  set_property(GLOBAL APPEND PROPERTY HFGRID_INSTALLED_COMPONENTS ${name})
endfunction()

# hfgrid_add_test(<target> SOURCES ... LIBS ... [CLI] [DEFINES ...] [LABELS ...] [TIMEOUT s] [NO_MAIN])
#   A GoogleTest executable linked to LIBS and gtest_main (NO_MAIN: gtest only), discovered into
#   ctest. CLI: the test runs the built `hfgrid` binary (HFGRID_BIN, HFGRID_SOURCE_DIR defined and
#   the CLI built first). Every test gets HFGRID_MOVINGAI_DIR, the shared street maps
#   (../shared/data/maps/movingai beside the checkout), and HFGRID_DOCS_DATA_DIR.
function(hfgrid_add_test target)
  cmake_parse_arguments(A "CLI;NO_MAIN" "TIMEOUT" "SOURCES;LIBS;DEFINES;LABELS" ${ARGN})
  add_executable(${target} ${A_SOURCES})
  hfgrid_target_warnings(${target})
  if(A_NO_MAIN)
    target_link_libraries(${target} PRIVATE ${A_LIBS} GTest::gtest)
  else()
    target_link_libraries(${target} PRIVATE ${A_LIBS} GTest::gtest_main)
  endif()
  target_compile_definitions(${target} PRIVATE ${A_DEFINES}
    HFGRID_MOVINGAI_DIR="${PROJECT_SOURCE_DIR}/../shared/data/maps/movingai"
    HFGRID_DOCS_DATA_DIR="${PROJECT_SOURCE_DIR}/docs/data")
  if(A_CLI)
    target_compile_definitions(${target} PRIVATE HFGRID_BIN="$<TARGET_FILE:hfgrid_cli>"
      HFGRID_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    add_dependencies(${target} hfgrid_cli)
  endif()
  set(props "")
  if(A_LABELS)
    list(APPEND props LABELS "${A_LABELS}")
  endif()
  if(A_TIMEOUT)
    list(APPEND props TIMEOUT ${A_TIMEOUT})
  endif()
  if(props)
    gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES ${props})
  else()
    gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

# hfgrid_add_benchmark(<target> SOURCES ... LIBS ...): a Google Benchmark executable.
function(hfgrid_add_benchmark target)
  cmake_parse_arguments(A "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${target} ${A_SOURCES})
  hfgrid_target_warnings(${target})
  target_link_libraries(${target} PRIVATE ${A_LIBS} benchmark::benchmark)
  target_compile_definitions(${target} PRIVATE
    HFGRID_MOVINGAI_DIR="${PROJECT_SOURCE_DIR}/../shared/data/maps/movingai")
endfunction()
