# Optional components (docs/packaging.md). Each HFGRID_WITH_<X> is a cache string AUTO|ON|OFF:
#   AUTO  build the component where its packages are installed (the default),
#   ON    require them: configure fails with the missing package named,
#   OFF   leave the component out.
# After hfgrid_component_resolve the variable holds ON or OFF (a normal variable over the cache
# entry), so the rest of the tree tests it with a plain if().

set(HFGRID_COMPONENT_SUMMARY "")

# hfgrid_component_option(<var> <doc>): declares the AUTO|ON|OFF cache entry. CMake's boolean
# spellings (TRUE, 1, YES, FALSE, 0, NO) are accepted as ON and OFF; anything else is refused.
function(hfgrid_component_option var doc)
  set(${var} AUTO CACHE STRING "${doc} (AUTO|ON|OFF)")
  set_property(CACHE ${var} PROPERTY STRINGS AUTO ON OFF)
  string(TOUPPER "${${var}}" v)
  if(v STREQUAL "AUTO")
    set(v AUTO)
  elseif(v MATCHES "^(ON|TRUE|YES|Y|1)$")
    set(v ON)
  elseif(v MATCHES "^(OFF|FALSE|NO|N|0)$")
    set(v OFF)
  else()
    message(FATAL_ERROR "${var}='${${var}}': must be AUTO, ON or OFF")
  endif()
  set(${var} ${v} PARENT_SCOPE)
  set_property(GLOBAL APPEND PROPERTY HFGRID_COMPONENT_VARS ${var})
  set_property(GLOBAL PROPERTY HFGRID_COMPONENT_DOC_${var} "${doc}")
  if(v STREQUAL "OFF")
    set_property(GLOBAL PROPERTY HFGRID_COMPONENT_WHY_${var} "switched off")
  endif()
endfunction()

# hfgrid_component_resolve(<var> <found-var> <needs> [<remedy>]): turns AUTO into ON when
# <found-var> is true and into OFF (with the reason in the summary) when not; ON with <found-var>
# false is a configure error that names <needs> and the remedy (default: install the packages).
function(hfgrid_component_resolve var found needs)
  set(remedy "Install it (scripts/install-deps.sh installs every package of scripts/debian-packages.txt)")
  if(ARGC GREATER 3)
    set(remedy "${ARGV3}")
  endif()
  if(${found})
    set(${var} ON PARENT_SCOPE)
    return()
  endif()
  if(${var} STREQUAL "ON")
    message(FATAL_ERROR "${var}=ON needs ${needs}, which this configuration does not have. ${remedy} or set "
                        "${var}=OFF.")
  endif()
  set(${var} OFF PARENT_SCOPE)
  set_property(GLOBAL PROPERTY HFGRID_COMPONENT_WHY_${var} "not found: ${needs}")
endfunction()

# hfgrid_component_summary(): one line per component, what is built and why not.
function(hfgrid_component_summary)
  get_property(vars GLOBAL PROPERTY HFGRID_COMPONENT_VARS)
  message(STATUS "hfgrid ${PROJECT_VERSION} components:")
  message(STATUS "  core, planner, arm, react, chip (driver)   ON (always)")
  foreach(var IN LISTS vars)
    get_property(doc GLOBAL PROPERTY HFGRID_COMPONENT_DOC_${var})
    get_property(why GLOBAL PROPERTY HFGRID_COMPONENT_WHY_${var})
    if(${var})
      message(STATUS "  ${var} ON: ${doc}")
    else()
      message(STATUS "  ${var} OFF (${why}): ${doc}")
    endif()
  endforeach()
endfunction()
