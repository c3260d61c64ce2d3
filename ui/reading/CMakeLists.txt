# Reading a scan without a window: slices with window/level, picking and measuring, findings and
# sessions, wall coverage. Plain C++ on the renderer's types (and the autopilot, which is the scene
# module's follower in corridor_scene); the viewer and `corridor coverage` call it, tests/reading tests it.
# Built without the viewer too (top-level CMakeLists.txt), so `corridor coverage` is always there.
add_library(corridor_reading STATIC slice_view.cpp slice_overlay.cpp picking.cpp session_file.cpp findings_report.cpp wall_coverage.cpp coverage_flight.cpp
  slice_measurements.cpp oblique_slice.cpp)
target_sources(corridor_reading PRIVATE reading_session.cpp)
# Also ui/autopilot.h and ui/fly_camera.h (aliases of the scene module's follower and the renderer's pose,
# header-only as used here), which coverage_flight.h includes in builds without the viewer's libraries.
corridor_headers(corridor_reading PUBLIC ui/reading/coverage_flight.h ui/reading/findings_report.h
  ui/reading/picking.h ui/reading/reading_session.h ui/reading/session_file.h ui/reading/slice_overlay.h
  ui/reading/slice_view.h ui/reading/wall_coverage.h ui/autopilot.h ui/fly_camera.h
  ui/reading/slice_measurements.h ui/reading/oblique_slice.h ui/reading/translucency.h)
target_link_libraries(corridor_reading PUBLIC corridor_renderer corridor_io corridor_scene
  nlohmann_json::nlohmann_json PRIVATE corridor_warnings)
# The translucency view of a candidate (what lies behind the wall around a pick).
target_sources(corridor_reading PRIVATE translucency.cpp)
target_link_libraries(corridor_reading PRIVATE TBB::tbb)
