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

if(TARGET fitconnect_render)
  fitconnect_add_test(render_test render_test.cpp)
  # cairo also decodes the PNGs the tests check pixel by pixel.
  target_link_libraries(render_test PRIVATE fitconnect_render PkgConfig::CAIRO)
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
  fitconnect_cli_test(cli_render_bad_layer ARGS reconstruct|${R}/small_circle.xy|--method|hnn-crust|--render|${R}/l.png|--layers|points,bogus
    CODE 2 STDERR "unknown layer 'bogus'" CHECK "absent|${R}/l.png")
  fitconnect_cli_test(cli_render_layers_need_render ARGS reconstruct|${R}/small_circle.xy|--layers|points
    CODE 2 STDERR "--render")
endif()
