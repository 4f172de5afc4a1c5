# skingraph-cook: the headless executor (no Qt, no display).
add_library(skingraph_cook_lib STATIC
  cook/CookCommandLine.cpp
  cook/CookReport.cpp
  cook/CookRunner.cpp
)
target_include_directories(skingraph_cook_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cook)
target_link_libraries(skingraph_cook_lib PUBLIC skingraph_nodes skingraph_runtime PRIVATE skingraph_warnings)
# Until an install step exists, the presets are found in the source tree.
target_compile_definitions(skingraph_cook_lib PRIVATE SKINGRAPH_PRESET_DIR="${SKINGRAPH_PRESET_DIR}")

add_executable(skingraph-cook cook/main.cpp)
target_link_libraries(skingraph-cook PRIVATE skingraph_cook_lib skingraph_warnings)
