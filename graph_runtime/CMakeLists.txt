# The graph runtime: values, node types, graphs, files, caches, evaluation.
# Knows nothing of Qt or GL, so the editor, the cook CLI and tests share it.
add_library(skingraph_runtime STATIC
  AtomicFile.cpp
  BinaryIO.cpp
  ComputeContext.cpp
  DiskCache.cpp
  Evaluator.cpp
  Graph.cpp
  GraphFile.cpp
  GraphFragment.cpp
  Hash.cpp
  JsonText.cpp
  Memory.cpp
  MemoryCache.cpp
  NodeHash.cpp
  NodeRegistry.cpp
  NodeStatus.cpp
  NodeType.cpp
  OutputPaths.cpp
  Parameter.cpp
  CostLimits.cpp
  Preset.cpp
  Proxy.cpp
  TemporaryRegistry.cpp
  Value.cpp
  values/ImageValue.cpp
  values/LabelMapValue.cpp
  values/MeshValue.cpp
  values/NormalMapValue.cpp
  values/PhotoSetValue.cpp
  values/ReportValue.cpp
  values/TangentFramesValue.cpp
)
target_include_directories(skingraph_runtime PUBLIC ${CMAKE_SOURCE_DIR})
target_include_directories(skingraph_runtime SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(skingraph_runtime
  PUBLIC opencv_core nlohmann_json::nlohmann_json glm::glm TBB::tbb
  PRIVATE skingraph_warnings)
