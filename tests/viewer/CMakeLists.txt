# Viewer tests: navigation/autopilot/Auto-mode units (no GL), OSMesa screenshots against baselines
# (no display needed), and one real GLFW window under xvfb-run.
# corridor_test_support (the baseline comparison) is defined in tests/CMakeLists.txt.

add_executable(corridor_viewer_unit_tests navigation_test.cpp autopilot_test.cpp auto_mode_test.cpp
  event_script_test.cpp frame_budget_test.cpp render_worker_test.cpp thread_cpu_test.cpp viewer_report_test.cpp
  flight_quality_test.cpp viewer_report_recorder_test.cpp)
target_link_libraries(corridor_viewer_unit_tests PRIVATE corridor_ui_core corridor_io GTest::gtest_main
  corridor_warnings)
target_link_libraries(corridor_viewer_unit_tests PRIVATE nlohmann_json::nlohmann_json)  # reads the report back
gtest_discover_tests(corridor_viewer_unit_tests PROPERTIES LABELS "viewer-unit" DISCOVERY_TIMEOUT 60)

add_executable(corridor_viewer_screenshot_tests screenshot_test.cpp)
target_link_libraries(corridor_viewer_screenshot_tests PRIVATE corridor_ui corridor_ui_internals corridor_test_support
  GTest::gtest_main corridor_warnings)
target_compile_definitions(corridor_viewer_screenshot_tests PRIVATE
  CORRIDOR_VIEWER_BASELINES="${CMAKE_CURRENT_SOURCE_DIR}/baselines")
gtest_discover_tests(corridor_viewer_screenshot_tests PROPERTIES LABELS "viewer-screenshot" DISCOVERY_TIMEOUT 60
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

add_executable(corridor_viewer_window_tests window_test.cpp)
target_link_libraries(corridor_viewer_window_tests PRIVATE corridor_io GTest::gtest_main corridor_warnings)
target_compile_definitions(corridor_viewer_window_tests PRIVATE CORRIDOR_EXE="$<TARGET_FILE:corridor>")
add_dependencies(corridor_viewer_window_tests corridor)
gtest_discover_tests(corridor_viewer_window_tests PROPERTIES LABELS "viewer-window" DISCOVERY_TIMEOUT 60
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

# Opening scans: loader thread, bad files, preset rule, guard clearance, the chest CT end to end
# (skips when ../shared/data is absent).
add_executable(corridor_viewer_scan_tests scan_loading_test.cpp)
target_link_libraries(corridor_viewer_scan_tests PRIVATE corridor_ui GTest::gtest_main corridor_warnings)
target_compile_definitions(corridor_viewer_scan_tests PRIVATE
  CORRIDOR_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
gtest_discover_tests(corridor_viewer_scan_tests PROPERTIES LABELS "viewer-scan" DISCOVERY_TIMEOUT 60
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
