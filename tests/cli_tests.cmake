# End-to-end runs of the corridor command line on small inputs (label "cli").
set(CORRIDOR_EXE $<TARGET_FILE:corridor>)
set(CLI_OUT ${CMAKE_CURRENT_BINARY_DIR}/cli)
file(MAKE_DIRECTORY ${CLI_OUT})
# corridor_cli_test(NAME EXIT REGEX args...): runs `corridor args...` and passes only when its output
# (stdout and stderr) matches REGEX *and* it exits with status EXIT. PASS_REGULAR_EXPRESSION alone
# ignores the exit status, and WILL_FAIL accepts any failure, a crash included.
function(corridor_cli_test name exit_code regex)
  add_test(NAME ${name} COMMAND sh -c "\"$0\" \"$@\" 2>&1; echo \"corridor exit $?\"" ${CORRIDOR_EXE} ${ARGN})
  set_tests_properties(${name} PROPERTIES LABELS "cli" PASS_REGULAR_EXPRESSION "${regex}.*corridor exit ${exit_code}\n")
endfunction()
corridor_cli_test(cli.phantom 0 "wrote .*small.mha \\(64x40x52.*small.path.txt" phantom colon --dims 64x40x52
  -o ${CLI_OUT}/small.mha)
set_tests_properties(cli.phantom PROPERTIES FIXTURES_SETUP small_phantom)
corridor_cli_test(cli.render_file 0 "exact 64x48: .* ms" render ${CLI_OUT}/small.mha --path ${CLI_OUT}/small.path.txt
  --size 64x48 --mode exact -o ${CLI_OUT}/render.png --stats ${CLI_OUT}/render.json)
set_tests_properties(cli.render_file PROPERTIES FIXTURES_REQUIRED small_phantom)
corridor_cli_test(cli.bench 0 "exact .* 0\n.*preview.*oracle" bench --phantom colon --dims 64x40x52 --frames 3
  --size 64x64 --json ${CLI_OUT}/bench.json)
# bench --only: one method, with its per-ray counters; an unknown method is refused.
corridor_cli_test(cli.bench_only 0 "bench --only exact: 2 frames 64x64, median [0-9.]+ ms.*CPU [0-9.]+ ms; per ray[^\n]* samples, [0-9.]+ cell checks"
  bench --phantom colon --dims 64x40x52 --frames 2 --size 64x64 --only exact)
corridor_cli_test(cli.bench_only_unknown 2 "corridor: error: [^\n]*--only" bench --phantom colon --dims 64x40x52
  --frames 2 --size 64x64 --only fastest)
corridor_cli_test(cli.report_quick 0 "report written to" report --phantom colon --dims 64x40x52 --quick
  -o ${CLI_OUT}/report)
set_tests_properties(cli.report_quick PROPERTIES LABELS "cli;report" FIXTURES_SETUP report_folder)
add_test(NAME cli.report_folder COMMAND ${CMAKE_COMMAND} -DDIR=${CLI_OUT}/report
  -P ${CMAKE_CURRENT_SOURCE_DIR}/check_report_folder.cmake)
set_tests_properties(cli.report_folder PROPERTIES LABELS "cli;report" FIXTURES_REQUIRED report_folder)
# --step-only: the step convergence alone, no enlargement sweep (which prints a line per point measured).
corridor_cli_test(cli.report_step_only 0 "report written to" report --phantom colon --dims 64x40x52 --views 2
  --step-only -o ${CLI_OUT}/report_step_only)
set_tests_properties(cli.report_step_only PROPERTIES LABELS "cli;report" FAIL_REGULAR_EXPRESSION "enlargement .* measured")
# flythrough: three frames from the path's start to its end; `sh -c` so the exit status is checked too.
# The scene module's follower (the viewer's autopilot) flies, with or without the viewer built, and
# each frame reports its arc length along the path.
set(FLIGHT_ARC ", 0.0 mm along the path\n.*frame_0001.png: .*, [1-9][0-9.]* mm along the path\n")
add_test(NAME cli.flythrough COMMAND sh -c "\"$0\" \"$@\" && echo 'flythrough exit 0'" ${CORRIDOR_EXE} flythrough
  --phantom colon --dims 64x40x52 --frames 3 --size 48x48 -o ${CLI_OUT}/flythrough)
