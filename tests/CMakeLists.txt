find_package(GTest REQUIRED)
include(GoogleTest)

# Shared data lives outside the project; tests that read it skip when it is absent.
add_library(fitconnect_test_support INTERFACE)
target_include_directories(fitconnect_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(fitconnect_test_support INTERFACE
  FITCONNECT_DATA_DIR="${FITCONNECT_DATA_DIR}")
target_link_libraries(fitconnect_test_support INTERFACE fitconnect GTest::gtest_main
  $<BUILD_INTERFACE:Eigen3::Eigen> fitconnect_warnings)

# fitconnect_add_test(NAME source...): one gtest executable, its cases registered with ctest.
function(fitconnect_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE fitconnect_test_support)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()


fitconnect_add_test(neighbors_test neighbors_test.cpp)
fitconnect_add_test(circle_fit_test circle_fit_test.cpp)
fitconnect_add_test(hnn_crust_test hnn_crust_test.cpp)
fitconnect_add_test(curves_test curves_test.cpp)
fitconnect_add_test(io_test io_test.cpp)
target_link_libraries(io_test PRIVATE nlohmann_json::nlohmann_json)
fitconnect_add_test(reconstruct_hnn_test reconstruct_hnn_test.cpp)

# ---- CLI smoke tests on the real binary -------------------------------------------------------
# Inputs are generated into the build folder by cli_fixture (fixture cli_inputs); each test runs one
# command line through cli/run_cli.cmake, which checks the exit code, stdout/stderr patterns and an
# optional follow-up check (cli_fixture check-*) that parses the written file back.
if(TARGET fitconnect_cli)
  add_executable(cli_fixture cli/cli_fixture.cpp)
  target_link_libraries(cli_fixture PRIVATE fitconnect nlohmann_json::nlohmann_json fitconnect_warnings)
  target_include_directories(cli_fixture PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  set(CLI_DIR ${CMAKE_CURRENT_BINARY_DIR}/cli_data)
  add_test(NAME cli_inputs COMMAND cli_fixture make ${CLI_DIR})
  set_tests_properties(cli_inputs PROPERTIES FIXTURES_SETUP cli_inputs)

  # fitconnect_cli_test(NAME ARGS a|b|c [CODE n] [STDOUT re] [STDERR re] [STDIN file]
  #                     [STDOUT_FILE file] [CHECK prog|args] [QUIET] [SETUP fixture] [REQUIRES fixture]
  #                     [SAME a|b...] [DIFFERENT a|b...])
  # SAME / DIFFERENT: pairs of files that must be byte-identical / must differ after the run.
  function(fitconnect_cli_test name)
    cmake_parse_arguments(T "QUIET" "ARGS;CODE;STDOUT;STDERR;STDIN;STDOUT_FILE;CHECK;SETUP;REQUIRES;SAME;DIFFERENT" "" ${ARGN})
    set(defs "-DEXE=$<TARGET_FILE:fitconnect_cli>" "-DARGS=${T_ARGS}")
    if(DEFINED T_CODE)
      list(APPEND defs "-DEXPECT_CODE=${T_CODE}")
    endif()
    if(DEFINED T_STDOUT)
      list(APPEND defs "-DSTDOUT_REGEX=${T_STDOUT}")
    endif()
    if(DEFINED T_STDERR)
      list(APPEND defs "-DSTDERR_REGEX=${T_STDERR}")
    endif()
    if(DEFINED T_STDIN)
      list(APPEND defs "-DSTDIN_FILE=${T_STDIN}")
    endif()
    if(DEFINED T_STDOUT_FILE)
      list(APPEND defs "-DSTDOUT_FILE=${T_STDOUT_FILE}")
    endif()
    if(DEFINED T_CHECK)
      list(APPEND defs "-DCHECK=$<TARGET_FILE:cli_fixture>|${T_CHECK}")
    endif()
    if(T_QUIET)
      list(APPEND defs "-DSTDERR_EMPTY=1")
    endif()
    foreach(mode SAME DIFFERENT)
      if(DEFINED T_${mode})
        list(APPEND defs "-D${mode}=${T_${mode}}")
      endif()
    endforeach()
    add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} ${defs} -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_cli.cmake)
    set(fixtures cli_inputs ${T_REQUIRES})
    set_tests_properties(${name} PROPERTIES FIXTURES_REQUIRED "${fixtures}")
    if(DEFINED T_SETUP)
      set_tests_properties(${name} PROPERTIES FIXTURES_SETUP ${T_SETUP})
    endif()
  endfunction()

  set(D ${CLI_DIR})
  set(HNN --method|hnn-crust)
  # Program-level options and usage errors.
  fitconnect_cli_test(cli_version ARGS --version STDOUT "^fitconnect [0-9]+\\.[0-9]+\\.[0-9]+\n$")
  # The references list every option the program's help lists (docs/cli.md, docs/toolkit.md).
  set(_documented reconstruct|${PROJECT_SOURCE_DIR}/docs/cli.md sample|${PROJECT_SOURCE_DIR}/docs/toolkit.md
      eval|${PROJECT_SOURCE_DIR}/docs/toolkit.md)
  if(TARGET fitconnect_render)
    list(APPEND _documented render|${PROJECT_SOURCE_DIR}/docs/cli.md)
  endif()
  foreach(pair IN LISTS _documented)
    string(REPLACE "|" ";" pair "${pair}")
    list(GET pair 0 command)
    list(GET pair 1 doc)
    add_test(NAME cli_options_documented_${command}
      COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:fitconnect_cli> -DCOMMAND=${command} -DDOC=${doc}
              -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/options_documented.cmake)
  endforeach()
  fitconnect_cli_test(cli_help ARGS --help STDOUT "Example: fitconnect reconstruct.*Usage: fitconnect.*reconstruct.*COMMAND --help")
  fitconnect_cli_test(cli_reconstruct_help ARGS reconstruct|--help
    STDOUT "INPUT.*-o,--output.*--format.*--method.*--no-denoise.*--details.*--quiet.*--max-points.*Examples:.*fitconnect reconstruct points.xy -o curves.json")
  fitconnect_cli_test(cli_no_command CODE 2 STDERR "subcommand is required")
  fitconnect_cli_test(cli_unknown_option ARGS reconstruct|${D}/circle.xy|--bogus CODE 2)
  fitconnect_cli_test(cli_unknown_method ARGS reconstruct|${D}/circle.xy|--method|magic CODE 2 STDERR "magic")
  fitconnect_cli_test(cli_format_needs_output ARGS reconstruct|${D}/circle.xy|--format|obj CODE 2 STDERR "--output")
  fitconnect_cli_test(cli_unknown_output_extension ARGS reconstruct|${D}/circle.xy|${HNN}|-o|${D}/out.png
    CODE 2 STDERR "cannot tell the output format from '.*out.png'")
  fitconnect_cli_test(cli_max_points ARGS reconstruct|${D}/circle.xy|${HNN}|--max-points|10
    CODE 2 STDERR "circle.xy:12: more than the limit of 10 points \\(ReadOptions::max_points, CLI --max-points\\)")

  # HNN-Crust end to end (issue 2 "Done when"): right number of closed curves, each visiting
  # every sample once, in order.
  fitconnect_cli_test(cli_summary_circle ARGS reconstruct|${D}/circle.xy|${HNN}
    STDOUT "1000 points -> 1 curve \\(1 closed, 0 open\\) by hnn-crust in .*curve 0: closed, 1000 vertices.*removed: 0 points")
  foreach(shape circle ellipse two_curves)
    fitconnect_cli_test(cli_hnn_${shape} ARGS reconstruct|${D}/${shape}.xy|${HNN}|-o|${D}/${shape}.json
      STDOUT "wrote .*${shape}.json" CHECK "check-order|${shape}|${D}/${shape}.json")
  endforeach()

  # Input variants.
  fitconnect_cli_test(cli_stdin ARGS reconstruct|-|${HNN} STDIN ${D}/small_circle.xy
    STDOUT "64 points -> 1 curve \\(1 closed")
  fitconnect_cli_test(cli_csv_with_header ARGS reconstruct|${D}/small_circle.csv|${HNN}
    STDOUT "64 points -> 1 curve \\(1 closed")
  fitconnect_cli_test(cli_binary_ply ARGS reconstruct|${D}/small_circle.ply|${HNN}
    STDOUT "64 points -> 1 curve \\(1 closed")

  # Bad input: message on stderr, exit code 2.
  fitconnect_cli_test(cli_missing_file ARGS reconstruct|${D}/no_such.xy CODE 2
    STDERR "^fitconnect: error: .*no_such.xy: no such file\n$")
  fitconnect_cli_test(cli_input_is_folder ARGS reconstruct|${D} CODE 2 STDERR "cli_data: is a folder")
  fitconnect_cli_test(cli_empty_file ARGS reconstruct|${D}/empty.xy CODE 2
    STDERR "empty.xy: no points \\(the file is empty\\)")
  fitconnect_cli_test(cli_not_a_number ARGS reconstruct|${D}/bad_line.xy CODE 2
    STDERR "bad_line.xy:4: not a number: 'oops'")
  fitconnect_cli_test(cli_nan ARGS reconstruct|${D}/nan.xy CODE 2
    STDERR "nan.xy:3: coordinate is NaN or infinite: 'nan'")
  fitconnect_cli_test(cli_infinity ARGS reconstruct|${D}/inf.xy CODE 2
    STDERR "inf.xy:2: coordinate is NaN or infinite: 'inf'")
  fitconnect_cli_test(cli_ply_lying_count ARGS reconstruct|${D}/lying.ply CODE 2
    STDERR "lying.ply:3: PLY header declares 4000000000 'vertex' elements, but only 8 bytes follow")
  fitconnect_cli_test(cli_ply_truncated ARGS reconstruct|${D}/truncated.ply CODE 2
    STDERR "truncated.ply:[0-9]+: PLY header declares 64 .*truncated file or wrong count")
  # Hostile files (issue 9; the library-level cases are in hostile_test.cpp).
  fitconnect_cli_test(cli_nul_bytes ARGS reconstruct|${D}/nul.xy CODE 2
    STDERR "nul.xy:3: not a number: '3\\?'\n$")
  fitconnect_cli_test(cli_invalid_utf8 ARGS reconstruct|${D}/bad_utf8.xy CODE 2
    STDERR "bad_utf8.xy:2: not a number: '\\?")
  fitconnect_cli_test(cli_10mb_line ARGS reconstruct|${D}/long_line.xy CODE 2
    STDERR "long_line.xy:2: expected two coordinates 'x y', found one: 'z+\\.\\.\\.'\n$")
  fitconnect_cli_test(cli_10mb_comment ARGS reconstruct|${D}/long_comment.xy|${HNN}
    STDOUT "64 points -> 1 curve \\(1 closed")
  fitconnect_cli_test(cli_ply_max_points ARGS reconstruct|${D}/small_circle.ply|--max-points|10 CODE 2
    STDERR "small_circle.ply:3: more than the limit of 10 points")
  # The work limit: a clear error, exit 2, and no output file.
  fitconnect_cli_test(cli_work_limit
    ARGS reconstruct|${D}/small_circle.xy|--max-work|10|-o|${D}/work_limited.json CODE 2
    STDERR "over the work limit of 10 \\(Options::max_operations, --max-work\\)"
    CHECK "absent|${D}/work_limited.json")
  fitconnect_cli_test(cli_pass_limit
    ARGS reconstruct|${D}/noisy_circle.xy|--max-passes|1
    STDOUT "note: stopped at the pass limit \\(1 pass, --max-passes\\): the result is partial; raise --max-passes\n")
  # A cap of 10,000 passes or more is met by noise-free T-junctions under REF's growth of open
  # ends: the note says so, and names the method that keeps them whole (the T of 1,800 samples
  # needed 18,790 passes before its free ends settled at once, docs/algorithm.md "Ends of
  # noise-free curves"; now 1,800, and this one of 10,500 more than 10,000).
  fitconnect_cli_test(cli_pass_limit_t_junction
    ARGS reconstruct|${D}/t_junction_large.xy|--ref-open-ends|--max-passes|10000
    # Stats::passes counts the most passes of one tile plus those over all samples (13,705): the
    # note says the limit bounds each phase.
    STDOUT "note: stopped at the pass limit \\([0-9]+ passes in all, the tile phase's included; --max-passes 10000 bounds each phase\\): the result is partial; raise --max-passes\\. So many passes are needed by noise-free drawings with T-junctions or crossings \\(README, Known limitations; --method hnn-crust keeps those whole\\)")
  # 10^4 passes of an end growing one neighbour a pass: 4 s here, 47 s under ASan, 250 s under
  # TSan, which is there for the threads while this tests the CLI's note; scripts/sanitize.sh
  # leaves the label "long" out of the TSan run.
  set_tests_properties(cli_pass_limit_t_junction PROPERTIES LABELS long)
  # Clean curves are spared from fits that are not clean (Options::spare_clean_curves): on the
  # noise-free T most samples stay on curves; REF's purges eat it from its ends where its ends
  # grow as REF's do (--ref-open-ends: clean ends are bounded otherwise, and stop short of the
  # junction).
  fitconnect_cli_test(cli_spare_clean_curves
    ARGS reconstruct|${D}/t_junction.xy|-o|${D}/t_spared.json
    CHECK "check-kept|${D}/t_spared.json|1300|1800")
  fitconnect_cli_test(cli_ref_purges
    ARGS reconstruct|${D}/t_junction.xy|--ref-purges|--ref-open-ends|-o|${D}/t_ref_purges.json
    CHECK "check-kept|${D}/t_ref_purges.json|0|900")
  # REF's growth rule: accepted, and the same curves on a small input (no end reaches 1,024).
  fitconnect_cli_test(cli_ref_open_ends
    ARGS reconstruct|${D}/noisy_circle.xy|--ref-open-ends
    STDOUT "1000 points -> 1 curve \\(1 closed, 0 open\\).*curve 0: closed, 179 vertices")
  # REF's schedule: accepted, and the same curves as the default tiled one on an input of one tile.
  fitconnect_cli_test(cli_schedule_reference
    ARGS reconstruct|${D}/noisy_circle.xy|--schedule|reference
    STDOUT "1000 points -> 1 curve \\(1 closed, 0 open\\).*curve 0: closed, 179 vertices")
  fitconnect_cli_test(cli_unknown_schedule ARGS reconstruct|${D}/circle.xy|--schedule|zigzag CODE 2
    STDERR "--schedule.*zigzag")
  fitconnect_cli_test(cli_output_in_missing_folder
    ARGS reconstruct|${D}/small_circle.xy|${HNN}|-o|${D}/no_such_folder/out.json CODE 2
    STDERR "folder '.*no_such_folder' does not exist" CHECK "absent|${D}/no_such_folder")
  # Fewer than 3 points and degenerate sets: not errors (documented in docs/cli.md).
  fitconnect_cli_test(cli_one_point ARGS reconstruct|${D}/one.xy|${HNN}
    STDOUT "1 point -> 0 curves.*removed: 1 point\n")
  fitconnect_cli_test(cli_two_points ARGS reconstruct|${D}/two.xy|${HNN}
    STDOUT "2 points -> 1 curve \\(0 closed, 1 open\\).*curve 0: open, 2 vertices")
  fitconnect_cli_test(cli_identical_points ARGS reconstruct|${D}/same.xy|${HNN}
    STDOUT "5 points -> 0 curves.*removed: 5 points \\(4 exact duplicates merged\\)")
  fitconnect_cli_test(cli_duplicates ARGS reconstruct|${D}/duplicates.xy|${HNN}
    STDOUT "110 points -> 1 curve \\(1 closed.*curve 0: closed, 100 vertices.*removed: 10 points \\(10 exact duplicates merged\\)")

  # Output formats, each parsed back by cli_fixture.
  # Several inputs in one run: each result in the -o folder as STEM.EXT, byte-identical to the
  # result of its own run; a bad input is reported and skipped (exit 2, the others written);
  # names that would collide, a missing folder, -o -, '-' and --render are refused before any run.
  fitconnect_cli_test(cli_batch_single_circle ARGS reconstruct|${D}/circle.xy|-o|${D}/single_circle.xy
    SETUP cli_batch_single)
  fitconnect_cli_test(cli_batch_single_noisy ARGS reconstruct|${D}/noisy_circle.xy|-o|${D}/single_noisy.xy
    SETUP cli_batch_single)
  fitconnect_cli_test(cli_batch ARGS reconstruct|${D}/circle.xy|${D}/noisy_circle.xy|-o|${D}/batch|--format|xy
    STDOUT "circle\\.xy: [0-9]+ points -> 1 curve.*wrote .*batch/circle\\.xy\n.*noisy_circle\\.xy: [0-9]+ points -> .*wrote .*batch/noisy_circle\\.xy\n$"
    SAME "${D}/batch/circle.xy|${D}/single_circle.xy|${D}/batch/noisy_circle.xy|${D}/single_noisy.xy"
    REQUIRES cli_batch_single)
  fitconnect_cli_test(cli_batch_skips_bad_input
    ARGS reconstruct|${D}/circle.xy|${D}/bad_line.xy|${D}/noisy_circle.xy|--no-denoise|-o|${D}/batch_skip
    CODE 2 STDERR "bad_line\\.xy:4: not a number: 'oops'\nfitconnect: 1 of 3 INPUTs failed"
    STDOUT "wrote .*batch_skip/noisy_circle\\.json\n$"
    CHECK "check-json|${D}/batch_skip/noisy_circle.json|${D}/noisy_circle.xy")
  fitconnect_cli_test(cli_batch_all_fail ARGS reconstruct|${D}/circle.xy|${D}/ellipse.xy|--max-work|10
    CODE 2 STDERR "circle\\.xy: fitconnect: stopped after fitting.*ellipse\\.xy: fitconnect: stopped after fitting.*fitconnect: all 2 INPUTs failed\n$")
  fitconnect_cli_test(cli_batch_same_stem ARGS reconstruct|${D}/small_circle.xy|${D}/small_circle.csv|-o|${D}/batch_same
    CODE 2 STDERR "small_circle\\.xy and .*small_circle\\.csv would both be written to .*small_circle\\.json"
    CHECK "absent|${D}/batch_same/small_circle.json")
  fitconnect_cli_test(cli_batch_overwrites_input ARGS reconstruct|${D}/circle.xy|${D}/ellipse.xy|-o|${D}|--format|xy
    CODE 2 STDERR "would overwrite the INPUT .*circle\\.xy")
  fitconnect_cli_test(cli_batch_needs_folder ARGS reconstruct|${D}/circle.xy|${D}/ellipse.xy|-o|${D}/no_such_folder
    CODE 2 STDERR "with 2 INPUTs, -o must name an existing folder")
  fitconnect_cli_test(cli_batch_no_stdout ARGS reconstruct|${D}/circle.xy|${D}/ellipse.xy|-o|-
    CODE 2 STDERR "-o - writes one INPUT's result")
  fitconnect_cli_test(cli_batch_no_stdin ARGS reconstruct|${D}/circle.xy|-
    CODE 2 STDERR "standard input \\('-'\\) can only be the one INPUT")
  fitconnect_cli_test(cli_write_json ARGS reconstruct|${D}/small_circle.xy|${HNN}|-o|${D}/rt.json
    CHECK "check-json|${D}/rt.json|${D}/small_circle.xy" SETUP cli_rt_json)
  fitconnect_cli_test(cli_roundtrip_obj ARGS reconstruct|${D}/small_circle.xy|${HNN}|-o|${D}/rt.obj
    CHECK "check-obj|${D}/rt.obj|${D}/rt.json" REQUIRES cli_rt_json)
  fitconnect_cli_test(cli_roundtrip_svg ARGS reconstruct|${D}/small_circle.xy|${HNN}|-o|${D}/rt.svg
    CHECK "check-svg|${D}/rt.svg|${D}/rt.json" REQUIRES cli_rt_json)
  fitconnect_cli_test(cli_roundtrip_geojson ARGS reconstruct|${D}/small_circle.xy|${HNN}|-o|${D}/rt.geojson
    CHECK "check-geojson|${D}/rt.geojson|${D}/rt.json" REQUIRES cli_rt_json)
  fitconnect_cli_test(cli_stdout_json ARGS reconstruct|${D}/small_circle.xy|${HNN}|-o|-
    STDOUT "^\\{\"format\":\"fitconnect\",\"version\":1," STDERR "64 points -> 1 curve"
    STDOUT_FILE ${D}/stdout.json CHECK "check-json|${D}/stdout.json|${D}/small_circle.xy")
  fitconnect_cli_test(cli_stdout_obj ARGS reconstruct|${D}/small_circle.xy|${HNN}|-o|-|--format|obj
    STDOUT "^# fitconnect[^\n]*\no curve0 # closed\nv " STDOUT_FILE ${D}/stdout.obj
    CHECK "check-obj|${D}/stdout.obj|${D}/rt.json" REQUIRES cli_rt_json)
  fitconnect_cli_test(cli_details ARGS reconstruct|${D}/small_circle.xy|${HNN}|--details|-o|-
    STDOUT "\"samples\":\\[\\{\"class\":\"curve\",\"curve\":0,")
  fitconnect_cli_test(cli_progress ARGS reconstruct|${D}/small_circle.xy|--progress
    STDERR "fitconnect: +[0-9]+% of samples settled")
  fitconnect_cli_test(cli_fitconnect_default ARGS reconstruct|${D}/circle.xy
    STDOUT "1000 points -> 1 curve \\(1 closed, 0 open\\) by fitconnect")
  fitconnect_cli_test(cli_quiet ARGS reconstruct|${D}/small_circle.xy|${HNN}|--quiet|-o|${D}/quiet.json
    STDOUT "^$" QUIET CHECK "check-json|${D}/quiet.json|${D}/small_circle.xy")
