# Renderer tests: the brute-force basic caster is the reference every acceleration is checked against.
add_executable(corridor_renderer_tests
  ${CMAKE_CURRENT_LIST_DIR}/renderer/exact_mode_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/renderer/classification_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/renderer/footprint_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/renderer/compositing_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/renderer/stability_test.cpp)
target_include_directories(corridor_renderer_tests PRIVATE ${CMAKE_CURRENT_LIST_DIR}/renderer)
target_link_libraries(corridor_renderer_tests PRIVATE corridor_renderer corridor_io GTest::gtest_main corridor_warnings)
gtest_discover_tests(corridor_renderer_tests PROPERTIES LABELS "renderer" DISCOVERY_TIMEOUT 60)
