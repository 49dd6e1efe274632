# Benchmarks (issue 8: speed and scale). Not registered with ctest except the scaling smoke test:
# speed is reported by running them, correctness by the tests. See docs/performance.md.
find_package(benchmark REQUIRED)

# fitconnect_add_bench(NAME source...): a Google Benchmark program that may use internal headers.
function(fitconnect_add_bench name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE fitconnect benchmark::benchmark
                        $<BUILD_INTERFACE:Eigen3::Eigen> fitconnect_warnings)
endfunction()

fitconnect_add_bench(knn_bench knn_bench.cpp)          # k-d tree, nearest_others, K(p) growth
fitconnect_add_bench(fit_bench fit_bench.cpp)          # one Hyper circle fit
fitconnect_add_bench(connect_bench connect_bench.cpp)  # reconstruct(), denoise off
fitconnect_add_bench(blend_bench blend_bench.cpp)      # reconstruct(), denoise on vs off

# scaling: time, peak RSS and counters for N = 10^3 ... 10^6 (public API only, see compare.sh).
add_executable(scaling scaling.cpp)
target_link_libraries(scaling PRIVATE fitconnect fitconnect_warnings)

if(FITCONNECT_BUILD_TESTS)
  # Smoke test so the command cannot rot; it checks that it runs and prints its table, not speed.
  add_test(NAME bench_scaling_smoke COMMAND scaling --max 1000 --repeat 1)
  set_tests_properties(bench_scaling_smoke PROPERTIES TIMEOUT 120
    PASS_REGULAR_EXPRESSION "\\| spiral-outliers \\| 1000 \\| 1010 \\|")
endif()

# output_hash: a fingerprint of every output per input (shared data files and the bench cases),
# for checking that a change leaves the results bit-identical (public API only, see compare.sh
# --outputs).
add_executable(output_hash output_hash.cpp)
target_compile_definitions(output_hash PRIVATE FITCONNECT_DATA_DIR="${FITCONNECT_DATA_DIR}")
target_link_libraries(output_hash PRIVATE fitconnect fitconnect_warnings)

if(FITCONNECT_BUILD_TESTS)
  # Smoke test: it runs and prints a line per bench case and the combined hash.
  add_test(NAME bench_output_hash_smoke COMMAND output_hash --no-files --n 500)
  set_tests_properties(bench_output_hash_smoke PROPERTIES TIMEOUT 120
    PASS_REGULAR_EXPRESSION "spiral-outliers 500 .* hash [0-9a-f]+\nall [0-9a-f]+")
endif()

# file_times: warm best-of-R time per shared data file (public API only, see compare.sh --files).
# Run by hand, not by ctest (it needs the shared data and times things).
add_executable(file_times file_times.cpp)
target_compile_definitions(file_times PRIVATE FITCONNECT_DATA_DIR="${FITCONNECT_DATA_DIR}")
target_link_libraries(file_times PRIVATE fitconnect fitconnect_warnings)

# machine_state: the cache-line round trip between the two CPUs and their slowdown when both
# compute, to label timings with the state of this VM (docs/performance.md, twentieth round).
add_executable(machine_state machine_state.cpp)
target_link_libraries(machine_state PRIVATE fitconnect fitconnect_warnings)
if(FITCONNECT_BUILD_TESTS)
  # Smoke test: it runs and prints its line (one CPU: says so), not a figure.
  add_test(NAME bench_machine_state_smoke COMMAND machine_state)
  set_tests_properties(bench_machine_state_smoke PROPERTIES TIMEOUT 60
    PASS_REGULAR_EXPRESSION "machine_state: (cache-line round trip CPU 0-1 -?[0-9]+ ns, both CPUs busy [0-9.]+x slower|one CPU)")
endif()

