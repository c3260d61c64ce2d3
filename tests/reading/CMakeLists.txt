# Reading-a-scan units (no window): slices, picking and measuring, sessions, coverage.
add_executable(corridor_reading_tests slice_view_test.cpp picking_test.cpp session_test.cpp coverage_test.cpp
  slice_measurements_test.cpp)
target_sources(corridor_reading_tests PRIVATE translucency_test.cpp)  # the translucency view
target_sources(corridor_reading_tests PRIVATE findings_report_test.cpp)  # the findings report
target_link_libraries(corridor_reading_tests PRIVATE corridor_reading GTest::gtest_main corridor_warnings)
gtest_discover_tests(corridor_reading_tests PROPERTIES LABELS "reading-unit" DISCOVERY_TIMEOUT 60)

# `corridor coverage` end to end on a small phantom, and its refusal of a bad size.
if(TARGET corridor)
  # Each checks the exit status as well as the output (corridor_cli_test, tests/cli_tests.cmake); the
  # refusals also check that the error is the only line.
  corridor_cli_test(reading.cli_coverage 0 "seen_pct [0-9.]+ \\(seen_pct_forward [0-9.]+\\).*unseen patch 1: [0-9.]+ mm2 at"
    coverage --phantom colon --dims 64x40x52 --both-directions --size 48x48 --json ${CMAKE_CURRENT_BINARY_DIR}/coverage.json)
  set_tests_properties(reading.cli_coverage PROPERTIES LABELS "reading;cli")
  # The JSON says how the path was flown (segments, gaps) and lists the phantom's five polyps.
  set(COVERAGE_JSON ${CMAKE_CURRENT_BINARY_DIR}/coverage_fields.json)
  add_test(NAME reading.cli_coverage_json COMMAND sh -c "$<TARGET_FILE:corridor> coverage --phantom colon --dims 64x40x52 --size 32x32 --frame-spacing 6 --json ${COVERAGE_JSON} >/dev/null && grep -E -c '\"(segments_flown|gaps_mm|cleansed_ml|diameter_mm)\"' ${COVERAGE_JSON}")
  set_tests_properties(reading.cli_coverage_json PROPERTIES LABELS "reading;cli" PASS_REGULAR_EXPRESSION "^8\n$")
  add_test(NAME reading.cli_coverage_bad_size COMMAND sh -c "\"$0\" \"$@\" 2>&1; echo \"corridor exit $?\"" ${CORRIDOR_EXE}
    coverage --phantom colon --dims 64x40x52 --size 0x4)
  set_tests_properties(reading.cli_coverage_bad_size PROPERTIES LABELS "reading;cli"
    PASS_REGULAR_EXPRESSION "^corridor: error: size '0x4': [^\n]*\ncorridor exit 2\n$")
  # --segment N flies the N-th gas segment as `corridor segments` lists them (the phantom has two: the
  # colon and a separate pocket); a number it does not have is one error line and exit 2.
  corridor_cli_test(reading.cli_coverage_segment 0
    "segment 2: [0-9.]+ ml, [0-9.]+ mm; computing its centerline\n.*coverage of [^\n]* segment 2: path [1-9][0-9.]* mm forward.*seen_pct [0-9.]+"
    coverage --phantom colon --dims 125x75x100 --segment 2 --size 32x32 --frame-spacing 4)
  corridor_cli_test(reading.cli_coverage_segment_missing 2
    "^corridor: finding the gas segments\ncorridor: error: --segment: 3 is not a gas segment of [^\n]* \\(it has 2 over 20 ml; `corridor segments` lists them\\)\n"
    coverage --phantom colon --dims 125x75x100 --segment 3 --size 32x32)
  corridor_cli_test(reading.cli_coverage_segment_zero 2
    "^corridor: error: --segment: 0 is not a segment number \\(1 is the largest[^\n]*\n"
    coverage --phantom colon --dims 64x40x52 --segment 0)
  corridor_cli_test(reading.cli_coverage_segment_with_path 2 "^corridor: error: --path excludes --segment "
    coverage --phantom colon --dims 64x40x52 --segment 1 --path ${CMAKE_CURRENT_BINARY_DIR}/none.txt)
  set_tests_properties(reading.cli_coverage_segment reading.cli_coverage_segment_missing
    reading.cli_coverage_segment_zero reading.cli_coverage_segment_with_path PROPERTIES LABELS "reading;cli")
