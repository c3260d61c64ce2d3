# Reading a scan without a window: slices with window/level, picking and measuring, findings and
# sessions, wall coverage. Plain C++ on the renderer's types (and the autopilot, which is the scene
# module's follower in corridor_scene); the viewer and `corridor coverage` call it, tests/reading tests it.
# Built without the viewer too (top-level CMakeLists.txt), so `corridor coverage` is always there.
add_library(corridor_reading STATIC slice_view.cpp slice_overlay.cpp picking.cpp session_file.cpp findings_report.cpp wall_coverage.cpp coverage_flight.cpp)
target_include_directories(corridor_reading PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(corridor_reading PUBLIC corridor_renderer corridor_io corridor_scene
  nlohmann_json::nlohmann_json PRIVATE corridor_warnings)