# paper_tables: the paper's Table 1, Table 2 and a Fig. 14/15-style ε sweep on the shared data,
# REF's figures beside ours, as Markdown (docs/toolkit.md). Run by hand; ctest smoke-tests Table 1.
add_executable(paper_tables paper_tables.cpp)
target_compile_definitions(paper_tables PRIVATE FITCONNECT_DATA_DIR="${FITCONNECT_DATA_DIR}")
# moved_copies.h: the slightly moved copies of the stability table, shared with the data tests.
target_include_directories(paper_tables PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(paper_tables PRIVATE fitconnect fitconnect_warnings)
if(FITCONNECT_BUILD_TESTS)
  # Smoke test of Table 1 and of where REF's run parts from ours (bot's row has a pass number; the
  # program checks that the operations grow with the passes there). Skipped without the data.
  add_test(NAME bench_paper_tables_smoke COMMAND paper_tables --only table1 --runs 1)
  set_tests_properties(bench_paper_tables_smoke PROPERTIES TIMEOUT 120
    PASS_REGULAR_EXPRESSION "\\| bot\\.txt \\| 462 \\| 726360 \\| [0-9]+ \\| [0-9]+ \\| [0-9]+ \\| [0-9]+ \\|"
    SKIP_REGULAR_EXPRESSION "shared data not found")
  # Smoke test of the stability table, one copy per amplitude: the circle of noise 0.1r keeps its
  # count (95, REF's) under every move (CMake's regular expressions have no {4}).
  set(copy " 95–95–95, 1 in ±10 %, REF at 50 % \\|")
  add_test(NAME bench_paper_tables_stability_smoke COMMAND paper_tables --only stability --copies 1)
  set_tests_properties(bench_paper_tables_stability_smoke PROPERTIES TIMEOUT 120
    PASS_REGULAR_EXPRESSION "\\| tab1_circle_0\\.1r\\.txt \\| [0-9.]+ \\| 95 \\| 95 \\|${copy}${copy}${copy}${copy} the file itself \\|"
    SKIP_REGULAR_EXPRESSION "shared data not found")
endif()

# fit_margin: one sample's fit and its Condition 3 chord margin for a range of neighbourhood sizes
# (docs/toolkit.md; a research tool beside paper_tables, uses the library's internal make_fit()).
add_executable(fit_margin fit_margin.cpp)
target_include_directories(fit_margin PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(fit_margin PRIVATE fitconnect fitconnect_warnings)
if(FITCONNECT_BUILD_TESTS)
  # Three samples of the unit circle at angles -0.3, 0, 0.3: the middle one conforms with the
  # margin of the closed form 2 sin 0.3 - 2 sin 0.15 = 0.29216 (relative 0.4943), the first one
  # has both neighbours on one side; bad arguments exit 2 with the reason.
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/fit_margin_arc.xy
       "0.95533648912560598 -0.29552020666133955\n1 0\n0.95533648912560598 0.29552020666133955\n")
  set(_arc ${CMAKE_CURRENT_BINARY_DIR}/fit_margin_arc.xy)
  add_test(NAME bench_fit_margin_arc COMMAND fit_margin ${_arc} 1 2)
  set_tests_properties(bench_fit_margin_arc PROPERTIES
    PASS_REGULAR_EXPRESSION "\\| 2 \\| circle \\| 1 \\| 0 \\| 2 \\| yes \\| 0\\.292 \\| 0\\.494 \\|")
  add_test(NAME bench_fit_margin_one_side COMMAND fit_margin ${_arc} 0 2)
  set_tests_properties(bench_fit_margin_one_side PROPERTIES
    PASS_REGULAR_EXPRESSION "\\| 2 \\| circle \\| 1 \\| \\| \\| no \\(one side empty\\)")
  add_test(NAME bench_fit_margin_bad_sample_message COMMAND sh -c "\"$0\" \"$1\" 3 2 2>&1; test $? -eq 2" $<TARGET_FILE:fit_margin> ${_arc})
  set_tests_properties(bench_fit_margin_bad_sample_message PROPERTIES
    PASS_REGULAR_EXPRESSION "P = 3 but .*fit_margin_arc\\.xy holds 3 samples")
endif()
