# Reading-a-scan units (no window): slices, picking and measuring, sessions, coverage.
add_executable(corridor_reading_tests slice_view_test.cpp picking_test.cpp session_test.cpp coverage_test.cpp)
target_link_libraries(corridor_reading_tests PRIVATE corridor_reading GTest::gtest_main corridor_warnings)
gtest_discover_tests(corridor_reading_tests PROPERTIES LABELS "reading;unit" DISCOVERY_TIMEOUT 60)
