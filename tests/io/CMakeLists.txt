# io tests: formats, DICOM series, bad input, the lumen centerline. Fixtures are generated in
# temporary directories; tests that need ../shared/data skip when it is absent.
find_path(CORRIDOR_TEST_GDCM_INCLUDE gdcmImageWriter.h PATH_SUFFIXES gdcm-3.0 REQUIRED)
foreach(lib gdcmMSFF gdcmDSED gdcmCommon)
  find_library(corridor_test_${lib} ${lib} REQUIRED)
  list(APPEND CORRIDOR_TEST_GDCM ${corridor_test_${lib}})
endforeach()
find_package(ZLIB REQUIRED)

add_executable(corridor_io_tests
  io_test_support.cpp volume_formats_test.cpp dicom_series_test.cpp bad_input_test.cpp lumen_centerline_test.cpp
  phantom_colon_test.cpp gas_segments_test.cpp air_regions_test.cpp hu_conversion_test.cpp durable_file_test.cpp
  patient_frame_test.cpp colon_path_test.cpp)
target_sources(corridor_io_tests PRIVATE colon_segments_test.cpp)
target_include_directories(corridor_io_tests SYSTEM PRIVATE ${CORRIDOR_TEST_GDCM_INCLUDE})
target_compile_definitions(corridor_io_tests PRIVATE CORRIDOR_PROJECT_ROOT="${PROJECT_SOURCE_DIR}")
# White-box: the HU conversion, the memory budget and the stderr capture are io's private headers.
target_link_libraries(corridor_io_tests PRIVATE corridor_io corridor_io_internals corridor_lumen corridor_scene corridor_renderer ${CORRIDOR_TEST_GDCM}
  ZLIB::ZLIB GTest::gtest_main corridor_warnings)
corridor_headers(corridor_io_tests)  # "tests/io/io_test_support.h", "tests/io/nifti_fixture.h"
gtest_discover_tests(corridor_io_tests PROPERTIES LABELS "io" DISCOVERY_TIMEOUT 60)

# The parsers the project writes itself, without VTK or GDCM: what the sanitizer job runs first.
add_executable(corridor_parser_tests parser_test.cpp)
target_link_libraries(corridor_parser_tests PRIVATE corridor_volume_header corridor_io corridor_io_internals
  corridor_renderer GTest::gtest_main corridor_warnings)
corridor_headers(corridor_parser_tests)
gtest_discover_tests(corridor_parser_tests PROPERTIES LABELS "io-parser" DISCOVERY_TIMEOUT 60)

# The command line: bad input gives exit status 2 and one line on stderr, never a crash.
if(TARGET corridor)
  add_test(NAME corridor_cli_bad_input
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_bad_input_test.sh $<TARGET_FILE:corridor>)
  set_tests_properties(corridor_cli_bad_input PROPERTIES LABELS "io;cli")
  # corridor segments on the phantom (exit 0, two segments, JSON) and refused input (exit 2).
  add_test(NAME corridor_cli_segments
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_segments_test.sh $<TARGET_FILE:corridor>)
  set_tests_properties(corridor_cli_segments PROPERTIES LABELS "io;cli")
  # Failed writes (faults injected), read-only targets, hostile sessions and unchecked numbers (issue 26).
  add_test(NAME corridor_cli_durability
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_durability_test.sh $<TARGET_FILE:corridor>)
  set_tests_properties(corridor_cli_durability PROPERTIES LABELS "io;cli" TIMEOUT 600)
endif()

# Not a test: times loadVolume on a file (median of N reads) for the README's opening numbers.
add_executable(corridor_read_timer read_volume_timer.cpp)
target_link_libraries(corridor_read_timer PRIVATE corridor_io corridor_warnings)

# Electronic cleansing on the tagged-fluid phantom, with the screenshot baselines of a submerged polyp.
add_executable(corridor_cleansing_tests electronic_cleansing_test.cpp)
target_compile_definitions(corridor_cleansing_tests PRIVATE CORRIDOR_IO_BASELINES="${CMAKE_CURRENT_SOURCE_DIR}/baselines")
target_link_libraries(corridor_cleansing_tests PRIVATE corridor_lumen corridor_scene corridor_renderer corridor_test_support
  nlohmann_json::nlohmann_json TBB::tbb GTest::gtest_main corridor_warnings)
gtest_discover_tests(corridor_cleansing_tests PROPERTIES LABELS "io" DISCOVERY_TIMEOUT 60
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

# Cleansing on the real untagged abdomen CT (skips when ../shared/data is absent).
target_sources(corridor_io_tests PRIVATE cleansing_real_scan_test.cpp)
target_sources(corridor_io_tests PRIVATE supine_prone_test.cpp)
