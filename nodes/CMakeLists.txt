# Node types. Each node is a file pair: the algorithm as free functions on
# plain data (cv::Mat, glm), and a thin NodeTypeInfo adaptor over it.
add_library(skingraph_nodes STATIC
  BuiltinNodes.cpp
  ProcessResources.cpp
  LoadImageNode.cpp
  LoadNormalMapNode.cpp
  SaveImageNode.cpp
  io/ImageCodecLoader.cpp
  io/ImageFile.cpp
  io/ImageParams.cpp
  io/NormalEncoding.cpp
  io/ExrEncoder.cpp
  io/HuffmanDeflate.cpp
  io/PngEncoder.cpp
)
target_include_directories(skingraph_nodes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(skingraph_nodes
  PUBLIC skingraph_runtime opencv_core opencv_imgproc ${CMAKE_DL_LIBS}
  PRIVATE ZLIB::ZLIB PkgConfig::libdeflate skingraph_warnings)
# OpenImageIO lives in a module loaded at the first image read or write
# (io/ImageCodec.h): a process that touches no image never loads its 264 libraries.
add_library(skingraph_image_codec MODULE io/OiioImageCodec.cpp)
set_target_properties(skingraph_image_codec PROPERTIES PREFIX "")
target_link_libraries(skingraph_image_codec PRIVATE OpenImageIO::OpenImageIO OpenEXR::IlmThread skingraph_warnings)
add_dependencies(skingraph_nodes skingraph_image_codec)
target_sources(skingraph_nodes PRIVATE
  capture/LightRig.cpp
  capture/PhotoSetLoader.cpp
  capture/PhotometricStereo.cpp
  capture/NormalInpainting.cpp
  capture/RobustPixel.cpp
  capture/FalloffCalibration.cpp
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
  mesh/HeadAlbedo.cpp
  mesh/HeadShape.cpp
  mesh/SurfaceNets.cpp
  mesh/Decimate.cpp
  mesh/ConformalMap.cpp
  mesh/MeshTopology.cpp
  mesh/UvAtlas.cpp
  mesh/UvRaster.cpp
  mesh/UvSeams.cpp
  mesh/UvDistortion.cpp
  mesh/DefaultHeadNode.cpp
  mesh/LoadMeshNode.cpp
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
  mesh/SaveMeshNode.cpp
  mesh/TangentBake.cpp
  mesh/TangentBakeNode.cpp
)
target_link_libraries(skingraph_nodes PUBLIC skingraph_mesh_import)
# Mesh files through Assimp, on their own: the skingraph-mesh-import helper
# (app/meshimport) links only this, so each import starts quickly, and
# loadMeshFile runs the import in that helper (MeshImportProcess.h).
add_library(skingraph_mesh_import STATIC
  mesh/MeshFile.cpp
  mesh/MeshImportProcess.cpp
  mesh/PlyHeader.cpp
)
target_include_directories(skingraph_mesh_import PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(skingraph_mesh_import PUBLIC skingraph_runtime PRIVATE assimp::assimp skingraph_warnings)
# Test programs and the build tree's executables find the helper here.
target_compile_definitions(skingraph_mesh_import PRIVATE SKINGRAPH_MESH_IMPORTER_BUILD_PATH="$<TARGET_FILE:skingraph-mesh-import>")
add_dependencies(skingraph_nodes skingraph-mesh-import)
target_sources(skingraph_nodes PRIVATE
  render/LafortuneViewNode.cpp
  render/RenderSession.cpp
)
target_link_libraries(skingraph_nodes PUBLIC skingraph_preview_headless)
target_sources(skingraph_nodes PRIVATE
  assembly/CurveSplineNode.cpp
  assembly/RegionMaskNode.cpp
  assembly/Regions.cpp
  assembly/MultiresolutionSpline.cpp
)
