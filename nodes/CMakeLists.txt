add_library(skingraph_nodes STATIC
  BuiltinNodes.cpp
)
target_link_libraries(skingraph_nodes PUBLIC skingraph_runtime PRIVATE skingraph_warnings)
