# The Python module hfgrid (docs/python.md): a package hfgrid/ holding the extension _hfgrid (the
# bindings of the library calls host/app makes), __init__.py, the stubs __init__.pyi and py.typed
# (PEP 561). Built into build/python/hfgrid, so PYTHONPATH=build/python imports it; installed under
# <prefix>/${HFGRID_PYTHON_INSTALL_DIR}, Debian's relative layout, so PYTHONPATH=<prefix>/lib/python3/dist-packages
# imports a prefix install. The optional parts are compiled in where their components are built.
set(HFGRID_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
  "Where cmake --install puts the Python package hfgrid, relative to the prefix")

set(_sources src/module.cpp src/common.cpp src/bind_maps.cpp src/bind_solve.cpp src/bind_planner.cpp src/bind_arm.cpp)
set(_libs hfgrid::core hfgrid::planner hfgrid::arm)
if(HFGRID_WITH_SUNDIALS)
  list(APPEND _sources src/bind_emulator.cpp src/bind_sweep.cpp)
  list(APPEND _libs hfgrid::emulator hfgrid::sweep)
endif()
if(HFGRID_WITH_COSIM)
  list(APPEND _sources src/bind_chip.cpp)
  list(APPEND _libs hfgrid::chip hfgrid::chip_emulated)
endif()

# NO_EXTRAS: no link-time optimisation or stripping of pybind11's own; the module is built like the
# libraries it calls (and the sanitizer builds instrument it like them).
pybind11_add_module(hfgrid_python MODULE NO_EXTRAS ${_sources})
set(_pkg_dir ${PROJECT_BINARY_DIR}/python/hfgrid)
# RUNPATH of the module: from <prefix>/<install dir>/hfgrid to <prefix>/<libdir>, where
# libhfgrid_*.so live, and from the build tree's python/hfgrid to its lib/ (one RUNPATH for both,
# hfgrid_runpath: the second entry names no folder of an install, the first none of the tree).
file(RELATIVE_PATH _to_lib "/${HFGRID_PYTHON_INSTALL_DIR}/hfgrid" "/${CMAKE_INSTALL_LIBDIR}")
file(RELATIVE_PATH _build_to_lib "${PROJECT_BINARY_DIR}/python/hfgrid" "${PROJECT_BINARY_DIR}/lib")
file(RELATIVE_PATH _to_bin "/${HFGRID_PYTHON_INSTALL_DIR}/hfgrid" "/${CMAKE_INSTALL_BINDIR}")
file(RELATIVE_PATH _build_to_bin "${_pkg_dir}" "${PROJECT_BINARY_DIR}/bin")
set_target_properties(hfgrid_python PROPERTIES OUTPUT_NAME _hfgrid LIBRARY_OUTPUT_DIRECTORY ${_pkg_dir}
  INSTALL_RPATH "$ORIGIN/${_to_lib};$ORIGIN/${_build_to_lib}")
hfgrid_runpath(hfgrid_python)
hfgrid_target_warnings(hfgrid_python)
# The hfgrid executable beside the module (the co-simulated sweep runs start it, sweep_on_chip.h):
# the install's bin/ and the build tree's bin/, relative to the module's folder.
target_compile_definitions(hfgrid_python PRIVATE HFGRID_VERSION="${PROJECT_VERSION}"
  HFGRID_HAVE_EMULATOR=$<BOOL:${HFGRID_WITH_SUNDIALS}> HFGRID_HAVE_COSIM=$<BOOL:${HFGRID_WITH_COSIM}>
  HFGRID_PY_INSTALL_TO_BIN="${_to_bin}" HFGRID_PY_BUILD_TO_BIN="${_build_to_bin}")
target_link_libraries(hfgrid_python PRIVATE ${_libs})

set(_py_files __init__.py __init__.pyi py.typed)
foreach(f IN LISTS _py_files)
  configure_file(hfgrid/${f} ${_pkg_dir}/${f} COPYONLY)
  install(FILES hfgrid/${f} DESTINATION ${HFGRID_PYTHON_INSTALL_DIR}/hfgrid)
endforeach()
install(TARGETS hfgrid_python LIBRARY DESTINATION ${HFGRID_PYTHON_INSTALL_DIR}/hfgrid)

# pytest under ctest (label python), one ctest test per file so that ctest -j spreads them. The
# tests import the module from the build tree and run the built CLI (HFGRID_BIN).
if(HFGRID_BUILD_TESTS)
  set(_env "PYTHONPATH=${PROJECT_BINARY_DIR}/python;HFGRID_BIN=$<TARGET_FILE:hfgrid_cli>;HFGRID_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
  if(HFGRID_SANITIZE)
    # An instrumented module in an uninstrumented interpreter: ASan's runtime must be the first
    # library loaded (LD_PRELOAD); the interpreter's own allocations at exit are not ours to leak-check.
    # libstdc++ too: the interpreter does not link it, and ASan's __cxa_throw interceptor needs the
    # real one at start-up ("real___cxa_throw != 0").
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so OUTPUT_VARIABLE _asan
                    OUTPUT_STRIP_TRAILING_WHITESPACE)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so OUTPUT_VARIABLE _stdcxx
                    OUTPUT_STRIP_TRAILING_WHITESPACE)
    list(APPEND _env "LD_PRELOAD=${_asan}:${_stdcxx}" "ASAN_OPTIONS=detect_leaks=0:abort_on_error=0")
  endif()
  set(_tests maps solve planner arm emulator chip sweep errors stubs gil)
  foreach(t IN LISTS _tests)
    add_test(NAME python.${t}
      COMMAND ${Python3_EXECUTABLE} -m pytest ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_${t}.py -q -p no:cacheprovider)
    set_tests_properties(python.${t} PROPERTIES LABELS python TIMEOUT 120
      ENVIRONMENT "${_env}")
  endforeach()
endif()