endif()

# ---- install(EXPORT): a consumer project finds and links the installed package ----------------
add_test(NAME find_package_consumer
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/find_package_consumer
          "-DGENERATOR=${CMAKE_GENERATOR}" -DCXX=${CMAKE_CXX_COMPILER} -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
          # a sanitizer build (preset asan) needs the same flags in the consumer to link
          "-DCXX_FLAGS=${CMAKE_CXX_FLAGS}" "-DLINK_FLAGS=${CMAKE_EXE_LINKER_FLAGS}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/find_package/run.cmake)
set_tests_properties(find_package_consumer PROPERTIES PASS_REGULAR_EXPRESSION "consumer ok: fitconnect"
                     TIMEOUT 300)
fitconnect_add_test(metrics_test metrics_test.cpp)
fitconnect_add_test(svg_test svg_test.cpp)
fitconnect_add_test(sample_test sample_test.cpp)

if(TARGET fitconnect_render)
  fitconnect_add_test(render_test render_test.cpp)
  # cairo also decodes the PNGs the tests check pixel by pixel.
  target_link_libraries(render_test PRIVATE fitconnect_render PkgConfig::CAIRO)
  # GCC 12 at -O3 reports std::regex's internal std::function as maybe uninitialised (a false
  # positive inside libstdc++'s headers, GCC bug 105616); the test's own code is unaffected.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(render_test PRIVATE -Wno-maybe-uninitialized)
  endif()
endif()

# ---- CLI smoke tests of the pictures (`render`, `reconstruct --render`) -------------------------
# They reuse the CLI test helper and inputs above; the pixels themselves are tested in render_test.
if(TARGET fitconnect_cli AND TARGET fitconnect_render AND COMMAND fitconnect_cli_test)
  set(R ${CLI_DIR})
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/cli_render_truth.json
       "{\"polylines\": [{\"points\": [[1, 0], [0, 1], [-1, 0], [0, -1]], \"closed\": true}]}\n")
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/cli_render_bad_truth.json "{\"polylines\": [[[1, 0], [0]]]}\n")
  fitconnect_cli_test(cli_render_reconstruct
    ARGS reconstruct|${R}/small_circle.xy|--method|hnn-crust|--details|-o|${R}/pic.json|--render|${R}/pic.png|--layers|points,curves,fits,noise
    STDOUT "wrote .*pic.json.*wrote .*pic.png" SETUP cli_render_json)
  fitconnect_cli_test(cli_render_default_output ARGS render|${R}/pic.json|--input|${R}/small_circle.xy
    STDOUT "^wrote .*pic.png\n$" REQUIRES cli_render_json)
  foreach(ext svg pdf)
    fitconnect_cli_test(cli_render_${ext}
      ARGS render|${R}/pic.json|--input|${R}/small_circle.xy|-o|${R}/pic.${ext}|--size|300|--color-by|closure
      STDOUT "wrote .*pic.${ext}" REQUIRES cli_render_json)
  endforeach()
  fitconnect_cli_test(cli_render_truth
    ARGS render|${R}/pic.json|--input|${R}/small_circle.xy|-o|${R}/truth.png|--truth|${CMAKE_CURRENT_BINARY_DIR}/cli_render_truth.json
    STDOUT "wrote .*truth.png" REQUIRES cli_render_json)
  fitconnect_cli_test(cli_render_bad_truth
    ARGS render|${R}/pic.json|--input|${R}/small_circle.xy|-o|${R}/bad.png|--truth|${CMAKE_CURRENT_BINARY_DIR}/cli_render_bad_truth.json
    CODE 2 STDERR "cli_render_bad_truth.json: polyline 0: a point must be" REQUIRES cli_render_json
    CHECK "absent|${R}/bad.png")
  fitconnect_cli_test(cli_render_bad_extension ARGS render|${R}/pic.json|--input|${R}/small_circle.xy|-o|${R}/pic.jpg
    CODE 2 STDERR "unknown picture extension '.jpg'" REQUIRES cli_render_json)
  fitconnect_cli_test(cli_render_wrong_input ARGS render|${R}/pic.json|--input|${R}/circle.xy|-o|${R}/wrong.png
    CODE 2 STDERR "was it computed from this input" REQUIRES cli_render_json CHECK "absent|${R}/wrong.png")
  # An error raised inside the plugin (here the picture's folder does not exist) reaches the user
  # as any other: exit 2 and the message, not an abort (render_plugin.h: no exception crosses).
  fitconnect_cli_test(cli_render_plugin_error
    ARGS reconstruct|${R}/small_circle.xy|--method|hnn-crust|-o|${R}/plugin_error.json|--render|${R}/no_such_folder/p.png
    CODE 2 STDERR "no_such_folder/p.png: cannot create the file" CHECK "absent|${R}/plugin_error.json")
  fitconnect_cli_test(cli_render_bad_layer ARGS reconstruct|${R}/small_circle.xy|--method|hnn-crust|--render|${R}/l.png|--layers|points,bogus
    CODE 2 STDERR "unknown layer 'bogus'" CHECK "absent|${R}/l.png")
  fitconnect_cli_test(cli_render_one_input ARGS reconstruct|${R}/small_circle.xy|${R}/circle.xy|--render|${R}/two.png
    CODE 2 STDERR "--render draws one INPUT" CHECK "absent|${R}/two.png")
  fitconnect_cli_test(cli_render_layers_need_render ARGS reconstruct|${R}/small_circle.xy|--layers|points
    CODE 2 STDERR "--render")
  # The renderer is a plugin: a run without a picture does not load cairo (the dynamic loader's
  # own log of the files it loads), one with a picture does, and without the plugin a picture
  # fails before the run, with no output written.
  add_test(NAME cli_run_without_picture_loads_no_cairo
    COMMAND sh -c "LD_DEBUG=files \"$0\" reconstruct \"$1\" --method hnn-crust -o \"$2\" 2>&1 >/dev/null"
            $<TARGET_FILE:fitconnect_cli> ${R}/small_circle.xy ${R}/nocairo.json)
  set_tests_properties(cli_run_without_picture_loads_no_cairo PROPERTIES
    FIXTURES_REQUIRED cli_inputs FAIL_REGULAR_EXPRESSION "libcairo"
    PASS_REGULAR_EXPRESSION "file=libc\\.so\\.6")
  add_test(NAME cli_run_with_picture_loads_cairo
    COMMAND sh -c "LD_DEBUG=files \"$0\" reconstruct \"$1\" --method hnn-crust -o \"$2\" --render \"$3\" 2>&1 >/dev/null"
            $<TARGET_FILE:fitconnect_cli> ${R}/small_circle.xy ${R}/cairo.json ${R}/cairo.png)
  set_tests_properties(cli_run_with_picture_loads_cairo PROPERTIES
    FIXTURES_REQUIRED cli_inputs PASS_REGULAR_EXPRESSION "file=.*fitconnect-render\\.so.*file=libcairo")
  fitconnect_cli_test(cli_render_missing_plugin
    ARGS reconstruct|${R}/small_circle.xy|--method|hnn-crust|-o|${R}/noplugin.json|--render|${R}/noplugin.png
    CODE 2 STDERR "renderer plugin fitconnect-render.so, which could not be loaded.*no_such_plugin.so"
    CHECK "absent|${R}/noplugin.json")
  fitconnect_cli_test(cli_render_command_missing_plugin
    ARGS render|${R}/pic.json|--input|${R}/small_circle.xy|-o|${R}/noplugin2.png
    CODE 2 STDERR "renderer plugin fitconnect-render.so" REQUIRES cli_render_json
    CHECK "absent|${R}/noplugin2.png")
  set_tests_properties(cli_render_missing_plugin cli_render_command_missing_plugin PROPERTIES
    ENVIRONMENT "FITCONNECT_RENDER_PLUGIN=${R}/no_such_plugin.so")
