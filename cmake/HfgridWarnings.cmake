# hfgrid_target_warnings(<target>): the project's warning set, applied per target.
function(hfgrid_target_warnings target)
  target_compile_options(${target} PRIVATE
    -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast -Wcast-align
    -Woverloaded-virtual -Wimplicit-fallthrough -Wno-unknown-pragmas
    # GCC 12 reports some std::string concatenations as -Wrestrict (GCC bug 105651): a false positive.
    $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
endfunction()

# hfgrid_systemc_target(<target>): Debian's libsystemc is built as C++17; every target that
# includes SystemC must say so, or linking fails on sc_api_version_2_3_4_cxx202002L.
function(hfgrid_systemc_target target)
  target_compile_definitions(${target} PUBLIC SC_CPLUSPLUS=201703L)
  target_link_libraries(${target} PUBLIC PkgConfig::SystemC)
endfunction()
