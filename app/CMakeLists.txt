# The corridor executable: one binary, one subcommand per file.
add_library(corridor_app_core STATIC cli_validators.cpp command_line.cpp scene.cpp frame_report.cpp
  command_render.cpp command_bench.cpp command_phantom.cpp command_flythrough.cpp command_centerline.cpp
  command_segments.cpp method_comparison.cpp
  command_report.cpp)
target_include_directories(corridor_app_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(corridor_app_core PUBLIC corridor_renderer corridor_io corridor_vtk_reference CLI11::CLI11
  nlohmann_json::nlohmann_json PRIVATE corridor_warnings)

add_executable(corridor main.cpp)
target_link_libraries(corridor PRIVATE corridor_app_core corridor_warnings)

if(CORRIDOR_BUILD_VIEWER)
  target_sources(corridor PRIVATE command_view.cpp command_coverage.cpp)
  target_link_libraries(corridor PRIVATE corridor_ui corridor_reading)
  target_compile_definitions(corridor PRIVATE CORRIDOR_HAS_VIEWER)
endif()