endif()
fitconnect_add_test(fitconnect_test fitconnect_test.cpp)
fitconnect_add_test(fitconnect_data_test fitconnect_data_test.cpp)
fitconnect_add_test(connect_stages_test connect_stages_test.cpp)
fitconnect_add_test(blend_test blend_test.cpp)
fitconnect_add_test(spatial_order_test spatial_order_test.cpp)
fitconnect_add_test(huge_pages_test huge_pages_test.cpp)
fitconnect_add_test(work_set_test work_set_test.cpp)
fitconnect_add_test(pass_fits_test pass_fits_test.cpp)
fitconnect_add_test(tile_phase_test tile_phase_test.cpp)
fitconnect_add_test(parallel_test parallel_test.cpp)

# ---- CLI smoke tests of the toolkit (`sample`, `eval`, issue 5) ---------------------------------
# Bad input exits 2 with a clear message and writes nothing; a seed gives byte-identical files;
# sample -> reconstruct -> eval of a clean circle scores coverage ~1. The numbers themselves are
# tested in sample_test and metrics_test.
if(TARGET fitconnect_cli AND COMMAND fitconnect_cli_test)
  set(S ${CLI_DIR})
  fitconnect_cli_test(cli_sample_help ARGS sample|--help
    STDOUT "SHAPE.*--count.*--spacing.*--eps.*--noise.*--noise-model.*--noise-profile.*--outliers.*--seed.*--ordered.*Examples:")
  fitconnect_cli_test(cli_eval_help ARGS eval|--help STDOUT "RESULT.*--truth.*--json.*--tolerance.*--step")
  # Bad usage and bad input: exit 2, a message naming the problem, no file left behind.
  fitconnect_cli_test(cli_sample_unknown_shape ARGS sample|hexagon|-o|${S}/bad.xy CODE 2
    STDERR "^fitconnect: error: unknown shape 'hexagon' \\(expected circle, ellipse, rectangle, rhombus, sine, spiral, svg or polyline\\)\n$"
    CHECK "absent|${S}/bad.xy")
  fitconnect_cli_test(cli_sample_needs_output ARGS sample|circle CODE 2 STDERR "--output is required")
  fitconnect_cli_test(cli_sample_svg_needs_file ARGS sample|svg|-o|${S}/bad.xy CODE 2
    STDERR "sample svg needs a FILE" CHECK "absent|${S}/bad.xy")
  fitconnect_cli_test(cli_sample_circle_takes_no_file ARGS sample|circle|${S}/circle.xy|-o|${S}/bad.xy CODE 2
    STDERR "sample circle takes no FILE" CHECK "absent|${S}/bad.xy")
  fitconnect_cli_test(cli_sample_missing_svg ARGS sample|svg|${S}/no_such.svg|-o|${S}/bad.xy CODE 2
    STDERR "no_such.svg: cannot open SVG file" CHECK "absent|${S}/bad.xy")
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/cli_bad.svg "<svg><path d=\"M 0 0 L 1\"/></svg>\n")
  fitconnect_cli_test(cli_sample_malformed_svg ARGS sample|svg|${CMAKE_CURRENT_BINARY_DIR}/cli_bad.svg|-o|${S}/bad.xy
    CODE 2 STDERR "cli_bad.svg:1: " CHECK "absent|${S}/bad.xy")
  fitconnect_cli_test(cli_sample_count_and_eps ARGS sample|circle|--count|10|--eps|0.3|-o|${S}/bad.xy CODE 2
    STDERR "excludes" CHECK "absent|${S}/bad.xy")
  fitconnect_cli_test(cli_sample_bad_noise ARGS sample|circle|--noise|0.3parsec|-o|${S}/bad.xy CODE 2
    STDERR "bad amount '0.3parsec' \\(expected a number, optionally with suffix diag or lfs" CHECK "absent|${S}/bad.xy")
  fitconnect_cli_test(cli_sample_bad_noise_model ARGS sample|circle|--noise-model|laplace|-o|${S}/bad.xy CODE 2
    STDERR "laplace" CHECK "absent|${S}/bad.xy")
  fitconnect_cli_test(cli_sample_spacing_in_lfs ARGS sample|circle|--spacing|0.1lfs|-o|${S}/bad.xy CODE 2
    STDERR "a spacing relative to lfs is ε-sampling: use eps" CHECK "absent|${S}/bad.xy")
  fitconnect_cli_test(cli_sample_zero_radius ARGS sample|circle|--radius|0|-o|${S}/bad.xy CODE 2
    STDERR "radius must be positive" CHECK "absent|${S}/bad.xy")
  fitconnect_cli_test(cli_sample_jitter_range ARGS sample|circle|--jitter|2|-o|${S}/bad.xy CODE 2
    STDERR "--jitter" CHECK "absent|${S}/bad.xy")
  fitconnect_cli_test(cli_sample_missing_folder ARGS sample|circle|-o|${S}/no_such_folder/p.xy CODE 2
    STDERR "no_such_folder/p.xy: folder does not exist" CHECK "absent|${S}/no_such_folder")

  # Same seed, same bytes (points and truth); another seed, other points.
  set(SEED_ARGS sample|ellipse|--count|300|--noise|0.02|--noise-model|gauss|--outliers|0.1|--jitter|0.5)
  fitconnect_cli_test(cli_sample_seed_first ARGS ${SEED_ARGS}|--seed|7|-o|${S}/seed_a.xy|--truth|${S}/seed_a.json
    STDERR "sampled 330 points \\(30 outliers\\) from ellipse \\(1 curve\\) into .*seed_a.xy, truth in .*seed_a.json"
    SETUP cli_sample_seed)
  fitconnect_cli_test(cli_sample_seed_same ARGS ${SEED_ARGS}|--seed|7|-o|${S}/seed_b.xy|--truth|${S}/seed_b.json
    SAME "${S}/seed_a.xy|${S}/seed_b.xy|${S}/seed_a.json|${S}/seed_b.json" REQUIRES cli_sample_seed)
  fitconnect_cli_test(cli_sample_seed_other ARGS ${SEED_ARGS}|--seed|8|-o|${S}/seed_c.xy
    DIFFERENT "${S}/seed_a.xy|${S}/seed_c.xy" REQUIRES cli_sample_seed)
  # The same for ε-sampling of a shared SVG with noise relative to lfs (skipped without the data).
  if(EXISTS ${FITCONNECT_DATA_DIR}/svg/blob2.svg)
    set(SVG_ARGS sample|svg|${FITCONNECT_DATA_DIR}/svg/blob2.svg|--eps|0.3|--noise|1/3lfs|--seed|3)
    fitconnect_cli_test(cli_sample_svg_first ARGS ${SVG_ARGS}|-o|${S}/svg_a.xy|--truth|${S}/svg_a.json
      STDERR "from svg \\(1 curve\\)" SETUP cli_sample_svg)
    fitconnect_cli_test(cli_sample_svg_same ARGS ${SVG_ARGS}|-o|${S}/svg_b.xy|--truth|${S}/svg_b.json
      SAME "${S}/svg_a.xy|${S}/svg_b.xy|${S}/svg_a.json|${S}/svg_b.json" REQUIRES cli_sample_svg)
  endif()
  fitconnect_cli_test(cli_sample_stdout ARGS sample|rectangle|--count|4|--ordered|-o|-
    STDOUT "^-1 -0\\.5\n[-0-9.e]+ [-0-9.e]+\n[-0-9.e]+ [-0-9.e]+\n[-0-9.e]+ [-0-9.e]+\n$" QUIET)

  # Outliers of their own fit: a spiral with 1 % outliers (seed 4), where REF's rules
  # (--ref-outliers, with --ref-end-fits: REF's rules for both) let outliers link and pull the
  # curve out to them (precision 0.87, Hausdorff 0.24 against the truth); removed, the curve stays
  # on the spiral.
  fitconnect_cli_test(cli_outliers_sample ARGS sample|spiral|--count|5000|--outliers|0.01|--seed|4|-o|${S}/outl.xy|--truth|${S}/outl_truth.json
    STDERR "sampled 5050 points \\(50 outliers\\) from spiral" SETUP cli_outliers_sample)
  fitconnect_cli_test(cli_outliers_default ARGS reconstruct|${S}/outl.xy|-o|${S}/outl_default.json
    STDOUT "5050 points -> 1 curve" REQUIRES cli_outliers_sample SETUP cli_outliers_default)
  fitconnect_cli_test(cli_outliers_ref ARGS reconstruct|${S}/outl.xy|--ref-outliers|--ref-end-fits|--ref-purges|-o|${S}/outl_ref.json
    STDOUT "5050 points -> 1 curve" DIFFERENT "${S}/outl_default.json|${S}/outl_ref.json"
    REQUIRES cli_outliers_default)
  fitconnect_cli_test(cli_outliers_eval ARGS eval|${S}/outl_default.json|--truth|${S}/outl_truth.json|--json
    STDOUT "\"hausdorff\": (0\\.00[0-9]*|[0-9.]+e-[0-9]+),.*\"precision\": (1\\.0[0-9]*|0\\.99[0-9]*),"
    REQUIRES cli_outliers_default)

  # Local blending (Options::local_blend): on a noisy open sine the ends' grown fits are left out
  # and the curve stays on its truth; --ref-blend blends with them (positions differ, the same
  # curve) and flattens it.
  fitconnect_cli_test(cli_blend_sample ARGS sample|sine|--count|500|--noise|0.002|-o|${S}/bsine.xy|--truth|${S}/bsine_truth.json
    STDERR "sampled 500 points \\(0 outliers\\) from sine" SETUP cli_blend_sample)
  fitconnect_cli_test(cli_blend_local ARGS reconstruct|${S}/bsine.xy|-o|${S}/bsine_local.json
    STDOUT "500 points -> 1 curve \\(0 closed, 1 open\\)" REQUIRES cli_blend_sample SETUP cli_blend_local)
  fitconnect_cli_test(cli_blend_ref ARGS reconstruct|${S}/bsine.xy|--ref-blend|-o|${S}/bsine_ref.json
    STDOUT "500 points -> 1 curve \\(0 closed, 1 open\\)" DIFFERENT "${S}/bsine_local.json|${S}/bsine_ref.json"
    REQUIRES cli_blend_local SETUP cli_blend_ref)
  fitconnect_cli_test(cli_blend_local_eval ARGS eval|${S}/bsine_local.json|--truth|${S}/bsine_truth.json|--json
    STDOUT "\"precision\": (1\\.0[0-9]*|0\\.99[0-9]*),"
    REQUIRES cli_blend_local)
  fitconnect_cli_test(cli_blend_ref_eval ARGS eval|${S}/bsine_ref.json|--truth|${S}/bsine_truth.json|--json
    STDOUT "\"precision\": 0\\.[0-8][0-9]*,"
    REQUIRES cli_blend_ref)

  # sample -> reconstruct -> eval on a clean circle: one closed curve, coverage ~1.
  fitconnect_cli_test(cli_pipeline_sample ARGS sample|circle|--count|200|-o|${S}/clean.xy|--truth|${S}/clean_truth.json
    STDERR "sampled 200 points \\(0 outliers\\) from circle" SETUP cli_pipeline_sample)
  fitconnect_cli_test(cli_pipeline_reconstruct ARGS reconstruct|${S}/clean.xy|-o|${S}/clean_out.json
    STDOUT "200 points -> 1 curve \\(1 closed, 0 open\\)" REQUIRES cli_pipeline_sample SETUP cli_pipeline_result)
  fitconnect_cli_test(cli_pipeline_eval_json ARGS eval|${S}/clean_out.json|--truth|${S}/clean_truth.json|--json
    STDOUT "\"closed_agreements\": 1,.*\"coverage\": (1\\.0|0\\.99[0-9]*),.*\"matched_truth\": 1,.*\"output_curves\": 1,.*\"precision\": (1\\.0|0\\.99[0-9]*),"
    REQUIRES cli_pipeline_result)
  fitconnect_cli_test(cli_pipeline_eval_text ARGS eval|${S}/clean_out.json|--truth|${S}/clean_truth.json
    STDOUT "curves: +1 found, 1 true, 1 matched.*manifold: +yes.*coverage: +(1|0\\.99[0-9]*)\n.*Table 2 \\(circle\\): +max 0\\.00"
    REQUIRES cli_pipeline_result)

  # eval: bad usage and unreadable files exit 2.
  fitconnect_cli_test(cli_eval_needs_truth ARGS eval|${S}/clean_out.json CODE 2 STDERR "--truth is required")
  fitconnect_cli_test(cli_eval_missing_result ARGS eval|${S}/no_such.json|--truth|${S}/clean_truth.json CODE 2
    STDERR "no_such.json" REQUIRES cli_pipeline_sample)
  fitconnect_cli_test(cli_eval_missing_truth ARGS eval|${S}/clean_out.json|--truth|${S}/no_such.json CODE 2
    STDERR "no_such.json: cannot open truth file" REQUIRES cli_pipeline_result)
  fitconnect_cli_test(cli_eval_result_as_truth ARGS eval|${S}/clean_out.json|--truth|${S}/clean_out.json CODE 2
    STDERR "clean_out.json: not a fitconnect truth file" REQUIRES cli_pipeline_result)
  fitconnect_cli_test(cli_eval_truth_as_result ARGS eval|${S}/clean_truth.json|--truth|${S}/clean_truth.json CODE 2
    STDERR "clean_truth.json" REQUIRES cli_pipeline_result)
  fitconnect_cli_test(cli_eval_bad_tolerance ARGS eval|${S}/clean_out.json|--truth|${S}/clean_truth.json|--tolerance|0
    CODE 2 STDERR "--tolerance" REQUIRES cli_pipeline_result)
endif()
fitconnect_add_test(hostile_test hostile_test.cpp)

# The shape campaign (tests/campaign/shape_campaign.cpp, docs/robustness.md): seeded curve-like
# inputs, the guarantees and 1-vs-2-thread identity checked on each. ctest runs a short range; a
# long one is run by hand (`build/tests/shape_campaign --from 1 --to 20000`, `--large`).
add_executable(shape_campaign campaign/shape_campaign.cpp)
target_link_libraries(shape_campaign PRIVATE fitconnect fitconnect_warnings)
target_include_directories(shape_campaign PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME ShapeCampaign.Seeds1To80 COMMAND shape_campaign --from 1 --to 81 --quiet)
set_tests_properties(ShapeCampaign.Seeds1To80 PROPERTIES PASS_REGULAR_EXPRESSION "^80 passed, 0 failed\n$")
