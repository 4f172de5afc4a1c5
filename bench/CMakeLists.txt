find_package(benchmark REQUIRED)

add_executable(bench_runtime bench_runtime.cpp)
target_link_libraries(bench_runtime PRIVATE skingraph_runtime benchmark::benchmark skingraph_warnings)

add_executable(bench_capture bench_capture.cpp)
target_link_libraries(bench_capture PRIVATE skingraph_nodes benchmark::benchmark skingraph_warnings)
# DiLiGenT's 96 lights, when ../shared/data is there (the benchmark says so and skips otherwise).
target_compile_definitions(bench_capture PRIVATE SKINGRAPH_SHARED_DATA="${SKINGRAPH_SHARED_DATA}")

add_executable(bench_synthesis bench_synthesis.cpp)
target_link_libraries(bench_synthesis PRIVATE skingraph_nodes benchmark::benchmark skingraph_warnings)

add_executable(bench_mesh bench_mesh.cpp)
target_link_libraries(bench_mesh PRIVATE skingraph_nodes benchmark::benchmark skingraph_warnings)

add_executable(bench_preview bench_preview.cpp)
target_link_libraries(bench_preview PRIVATE skingraph_nodes skingraph_preview_headless benchmark::benchmark skingraph_warnings)

add_executable(bench_face bench_face.cpp)
target_link_libraries(bench_face PRIVATE skingraph_nodes benchmark::benchmark skingraph_warnings)
target_compile_definitions(bench_face PRIVATE SKINGRAPH_PRESETS="${SKINGRAPH_PRESET_DIR}")

add_executable(bench_editor bench_editor.cpp)
target_link_libraries(bench_editor PRIVATE skingraph_editor_lib benchmark::benchmark skingraph_warnings)
target_compile_definitions(bench_editor PRIVATE SKINGRAPH_PRESETS="${SKINGRAPH_PRESET_DIR}")

add_executable(bench_maps bench_maps.cpp)
target_link_libraries(bench_maps PRIVATE skingraph_nodes benchmark::benchmark skingraph_warnings)

add_executable(bench_cook bench_cook.cpp)
target_link_libraries(bench_cook PRIVATE skingraph_cook_lib benchmark::benchmark skingraph_warnings)
target_compile_definitions(bench_cook PRIVATE SKINGRAPH_PRESETS="${SKINGRAPH_PRESET_DIR}" SKINGRAPH_COOK="$<TARGET_FILE:skingraph-cook>" SKINGRAPH_SOURCE="${CMAKE_SOURCE_DIR}")
add_dependencies(bench_cook skingraph-cook)
