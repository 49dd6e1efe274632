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
