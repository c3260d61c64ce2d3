# The corridor executable: one binary, one subcommand per file.

# The report's gnuplot script is the checked-in template report_plots.gp.in, compiled into the binary.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS report_plots.gp.in)
file(READ report_plots.gp.in CORRIDOR_REPORT_PLOTS_GP)
configure_file(report_plots_template.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/report_plots_template.cpp @ONLY)

add_library(corridor_app_core STATIC cli_validators.cpp command_line.cpp scene.cpp frame_report.cpp
  command_render.cpp command_bench.cpp command_phantom.cpp command_flythrough.cpp command_centerline.cpp
  command_segments.cpp method_comparison.cpp command_report.cpp report_sweep.cpp report_writers.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/report_plots_template.cpp)
corridor_headers(corridor_app_core PUBLIC app/cli_validators.h app/command_line.h app/commands.h app/scene.h app/view_options.h)
target_sources(corridor_app_core PRIVATE view_options.cpp)
target_link_libraries(corridor_app_core PUBLIC corridor_renderer corridor_io corridor_scene corridor_vtk_reference CLI11::CLI11
  nlohmann_json::nlohmann_json PRIVATE corridor_warnings)

add_executable(corridor main.cpp command_coverage.cpp)
target_link_libraries(corridor PRIVATE corridor_app_core corridor_reading corridor_warnings)
corridor_headers(corridor)  # app/*.h, private to the executable
target_sources(corridor PRIVATE command_info.cpp)
target_sources(corridor PRIVATE command_findings.cpp)
target_sources(corridor PRIVATE command_pair.cpp)

if(CORRIDOR_BUILD_VIEWER)
  target_sources(corridor PRIVATE command_view.cpp command_flight_quality.cpp)
  target_link_libraries(corridor PRIVATE corridor_ui)
  target_compile_definitions(corridor PRIVATE CORRIDOR_HAS_VIEWER)
endif()

# `corridor --version`: the version and the git commit, written at every build (cmake/CorridorVersion.cmake).
set(CORRIDOR_GIT_COMMIT "" CACHE STRING "Commit `corridor --version` names when the sources are not a git checkout")
set(CORRIDOR_VERSION_SOURCE ${CMAKE_CURRENT_BINARY_DIR}/version_line.cpp)
add_custom_target(corridor_version_line
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DVERSION=${PROJECT_VERSION}
    -DCOMMIT=${CORRIDOR_GIT_COMMIT} -DTEMPLATE=${CMAKE_CURRENT_SOURCE_DIR}/version_line.cpp.in
    -DOUTPUT=${CORRIDOR_VERSION_SOURCE} -P ${PROJECT_SOURCE_DIR}/cmake/CorridorVersion.cmake
  BYPRODUCTS ${CORRIDOR_VERSION_SOURCE}
  COMMENT "Version line of corridor --version" VERBATIM)
target_sources(corridor PRIVATE ${CORRIDOR_VERSION_SOURCE})
add_dependencies(corridor corridor_version_line)
