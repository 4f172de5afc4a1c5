# skingraph-cook: the headless executor (no Qt, no display).
add_library(skingraph_cook_lib STATIC
  cook/CookCommandLine.cpp
  cook/CookReport.cpp
  cook/CookRunner.cpp
)
target_include_directories(skingraph_cook_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cook)
target_link_libraries(skingraph_cook_lib PUBLIC skingraph_nodes skingraph_runtime PRIVATE skingraph_warnings)

add_executable(skingraph-cook cook/main.cpp)
target_link_libraries(skingraph-cook PRIVATE skingraph_cook_lib skingraph_warnings)
