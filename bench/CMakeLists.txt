# Google Benchmark suites: every bench/*.cpp goes into one executable, pdmls_bench, so a new
# suite is a new file and this list never needs editing.
find_package(benchmark REQUIRED)
file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(SORT BENCH_SOURCES)
add_executable(pdmls_bench ${BENCH_SOURCES})
target_link_libraries(pdmls_bench PRIVATE pdmls benchmark::benchmark benchmark::benchmark_main)
