# Test suites. Each area adds its own executables in its own file; labels select them in ctest.
# gtest_discover_tests keeps only the first entry of a LABELS list, so a discovered suite carries one
# compound label (viewer-unit, io-parser, reading-screenshot): `ctest -L` matches a regular expression, so both
# `-L viewer` and `-L unit` select it. scripts/check-test-labels.sh fails CI if a label selects nothing.
include(GoogleTest)
# The one baseline-image comparison every suite uses (tests/support/baseline_compare.h).
add_library(corridor_test_support STATIC ${CMAKE_CURRENT_SOURCE_DIR}/support/baseline_compare.cpp)
target_include_directories(corridor_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(corridor_test_support PUBLIC corridor_renderer corridor_io GTest::gtest PRIVATE corridor_warnings)
include(${CMAKE_CURRENT_SOURCE_DIR}/renderer_tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/cli_tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/private_headers.cmake)  # a private header from app/ or ui/ fails
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/io/CMakeLists.txt)
  add_subdirectory(io)
endif()
add_subdirectory(scene)  # the scene module: the follower, the scene rule, the no-viewer build
if(CORRIDOR_BUILD_VIEWER AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/viewer/CMakeLists.txt)
  add_subdirectory(viewer)
endif()
if(TARGET corridor_reading AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/reading/CMakeLists.txt)
  add_subdirectory(reading)  # its unit tests need no window: the sanitizer build (viewer off) runs them
endif()
# cmake --install into a temporary prefix; the installed binary, desktop entry and man page used from
# outside the tree (label "install"; docs/install.md).
add_test(NAME install.prefix COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(install.prefix PROPERTIES LABELS "install" TIMEOUT 120)
