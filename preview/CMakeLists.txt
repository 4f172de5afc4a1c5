# The GL renderer shared by the editor and headless paths. It links no GL
# library: entry points are loaded at run time from whichever context the
# program made current (GLFunctions.h).
add_library(skingraph_preview STATIC
  ClusterCulling.cpp
  EnvironmentLighting.cpp
  SkinScattering.cpp
  EnvironmentPass.cpp
  EnvironmentPresets.cpp
  GLFunctions.cpp
  Lafortune.cpp
  LobeTable.cpp
  PrefilteredLobes.cpp
  NormalVariance.cpp
  PreviewRenderer.cpp
  SeamContrast.cpp
)
target_include_directories(skingraph_preview PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(skingraph_preview PUBLIC skingraph_runtime opencv_core PRIVATE opencv_imgproc skingraph_warnings)

# Headless contexts (EGL surfaceless, OSMesa), opened with dlopen.
add_library(skingraph_preview_headless STATIC HeadlessContext.cpp)
target_link_libraries(skingraph_preview_headless PUBLIC skingraph_preview PRIVATE ${CMAKE_DL_LIBS} skingraph_warnings)
