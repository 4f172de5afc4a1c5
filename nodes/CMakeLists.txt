# Node types. Each node is a file pair: the algorithm as free functions on
# plain data (cv::Mat, glm), and a thin NodeTypeInfo adaptor over it.
add_library(skingraph_nodes STATIC
  BuiltinNodes.cpp
  ProcessResources.cpp
  LoadImageNode.cpp
  LoadNormalMapNode.cpp
  SaveImageNode.cpp
  io/ImageFile.cpp
  io/ImageParams.cpp
  io/NormalEncoding.cpp
)
target_include_directories(skingraph_nodes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(skingraph_nodes
  PUBLIC skingraph_runtime opencv_core opencv_imgproc
  PRIVATE OpenImageIO::OpenImageIO OpenEXR::IlmThread skingraph_warnings)
target_sources(skingraph_nodes PRIVATE
  capture/LightRig.cpp
  capture/PhotoSetLoader.cpp
  capture/PhotometricStereo.cpp
  capture/RobustPixel.cpp
)
target_sources(skingraph_nodes PRIVATE
  capture/Flatten.cpp
  capture/VirtualMold.cpp
)
target_sources(skingraph_nodes PRIVATE
  capture/FlattenNode.cpp
  capture/PhotoSetNode.cpp
  capture/PhotometricStereoNode.cpp
  capture/PickPhotoNode.cpp
  capture/VirtualMoldNode.cpp
)
target_sources(skingraph_nodes PRIVATE
  synthesis/PatchSynthesis.cpp
  synthesis/SynthesizeNode.cpp
  synthesis/TextureStatsNode.cpp
  synthesis/TextureMetrics.cpp
  synthesis/WeiLevoy.cpp
)
target_link_libraries(skingraph_nodes PUBLIC opencv_flann)
target_sources(skingraph_nodes PRIVATE
  mesh/DefaultHead.cpp
  mesh/DefaultHeadNode.cpp
  mesh/LoadMeshNode.cpp
  mesh/MeshFile.cpp
  mesh/MikkTSpace.cpp
  export/GltfSpecularFit.cpp
  export/GltfWriter.cpp
  export/ObjWriter.cpp
  export/TangentSpaceBake.cpp
  export/TangentSpaceBakeNode.cpp
  maps/HeightFromNormals.cpp
  maps/HeightFromNormalsNode.cpp
  maps/ImageOps.cpp
  maps/NormalBlend.cpp
  maps/NormalBlendNode.cpp
  maps/NormalStrengthNode.cpp
  maps/MixByMaskNode.cpp
  maps/LevelsNode.cpp
  maps/ResizeNode.cpp
  maps/ChannelPackNode.cpp
  maps/ChannelExtractNode.cpp
  mesh/PlyHeader.cpp
  mesh/SaveMeshNode.cpp
  mesh/TangentBake.cpp
  mesh/TangentBakeNode.cpp
)
target_link_libraries(skingraph_nodes PRIVATE assimp::assimp)
target_sources(skingraph_nodes PRIVATE
  render/LafortuneViewNode.cpp
  render/RenderSession.cpp
)
target_link_libraries(skingraph_nodes PUBLIC skingraph_preview_headless)
target_sources(skingraph_nodes PRIVATE
  assembly/CurveSplineNode.cpp
  assembly/RegionMaskNode.cpp
  assembly/Regions.cpp
)