endif()
if(TARGET corridor AND CORRIDOR_BUILD_VIEWER)
  # The reading layout is the default for a scan file, not for the built-in phantom; --no-reading
  # turns it off and cannot be combined with --reading.
  corridor_cli_test(reading.cli_scan_opens_reading_layout 0 "-> [^\n]*scan_layout.png, reading layout\n"
    screenshot ${CLI_OUT}/small.mha --window 320x200 --seconds 0.1 --grab ${CMAKE_CURRENT_BINARY_DIR}/scan_layout.png)
  corridor_cli_test(reading.cli_scan_no_reading 0 "-> [^\n]*scan_fly.png\n"
    screenshot ${CLI_OUT}/small.mha --no-reading --window 320x200 --seconds 0.1
    --grab ${CMAKE_CURRENT_BINARY_DIR}/scan_fly.png)
  corridor_cli_test(reading.cli_phantom_fly_through_layout 0 "-> [^\n]*phantom_fly.png\n"
    screenshot --phantom colon --dims 64x40x52 --window 320x200 --seconds 0.1
    --grab ${CMAKE_CURRENT_BINARY_DIR}/phantom_fly.png)
  corridor_cli_test(reading.cli_no_reading_with_reading 2 "^corridor: error: --reading excludes --no-reading"
    screenshot ${CLI_OUT}/small.mha --no-reading --reading --grab ${CMAKE_CURRENT_BINARY_DIR}/x.png)
  set_tests_properties(reading.cli_scan_opens_reading_layout reading.cli_scan_no_reading
    reading.cli_phantom_fly_through_layout reading.cli_no_reading_with_reading PROPERTIES LABELS "reading;cli"
    FIXTURES_REQUIRED small_phantom)
  # The autosave goes where desktop programs keep state ($XDG_STATE_HOME/corridor/), named for the scan
  # (stem and identity), and nothing is written into the directory the viewer was started in.
  add_test(NAME reading.cli_autosave_in_state_home COMMAND sh -c
    "rm -rf \"$1\" && mkdir -p \"$1/cwd\" && cd \"$1/cwd\" && XDG_STATE_HOME=\"$1/state\" \"$0\" screenshot \"$2\" --autosave on --window 320x200 --seconds 0.1 --grab \"$1/shot.png\" >/dev/null 2>&1; echo \"exit $?\"; ls \"$1/state/corridor\"; ls -A \"$1/cwd\" | wc -l"
    ${CORRIDOR_EXE} ${CMAKE_CURRENT_BINARY_DIR}/autosave_run ${CLI_OUT}/small.mha)
  set_tests_properties(reading.cli_autosave_in_state_home PROPERTIES LABELS "reading;cli" FIXTURES_REQUIRED small_phantom
    PASS_REGULAR_EXPRESSION "^exit 0\nsmall-[0-9a-f]+\\.autosave\\.json\n0\n$")
  # A session file of another version stops the viewer before it opens, with one line.
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/session_v7.json "{\"format\": \"corridor-reading-session\", \"version\": 7}\n")
  add_test(NAME reading.cli_session_other_version COMMAND sh -c "\"$0\" \"$@\" 2>&1; echo \"corridor exit $?\"" ${CORRIDOR_EXE}
    screenshot --phantom colon --dims 64x40x52 --session ${CMAKE_CURRENT_BINARY_DIR}/session_v7.json
    --grab ${CMAKE_CURRENT_BINARY_DIR}/unused.png)
  set_tests_properties(reading.cli_session_other_version PROPERTIES LABELS "reading;cli"
    PASS_REGULAR_EXPRESSION "^corridor: error: session file '[^']*session_v7.json': session version 7 is not understood[^\n]*\ncorridor exit 2\n$")
endif()

if(NOT CORRIDOR_BUILD_VIEWER)
  return()
endif()
# The reading layout in the viewer window through OSMesa, against tests/reading/baselines.
add_executable(corridor_reading_screenshot_tests reading_screenshot_test.cpp coverage_agreement_test.cpp)
target_include_directories(corridor_reading_screenshot_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../viewer)
target_link_libraries(corridor_reading_screenshot_tests PRIVATE corridor_ui corridor_test_support GTest::gtest_main
  corridor_warnings)
target_compile_definitions(corridor_reading_screenshot_tests PRIVATE
  CORRIDOR_READING_BASELINES="${CMAKE_CURRENT_SOURCE_DIR}/baselines")
gtest_discover_tests(corridor_reading_screenshot_tests PROPERTIES LABELS "reading-screenshot" DISCOVERY_TIMEOUT 60
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
# The translucency view of a candidate, in the same window (tests/reading/baselines).
target_sources(corridor_reading_screenshot_tests PRIVATE translucency_screenshot_test.cpp)
# The findings demonstration (docs/reading/finding_demo.events) in the reading layout, then `corridor
# findings` on the session it leaves: the report's JSON keys and images, and a damaged session refused.
if(TARGET corridor AND CORRIDOR_BUILD_VIEWER)
  add_test(NAME reading.finding_demo COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/finding_demo_test.sh $<TARGET_FILE:corridor>
    ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/finding_demo)
  set_tests_properties(reading.finding_demo PROPERTIES LABELS "reading;cli" TIMEOUT 300)
endif()
