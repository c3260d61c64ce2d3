add_executable(corridor_tests placeholder_test.cpp)
target_link_libraries(corridor_tests PRIVATE corridor_renderer corridor_io GTest::gtest_main corridor_warnings)
include(GoogleTest)
gtest_discover_tests(corridor_tests PROPERTIES LABELS "unit")