set_tests_properties(cli.flythrough PROPERTIES LABELS "cli"
  PASS_REGULAR_EXPRESSION "frame_0000.png: [0-9.]+ ms[^\n]*${FLIGHT_ARC}.*frame_0002.png: .*flythrough exit 0")
corridor_cli_test(cli.bad_size 2 "corridor: error: size '0x10': " render --phantom colon --dims 64x40x52 --size 0x10
  -o ${CLI_OUT}/x.png)
corridor_cli_test(cli.bad_tf 2 "corridor: error: [^\n]*missing_tf.txt: cannot open" render --phantom colon
  --dims 64x40x52 --tf ${CLI_OUT}/missing_tf.txt -o ${CLI_OUT}/x.png)
# Absurd requests are refused with one line and status 2 instead of allocating gigabytes or hanging.
foreach(bad "--size;20000x20000" "--size;8000x8000" "--camera;nan,0,0;--look;1,1,1" "--dims;4096x4096x4096")
  string(MAKE_C_IDENTIFIER "${bad}" bad_name)
  corridor_cli_test(cli.refuses_${bad_name} 2 "corridor: error: " render --phantom colon ${bad} -o ${CLI_OUT}/x.png)
  set_tests_properties(cli.refuses_${bad_name} PROPERTIES TIMEOUT 30)
endforeach()
# A vanishing step is clamped to a thousandth of a voxel, so the frame still finishes quickly.
corridor_cli_test(cli.tiny_step_is_bounded 0 "basic 16x16" render --phantom colon --dims 64x40x52 --size 16x16
  --step 1e-12 --mode basic -o ${CLI_OUT}/tiny_step.png)
set_tests_properties(cli.tiny_step_is_bounded PROPERTIES TIMEOUT 60)
# Words CLI11 misreports: an unknown command is named, and so is an unknown flag given a value (CLI11 alone
# takes the value for the volume and reports a different error).
corridor_cli_test(cli.unknown_command 2 "corridor: error: frobnicate: not a command \\(commands: render, " frobnicate
  --size 64x64)
corridor_cli_test(cli.unknown_flag_with_value 2 "corridor: error: --bogus: not an option of `corridor render`"
  render --phantom colon --bogus 3 -o ${CLI_OUT}/x.png)
corridor_cli_test(cli.known_flag_with_equals 0 "exact 16x16" render --phantom colon --dims 64x40x52 --size=16x16
  --mode exact -o ${CLI_OUT}/equals.png)
# A path file whose every waypoint lies outside the volume is refused, naming the file.
file(WRITE ${CLI_OUT}/outside.path.txt "1000 1000 1000\n1001 1000 1000\n")
corridor_cli_test(cli.path_outside_volume 2 "corridor: error: [^\n]*outside.path.txt: none of its 2 waypoints lies inside the volume"
  render --phantom colon --dims 64x40x52 --path ${CLI_OUT}/outside.path.txt --size 16x16 -o ${CLI_OUT}/x.png)
# --version: the version and the git commit the binary was built from (docs/install.md).
corridor_cli_test(cli.version 0 "^corridor [0-9]+\\.[0-9][^ ]* \\(commit [0-9a-z-]+\\)\n" --version)
# The tagged-fluid phantom writes its truth beside the volume; render cleanses it (and says so) unless
# --no-cleansing.
corridor_cli_test(cli.phantom_tagged_fluid 0 "tagged fluid: [0-9.]+ ml in 2 pools, [0-9]+ polyps submerged.*truth in .*tagged.truth.json"
  phantom colon --dims 125x75x100 --tagged-fluid -o ${CLI_OUT}/tagged.mha)
