# The pieces the package checks (check_package.cmake, check_planner_only.cmake) share.

# hfgrid_require_args(<script> <folder-name> <var>...): every -D<var>= given, and WORK a folder of
# that name (the scripts empty or reuse it, so a mistyped WORK must not point anywhere else).
function(hfgrid_require_args script folder)
  foreach(v ${ARGN})
    if(NOT DEFINED ${v})
      message(FATAL_ERROR "${script}: -D${v}= is required")
    endif()
  endforeach()
  if(NOT WORK MATCHES "/${folder}$")
    message(FATAL_ERROR "${script}: WORK must be a folder named ${folder}, got ${WORK}")
  endif()
endfunction()

# step(<name> <command>...): runs the argument list (no shell); on failure stops the test with the
# command's output, else sets step_out to its stdout.
function(step name)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${name} failed (${rc}):\n${out}\n${err}")
  endif()
  message(STATUS "${name}: ok")
  set(step_out "${out}" PARENT_SCOPE)
endfunction()
