# Google Benchmark programs (issue: speed and scale)
find_package(benchmark REQUIRED)

# fit_bench: the cost of one Hyper circle fit at several neighbourhood sizes.
add_executable(fit_bench fit_bench.cpp)
target_include_directories(fit_bench PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(fit_bench PRIVATE fitconnect benchmark::benchmark fitconnect_warnings)
