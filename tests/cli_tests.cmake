# End-to-end runs of the corridor command line on small inputs (label "cli").
set(CORRIDOR_EXE $<TARGET_FILE:corridor>)
set(CLI_OUT ${CMAKE_CURRENT_BINARY_DIR}/cli)
file(MAKE_DIRECTORY ${CLI_OUT})
add_test(NAME cli.phantom COMMAND ${CORRIDOR_EXE} phantom colon --dims 64x40x52 -o ${CLI_OUT}/small.mha)
set_tests_properties(cli.phantom PROPERTIES LABELS "cli" FIXTURES_SETUP small_phantom
  PASS_REGULAR_EXPRESSION "wrote .*small.mha \\(64x40x52.*small.path.txt")
add_test(NAME cli.render_file COMMAND ${CORRIDOR_EXE} render ${CLI_OUT}/small.mha --path ${CLI_OUT}/small.path.txt
  --size 64x48 --mode exact -o ${CLI_OUT}/render.png --stats ${CLI_OUT}/render.json)
set_tests_properties(cli.render_file PROPERTIES LABELS "cli" FIXTURES_REQUIRED small_phantom
  PASS_REGULAR_EXPRESSION "exact 64x48: .* ms")
add_test(NAME cli.bench COMMAND ${CORRIDOR_EXE} bench --phantom colon --dims 64x40x52 --frames 3 --size 64x64
  --json ${CLI_OUT}/bench.json)
set_tests_properties(cli.bench PROPERTIES LABELS "cli"
  PASS_REGULAR_EXPRESSION "exact .* 0\n.*preview.*oracle")
add_test(NAME cli.report_quick COMMAND ${CORRIDOR_EXE} report --phantom colon --dims 64x40x52 --quick
  -o ${CLI_OUT}/report)
set_tests_properties(cli.report_quick PROPERTIES LABELS "cli;report" PASS_REGULAR_EXPRESSION "report written to"
  FIXTURES_SETUP report_folder)
add_test(NAME cli.report_folder COMMAND ${CMAKE_COMMAND} -DDIR=${CLI_OUT}/report
  -P ${CMAKE_CURRENT_SOURCE_DIR}/check_report_folder.cmake)
set_tests_properties(cli.report_folder PROPERTIES LABELS "cli;report" FIXTURES_REQUIRED report_folder)
# flythrough: three frames from the path's start to its end; `sh -c` so the exit status is checked too.
# With the viewer built the autopilot flies, and each frame reports its arc length along the path.
if(CORRIDOR_BUILD_VIEWER)
  set(FLIGHT_ARC ", 0.0 mm along the path\n.*frame_0001.png: .*, [1-9][0-9.]* mm along the path\n")
endif()
add_test(NAME cli.flythrough COMMAND sh -c "\"$0\" \"$@\" && echo 'flythrough exit 0'" ${CORRIDOR_EXE} flythrough
  --phantom colon --dims 64x40x52 --frames 3 --size 48x48 -o ${CLI_OUT}/flythrough)
set_tests_properties(cli.flythrough PROPERTIES LABELS "cli"
  PASS_REGULAR_EXPRESSION "frame_0000.png: [0-9.]+ ms[^\n]*${FLIGHT_ARC}.*frame_0002.png: .*flythrough exit 0")
add_test(NAME cli.bad_size COMMAND ${CORRIDOR_EXE} render --phantom colon --dims 64x40x52 --size 0x10 -o ${CLI_OUT}/x.png)
set_tests_properties(cli.bad_size PROPERTIES LABELS "cli" WILL_FAIL TRUE)
add_test(NAME cli.bad_tf COMMAND ${CORRIDOR_EXE} render --phantom colon --dims 64x40x52 --tf ${CLI_OUT}/missing_tf.txt
  -o ${CLI_OUT}/x.png)
set_tests_properties(cli.bad_tf PROPERTIES LABELS "cli" WILL_FAIL TRUE)
# Absurd requests are refused with one line and status 2 instead of allocating gigabytes or hanging.
foreach(bad "--size;20000x20000" "--size;8000x8000" "--camera;nan,0,0;--look;1,1,1" "--dims;4096x4096x4096")
  string(MAKE_C_IDENTIFIER "${bad}" bad_name)
  add_test(NAME cli.refuses_${bad_name} COMMAND ${CORRIDOR_EXE} render --phantom colon ${bad} -o ${CLI_OUT}/x.png)
  set_tests_properties(cli.refuses_${bad_name} PROPERTIES LABELS "cli" TIMEOUT 30
    PASS_REGULAR_EXPRESSION "corridor: error: ")
endforeach()
# A vanishing step is clamped to a thousandth of a voxel, so the frame still finishes quickly.
add_test(NAME cli.tiny_step_is_bounded COMMAND ${CORRIDOR_EXE} render --phantom colon --dims 64x40x52 --size 16x16
  --step 1e-12 --mode basic -o ${CLI_OUT}/tiny_step.png)
set_tests_properties(cli.tiny_step_is_bounded PROPERTIES LABELS "cli" TIMEOUT 60 PASS_REGULAR_EXPRESSION "basic 16x16")
