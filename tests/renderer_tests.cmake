# Renderer tests: the brute-force basic caster is the reference every acceleration is checked against.
add_executable(corridor_renderer_tests
  ${CMAKE_CURRENT_LIST_DIR}/renderer/exact_mode_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/renderer/classification_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/renderer/footprint_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/renderer/compositing_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/renderer/stability_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/renderer/render_baseline_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/renderer/packet_kernel_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/renderer/gradient_bricks_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/renderer/sample_bricks_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/renderer/brick_occupancy_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/renderer/wood_grain_test.cpp ${CMAKE_CURRENT_LIST_DIR}/renderer/segment_table_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/renderer/reuse_hints_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/renderer/corridor_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/renderer/clear_walk_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/renderer/render_contract_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/renderer/ray_setup_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/renderer/refined_frame_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/renderer/reprojection_test.cpp)
target_include_directories(corridor_renderer_tests PRIVATE ${CMAKE_CURRENT_LIST_DIR}/renderer)
# White-box: the kernels, packets, corridor, footprints and gradients are the renderer's private headers.
target_link_libraries(corridor_renderer_tests PRIVATE corridor_renderer corridor_renderer_internals corridor_io corridor_scene
  corridor_test_support
  GTest::gtest_main corridor_warnings)
target_compile_definitions(corridor_renderer_tests PRIVATE
  CORRIDOR_RENDER_BASELINES="${CMAKE_CURRENT_LIST_DIR}/renderer/baselines")
gtest_discover_tests(corridor_renderer_tests PROPERTIES LABELS "renderer" DISCOVERY_TIMEOUT 60
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
