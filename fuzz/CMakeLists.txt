# libFuzzer harnesses (FITCONNECT_BUILD_FUZZ=ON, clang only). The top-level CMakeLists adds
# -fsanitize=fuzzer-no-link,address,undefined to every target so the library is instrumented; here
# each harness links libFuzzer's main. Run them with scripts/fuzz.sh.
set(_fuzzers fuzz_read_points fuzz_read_ply fuzz_read_result_json fuzz_parse_svg fuzz_reconstruct)
foreach(name IN LISTS _fuzzers)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE fitconnect fitconnect_warnings)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()
add_custom_target(fuzzers DEPENDS ${_fuzzers})