set_tests_properties(cli.phantom_tagged_fluid PROPERTIES FIXTURES_SETUP tagged_phantom)
corridor_cli_test(cli.render_tagged 0 "corridor: tagged fluid detected: cleansing [0-9]+ ml \\(threshold[^\n]*\n.*exact 48x48"
  render ${CLI_OUT}/tagged.mha --size 48x48 --mode exact -o ${CLI_OUT}/tagged.png)
set_tests_properties(cli.render_tagged PROPERTIES FIXTURES_REQUIRED tagged_phantom)
corridor_cli_test(cli.render_tagged_unsubtracted 0 "exact 48x48"
  render ${CLI_OUT}/tagged.mha --size 48x48 --mode exact --no-cleansing -o ${CLI_OUT}/tagged_raw.png)
set_tests_properties(cli.render_tagged_unsubtracted PROPERTIES FIXTURES_REQUIRED tagged_phantom
  FAIL_REGULAR_EXPRESSION "tagged fluid detected")
# A write that fails (a full disk, injected through the durable writer's fault hook) is one error line
# naming the file and the OS reason, exit 2 (more cases: tests/io/cli_durability_test.sh).
corridor_cli_test(cli.full_disk_png 2 "^corridor: error: [^\n]*full_disk.png: cannot write it \\(No space left on device\\)\n"
  render --phantom colon --dims 48x32x40 --size 16x16 -o ${CLI_OUT}/full_disk.png)
set_tests_properties(cli.full_disk_png PROPERTIES ENVIRONMENT "CORRIDOR_WRITE_FAULT=write:1")
corridor_cli_test(cli.segments_threshold_nan 2 "^corridor: error: --threshold: value 'nan' is not a finite number"
  segments ${CLI_OUT}/none.mha --threshold nan)
# info: what a scan is (docs/reading/orientation_and_2d_tools.md); its JSON keys; a missing file.
corridor_cli_test(cli.info 0 "format +MetaImage.*patient frame +LPS .*voxel axes +i: R->L  j: A->P  k: I->S.*HU range"
  info ${CLI_OUT}/small.mha --json ${CLI_OUT}/info.json)
set_tests_properties(cli.info PROPERTIES FIXTURES_REQUIRED small_phantom FIXTURES_SETUP info_json)
add_test(NAME cli.info_json COMMAND ${CMAKE_COMMAND} -DFILE=${CLI_OUT}/info.json
  -P ${CMAKE_CURRENT_SOURCE_DIR}/check_info_json.cmake)
set_tests_properties(cli.info_json PROPERTIES LABELS "cli" FIXTURES_REQUIRED info_json)
corridor_cli_test(cli.info_missing 2 "corridor: error: [^\n]*no-such.mha: no such file" info ${CLI_OUT}/no-such.mha)
# corridor flight-quality (viewer builds): the flight settings' error on dumped poses, and a missing file.
if(CORRIDOR_BUILD_VIEWER)
  file(WRITE ${CLI_OUT}/poses.jsonl "{\"position\": [87, 52, 100], \"forward\": [0, 0, 1], \"up\": [0, -1, 0], \"view_size\": [64, 48], \"fov_deg\": 90}\n")
  corridor_cli_test(cli.flight_quality 0 "scale  refine.*\n0.250 +0 .*\n0.250 +8 " flight-quality --phantom colon
    --dims 64x40x52 --poses ${CLI_OUT}/poses.jsonl --scales 0.25 --refine 0,8 --repeat 1)
  corridor_cli_test(cli.flight_quality_missing_poses 2 "corridor: error: .*no-such-poses.jsonl: cannot read"
    flight-quality --phantom colon --dims 64x40x52 --poses ${CLI_OUT}/no-such-poses.jsonl)
