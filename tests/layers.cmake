# SPDX-License-Identifier: GPL-3.0-or-later
# grainpack: realistic particle shapes and dense random packing for concrete technology.
#
# No include runs upward: a header of include/grainpack/<layer>/ includes only headers of its
# own layer or of a lower rank. Layers of equal rank are independent of each other (analysis and
# grading; packing and structure), so neither may include the other. The top-level headers
# random.hpp and detail/ are the base; a module header grainpack/<layer>.hpp belongs to its
# layer; grainpack.hpp, the umbrella, may include everything.
#
#   cmake -DINCLUDE_DIR=<dir holding grainpack/> -P tests/layers.cmake
#
# Exits with an error listing every upward include, each with file and line.

if(NOT INCLUDE_DIR)
  message(FATAL_ERROR "layers.cmake: pass -DINCLUDE_DIR=<dir holding grainpack/>")
endif()

# Rank of each layer, lower first (data flows down this list).
set(rank_base 0)
set(rank_shapes 1)
set(rank_analysis 2)
set(rank_grading 2)
set(rank_contact 3)
set(rank_dem 4)
set(rank_packing 5)
set(rank_structure 5)
set(rank_io 6)

# The layer of a path relative to INCLUDE_DIR (grainpack/<layer>/... or grainpack/<file>.hpp).
function(layer_of path out)
  if(path MATCHES "^grainpack/([A-Za-z0-9_]+)/")
    set(layer ${CMAKE_MATCH_1})
    if(layer STREQUAL "detail")
      set(layer base)
    endif()
  elseif(path STREQUAL "grainpack/grainpack.hpp")
    set(layer umbrella)
  elseif(path MATCHES "^grainpack/([A-Za-z0-9_]+)\\.hpp$")
    # A module header (grainpack/shapes.hpp) is of its layer; other top-level headers are base.
    set(layer ${CMAKE_MATCH_1})
    if(NOT DEFINED rank_${layer} OR layer STREQUAL "base")
      set(layer base)
    endif()
  elseif(path MATCHES "^grainpack/[^/]+$")
    set(layer base)
  else()
    set(layer unknown)
  endif()
  set(${out} ${layer} PARENT_SCOPE)
endfunction()

file(GLOB_RECURSE headers RELATIVE ${INCLUDE_DIR} ${INCLUDE_DIR}/grainpack/*.hpp)
list(SORT headers)
set(violations "")
set(checked 0)
foreach(header IN LISTS headers)
  layer_of(${header} from)
  if(from STREQUAL "umbrella")
    continue()
  endif()
  if(NOT DEFINED rank_${from})
    string(APPEND violations "\n  ${header}: folder '${from}' has no rank in tests/layers.cmake")
    continue()
  endif()
  math(EXPR checked "${checked} + 1")
  file(STRINGS ${INCLUDE_DIR}/${header} lines)
  set(number 0)
  foreach(line IN LISTS lines)
    math(EXPR number "${number} + 1")
    if(NOT line MATCHES "^[ \t]*#[ \t]*include[ \t]*[<\"](grainpack/[^>\"]+)[>\"]")
      continue()
    endif()
    set(target ${CMAKE_MATCH_1})
    layer_of(${target} to)
    if(to STREQUAL from)
      continue()
    endif()
    if(NOT DEFINED rank_${to})
      string(APPEND violations "\n  ${header}:${number}: includes ${target} (layer '${to}' has no rank)")
    elseif(NOT rank_${to} LESS rank_${from})
      string(APPEND violations
             "\n  ${header}:${number}: ${from}/ (rank ${rank_${from}}) includes ${target} (${to}/, rank ${rank_${to}})")
    endif()
  endforeach()
endforeach()

if(checked EQUAL 0)
  message(FATAL_ERROR "layers.cmake: no headers under ${INCLUDE_DIR}/grainpack")
endif()
if(violations)
  message(FATAL_ERROR "layers.cmake: includes that run upward or sideways:${violations}\n"
                      "Layer order: base < shapes < {analysis, grading} < contact < dem < {packing, structure} < io")
endif()
message(STATUS "layers.cmake: ${checked} headers, no include runs upward")
