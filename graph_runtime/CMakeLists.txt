# The graph runtime: values, node types, graphs, files, caches, evaluation.
# Knows nothing of Qt or GL, so the editor, the cook CLI and tests share it.
add_library(skingraph_runtime STATIC
  AtomicFile.cpp
  BinaryIO.cpp
  ComputeContext.cpp
  DiskCache.cpp
  SinkLedger.cpp
  InstallLayout.cpp
  Evaluator.cpp
  Bypass.cpp
  ExposeParam.cpp
  Graph.cpp
  GraphFile.cpp
  GraphInstance.cpp
  FileReferences.cpp
  GraphFragment.cpp
  Hash.cpp
  JsonText.cpp
  ImageAllocator.cpp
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
  RenameNode.cpp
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

# The build's version and git describe (graph_runtime/Version.h), regenerated
# at every build by cmake/VersionInfo.cmake; rewritten only when it changes.
set(SKINGRAPH_VERSION_CPP ${CMAKE_CURRENT_BINARY_DIR}/VersionInfo.cpp)
add_custom_target(skingraph_version_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUTPUT=${SKINGRAPH_VERSION_CPP}
          -DVERSION=${PROJECT_VERSION} -P ${CMAKE_SOURCE_DIR}/cmake/VersionInfo.cmake
  BYPRODUCTS ${SKINGRAPH_VERSION_CPP}
  COMMENT "SkinGraph version")
target_sources(skingraph_runtime PRIVATE ${SKINGRAPH_VERSION_CPP})
add_dependencies(skingraph_runtime skingraph_version_info)

# A build-tree binary finds the source tree's presets; an installed one its
# prefix's (InstallLayout.h).
set_source_files_properties(InstallLayout.cpp PROPERTIES COMPILE_DEFINITIONS
  "SKINGRAPH_BUILD_DIR=\"${CMAKE_BINARY_DIR}\";SKINGRAPH_SOURCE_PRESET_DIR=\"${SKINGRAPH_PRESET_DIR}\";SKINGRAPH_BUILD_IMAGE_CODEC=\"$<TARGET_FILE:skingraph_image_codec>\"")