endif()
# corridor pair: a supine and a prone phantom of one colon (docs/reading/supine_prone.md), scored
# against their truths; one scan without a colon (reported alone); scans of different extents (not
# linked); no path in either (an error); a missing file.
corridor_cli_test(cli.pair_phantom_supine 0 "3 polyps submerged" phantom colon --tagged-fluid --dims 125x75x100
  -o ${CLI_OUT}/pair_supine.mha)
corridor_cli_test(cli.pair_phantom_prone 0 "0 polyps submerged" phantom colon --position prone --dims 125x75x100
  -o ${CLI_OUT}/pair_prone.mha)
set_tests_properties(cli.pair_phantom_supine cli.pair_phantom_prone PROPERTIES FIXTURES_SETUP pair_phantoms)
corridor_cli_test(cli.pair 0 "landmarks matched 4 of 4.*polyps: median error"
  pair ${CLI_OUT}/pair_supine.mha ${CLI_OUT}/pair_prone.mha --json ${CLI_OUT}/pair.json)
set_tests_properties(cli.pair PROPERTIES FIXTURES_REQUIRED pair_phantoms FIXTURES_SETUP pair_json)
add_test(NAME cli.pair_json COMMAND ${CMAKE_COMMAND} -DFILE=${CLI_OUT}/pair.json -DMAX_MM=15 -DMEDIAN_MM=10
  -P ${CMAKE_CURRENT_SOURCE_DIR}/check_pair_json.cmake)
set_tests_properties(cli.pair_json PROPERTIES LABELS "cli" FIXTURES_REQUIRED pair_json)
# A scan of the same extent with no gas at all: soft tissue (uchar 65) in 32^3 voxels over 175x105x200 mm.
string(REPEAT "A" 32768 CLI_PAIR_BLANK)
file(WRITE ${CLI_OUT}/pair_blank.raw "${CLI_PAIR_BLANK}")
file(WRITE ${CLI_OUT}/pair_blank.nhdr "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 32 32 32\nspacings: 5.47 3.28 6.25\nencoding: raw\ndata file: pair_blank.raw\n")
file(WRITE ${CLI_OUT}/pair_tiny.nhdr "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 32 32 32\nspacings: 1 1 1\nencoding: raw\ndata file: pair_blank.raw\n")
corridor_cli_test(cli.pair_one_path 0 "note: [^\n]*pair_blank.nhdr: no whole-colon path.*note: not linked: only the supine scan has a whole-colon path.*supine: [0-9]+ mm, prone: no path"
  pair ${CLI_OUT}/pair_supine.mha ${CLI_OUT}/pair_blank.nhdr)
corridor_cli_test(cli.pair_incompatible 0 "note: not linked: the scans' extents differ too much for one patient"
  pair ${CLI_OUT}/pair_supine.mha ${CLI_OUT}/pair_tiny.nhdr)
set_tests_properties(cli.pair_one_path cli.pair_incompatible PROPERTIES FIXTURES_REQUIRED pair_phantoms)
corridor_cli_test(cli.pair_no_path 2 "corridor: error: [^\n]*no whole-colon path in either scan"
  pair ${CLI_OUT}/pair_blank.nhdr ${CLI_OUT}/pair_blank.nhdr)
corridor_cli_test(cli.pair_missing 2 "corridor: error: [^\n]*no-such.mha: no such file"
  pair ${CLI_OUT}/no-such.mha ${CLI_OUT}/pair_blank.nhdr)
# bench --simd: the packets on one named instruction set, said in the header; an unknown one is refused.
corridor_cli_test(cli.bench_simd 0 "packets SSE4, 4 lanes.*exact .* 0\n" bench --phantom colon --dims 64x40x52
  --frames 2 --size 64x64 --simd sse4)
corridor_cli_test(cli.bench_simd_unknown 2 "corridor: error: --simd nope: not an instruction set"
  bench --phantom colon --dims 64x40x52 --frames 2 --size 64x64 --simd nope)
