# Google Benchmark programs (issue: speed and scale)
find_package(benchmark REQUIRED)

# fit_bench: the cost of one Hyper circle fit at several neighbourhood sizes.
add_executable(fit_bench fit_bench.cpp)
target_include_directories(fit_bench PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(fit_bench PRIVATE fitconnect benchmark::benchmark fitconnect_warnings)

# paper_tables: the paper's Table 1, Table 2 and a Fig. 14/15-style ε sweep on the shared data,
# REF's figures beside ours, as Markdown (docs/toolkit.md). Run by hand, not by ctest.
add_executable(paper_tables paper_tables.cpp)
target_compile_definitions(paper_tables PRIVATE FITCONNECT_DATA_DIR="${FITCONNECT_DATA_DIR}")
target_link_libraries(paper_tables PRIVATE fitconnect fitconnect_warnings)
