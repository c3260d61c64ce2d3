# Test suites. Each area adds its own executables in its own file; labels select them in ctest.
include(GoogleTest)
include(${CMAKE_CURRENT_SOURCE_DIR}/renderer_tests.cmake)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/io/CMakeLists.txt)
  add_subdirectory(io)
endif()
if(CORRIDOR_BUILD_VIEWER AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/viewer/CMakeLists.txt)
  add_subdirectory(viewer)
endif()
