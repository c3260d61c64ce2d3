# Reading a scan without a window: slices with window/level, picking and measuring, findings and
# sessions, wall coverage. Plain C++ on the renderer's types (and the window-free autopilot and lumen
# guard of corridor_ui_core); the viewer and `corridor coverage` call it, tests/reading tests it.
add_library(corridor_reading STATIC slice_view.cpp slice_overlay.cpp picking.cpp session_file.cpp findings_report.cpp wall_coverage.cpp coverage_flight.cpp)
target_include_directories(corridor_reading PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(corridor_reading PUBLIC corridor_renderer corridor_io corridor_ui_core
  nlohmann_json::nlohmann_json PRIVATE corridor_warnings)
