# Private headers stay private: each library exports only its public headers, under the spelling the
# code includes them by ("renderer/camera.h"), and no target has the source root as an include
# directory. corridor_headers() writes one-line forwarding headers into the build tree:
#   include/<target>/public/<path>  the PUBLIC headers: the target's PUBLIC include directory
#   include/<target>/all/<path>     the PUBLIC headers and every header next to the target's sources
#                                   (*.h in the calling CMakeLists.txt's directory): the target's
#                                   PRIVATE include directory, and that of <target>_internals, an
#                                   INTERFACE target for white-box tests and the fuzz targets
# A quoted include inside a real header is looked up next to that header first (renderer/ has no
# renderer/ subfolder) and then through the forwarders, so a public header may include only public
# headers (its own library's or its dependencies'). Headers of the same directory are visible to
# every target built from it. A new header is private until it is listed as PUBLIC.
#
# corridor_headers(<target> [PUBLIC <header>...] [SELF_INCLUDING <source>...]): paths relative to the
# project root. SELF_INCLUDING sources include themselves again by that path (Highway's
# HWY_TARGET_INCLUDE, once per instruction set): their forwarders in the private tree have no
# #pragma once.

function(_corridor_forward_header tree header)
  set(guard "#pragma once\n")
  if(ARGC GREATER 2)
    set(guard "")
  endif()
  # file(CONFIGURE) leaves an unchanged file untouched, so reconfiguring rebuilds nothing.
  file(CONFIGURE OUTPUT ${tree}/${header} CONTENT "${guard}#include \"${PROJECT_SOURCE_DIR}/${header}\"\n" @ONLY)
endfunction()

# Removes forwarders under `tree` that are not in the list named by `wanted` (a header that moved from
# public to private, or was deleted, must stop resolving).
function(_corridor_prune_tree tree wanted)
  file(GLOB_RECURSE existing RELATIVE ${tree} ${tree}/*)
  foreach(header IN LISTS existing)
    if(NOT header IN_LIST ${wanted})
      file(REMOVE ${tree}/${header})
    endif()
  endforeach()
endfunction()

function(corridor_headers target)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "PUBLIC;SELF_INCLUDING")
  if(arg_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "corridor_headers(${target}): unexpected arguments ${arg_UNPARSED_ARGUMENTS}")
  endif()
  foreach(header IN LISTS arg_PUBLIC arg_SELF_INCLUDING)
    if(NOT EXISTS ${PROJECT_SOURCE_DIR}/${header})
      message(FATAL_ERROR "corridor_headers(${target}): no header ${PROJECT_SOURCE_DIR}/${header}")
    endif()
  endforeach()
  file(GLOB own_headers CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
  set(all_headers ${arg_PUBLIC} ${own_headers})
  list(REMOVE_DUPLICATES all_headers)
  # A self-including header gets only its unguarded forwarder: writing the guarded one first would
  # change the file at every configure and rebuild everything that includes it.
  if(arg_SELF_INCLUDING)
    list(REMOVE_ITEM all_headers ${arg_SELF_INCLUDING})
  endif()

  set(root ${PROJECT_BINARY_DIR}/include/${target})
  foreach(header IN LISTS arg_PUBLIC)
    _corridor_forward_header(${root}/public ${header})
  endforeach()
  foreach(header IN LISTS all_headers)
    _corridor_forward_header(${root}/all ${header})
  endforeach()
  foreach(source IN LISTS arg_SELF_INCLUDING)
    _corridor_forward_header(${root}/all ${source} UNGUARDED)
  endforeach()
  list(APPEND all_headers ${arg_SELF_INCLUDING})
  _corridor_prune_tree(${root}/public arg_PUBLIC)
  _corridor_prune_tree(${root}/all all_headers)

  target_include_directories(${target} PRIVATE ${root}/all)
  get_target_property(type ${target} TYPE)
  if(NOT type STREQUAL "EXECUTABLE")
    target_include_directories(${target} PUBLIC ${root}/public)
    add_library(${target}_internals INTERFACE)
    target_include_directories(${target}_internals INTERFACE ${root}/all)
  endif()
endfunction()
