# The scene module (io/scene): the follower every flight uses and the one scene opener (its stages, preset and why,
# start camera). No window: these run in the no-viewer (sanitizer) build too.
add_executable(corridor_scene_tests centerline_follower_test.cpp scene_opener_test.cpp)
target_link_libraries(corridor_scene_tests PRIVATE corridor_scene GTest::gtest_main corridor_warnings)
gtest_discover_tests(corridor_scene_tests PROPERTIES LABELS "scene-unit" DISCOVERY_TIMEOUT 60)

# The sanitizer stage builds with the viewer off: that configuration must still configure (the
# follower and the scene rule no longer live in the viewer's library). Configure only, in a scratch dir.
add_test(NAME scene.no_viewer_build_configures
  COMMAND ${CMAKE_COMMAND} -S ${PROJECT_SOURCE_DIR} -B ${CMAKE_CURRENT_BINARY_DIR}/no-viewer -G ${CMAKE_GENERATOR}
  -DCMAKE_BUILD_TYPE=Release -DCORRIDOR_BUILD_VIEWER=OFF -DCORRIDOR_BUILD_TESTS=ON)
set_tests_properties(scene.no_viewer_build_configures PROPERTIES LABELS "scene;cli" TIMEOUT 300
  PASS_REGULAR_EXPRESSION "Generating done")
