# Private headers stay private (cmake/CorridorHeaders.cmake): with the include directories a library
# above the renderer and io gets, a file including one of their private headers does not compile.
# Each probe is a tiny object library left out of `all`; its test builds it in this build tree and
# passes only when the build fails because the header is not found ("<header>: No such file"), while a
# control probe of public headers with the same include directories builds (exit 0), so a probe cannot
# pass for a broken setup. Label "cli"; the probes share the build tree, so they run one at a time.
set(CORRIDOR_HEADER_PROBES ${CMAKE_CURRENT_BINARY_DIR}/header_probes)
# corridor_header_probe(NAME CONSUMER EXPECT header...): EXPECT is "missing" (the first header must
# not be found) or "builds".
function(corridor_header_probe name consumer expect)
  set(content "")
  foreach(header IN LISTS ARGN)
    string(APPEND content "#include \"${header}\"\n")
  endforeach()
  file(CONFIGURE OUTPUT ${CORRIDOR_HEADER_PROBES}/${name}.cpp CONTENT "${content}")
  add_library(corridor_header_probe_${name} OBJECT EXCLUDE_FROM_ALL ${CORRIDOR_HEADER_PROBES}/${name}.cpp)
  target_link_libraries(corridor_header_probe_${name} PRIVATE ${consumer})
  add_test(NAME cli.header_probe_${name}
    COMMAND sh -c "\"$0\" --build \"$1\" --target \"$2\" 2>&1; echo \"probe build exit $?\"" ${CMAKE_COMMAND}
    ${PROJECT_BINARY_DIR} corridor_header_probe_${name})
  if(expect STREQUAL "missing")
    list(GET ARGN 0 header)
    get_filename_component(header_name ${header} NAME)
    string(REPLACE "." "\\." header_name ${header_name})
    set(regex "${header_name}: No such file or directory.*probe build exit [1-9][0-9]*\n")
  else()
    set(regex "probe build exit 0\n")
  endif()
  set_tests_properties(cli.header_probe_${name} PROPERTIES LABELS "cli" RESOURCE_LOCK corridor_build_tree
    TIMEOUT 120 PASS_REGULAR_EXPRESSION "${regex}")
endfunction()

corridor_header_probe(app_ray_kernels corridor_app_core missing renderer/ray_kernels.h)
corridor_header_probe(app_volume_readers corridor_app_core missing io/volume_readers.h)
corridor_header_probe(app_public corridor_app_core builds renderer/renderer.h renderer/packet_target.h
  io/volume_io.h io/scene/scene_source.h app/commands.h)
if(TARGET corridor_ui)
  corridor_header_probe(ui_ray_kernels corridor_ui missing renderer/ray_kernels.h)
  corridor_header_probe(ui_public corridor_ui builds renderer/renderer.h io/volume_io.h ui/viewer_app.h)
endif()
