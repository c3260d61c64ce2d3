# The ray-casting library: plain types only in its headers (no VTK, GL or ImGui).
add_library(corridor_renderer STATIC
  volume.cpp transfer_function.cpp cell_grid.cpp camera.cpp footprint.cpp
  render_settings.cpp renderer.cpp image_metrics.cpp gradient_volume.cpp
  text_file.cpp)
target_include_directories(corridor_renderer PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(corridor_renderer PUBLIC glm::glm PRIVATE TBB::tbb corridor_warnings)
