find_package(benchmark REQUIRED)

add_executable(bench_runtime bench_runtime.cpp)
target_link_libraries(bench_runtime PRIVATE skingraph_runtime benchmark::benchmark skingraph_warnings)
