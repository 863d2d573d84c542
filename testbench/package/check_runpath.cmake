# The RUNPATH of every program and library of the build tree names folders only: no empty entry,
# which ld.so reads as the current folder (ld.so(8), "DT_RUNPATH"), so that a program started in
# a folder holding a libc.so.6 or a libhfgrid_core.so would load it. Reads the dynamic section with
# objdump -p (binutils, as FindSuiteSparse does). -DOBJDUMP=... -DFILES=<a;b;...>
foreach(f IN LISTS FILES)
  if(NOT EXISTS "${f}")
    message(FATAL_ERROR "check_runpath: ${f} does not exist")
  endif()
  execute_process(COMMAND ${OBJDUMP} -p ${f} OUTPUT_VARIABLE dump RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "check_runpath: '${OBJDUMP} -p ${f}' failed: ${err}")
  endif()
  string(REGEX MATCHALL "(RUNPATH|RPATH) +[^\n]*" entries "${dump}")
  foreach(e IN LISTS entries)
    string(REGEX REPLACE "^(RUNPATH|RPATH) +" "" path "${e}")
    string(STRIP "${path}" path)
    if(path STREQUAL "" OR path MATCHES "^:" OR path MATCHES ":$" OR path MATCHES "::")
      message(FATAL_ERROR "check_runpath: ${f} has an empty entry in \"${e}\" "
                          "(the loader reads it as the current folder)")
    endif()
    message(STATUS "${f}: ${path}")
  endforeach()
endforeach()
