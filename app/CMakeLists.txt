# skingraph-cook: the headless executor (no Qt, no display).
add_library(skingraph_cook_lib STATIC
  cook/CookCommandLine.cpp
  cook/CookInputs.cpp
  cook/CookProgress.cpp
  cook/CookReport.cpp
  cook/CookRunner.cpp
  cook/CookSignals.cpp
  dispatch/FarmDispatch.cpp
  dispatch/FarmPlan.cpp
  dispatch/LocalBackend.cpp
  dispatch/SlurmBackend.cpp
)
target_include_directories(skingraph_cook_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cook ${CMAKE_CURRENT_SOURCE_DIR}/dispatch)
target_link_libraries(skingraph_cook_lib PUBLIC skingraph_nodes skingraph_runtime PRIVATE skingraph_warnings)

# The mesh importer's own process (nodes/mesh/MeshImportProcess.h).
add_executable(skingraph-mesh-import meshimport/main.cpp)
target_link_libraries(skingraph-mesh-import PRIVATE skingraph_mesh_import skingraph_warnings)

add_executable(skingraph-cook cook/main.cpp)
target_link_libraries(skingraph-cook PRIVATE skingraph_cook_lib skingraph_warnings)

# skingraph: the Qt node editor. Its GL comes from Qt (QOpenGLWidget); the
# preview library resolves entry points through Qt's context.
find_package(Qt6 REQUIRED COMPONENTS Widgets OpenGL OpenGLWidgets)
add_library(skingraph_editor_lib STATIC
  editor/CookScheduler.cpp
  editor/ThreadMailbox.cpp
  editor/actions/ExportOutput.cpp
  editor/actions/UndoFromAnyWidget.cpp
  editor/actions/LayoutActions.cpp
  editor/actions/RenameNodeAction.cpp
  editor/actions/BypassAction.cpp
  editor/actions/InstanceActions.cpp
  editor/actions/ExposeParamAction.cpp
  editor/actions/OutputActions.cpp
  editor/actions/OutputCook.cpp
  editor/Document.cpp
  editor/EditCommands.cpp
  editor/EditorApp.cpp
  editor/EditorModel.cpp
  editor/EditorStyle.cpp
  editor/FrameItem.cpp
  editor/AutoLayout.cpp
  editor/GraphScene.cpp
  editor/Histogram.cpp
  editor/GraphView.cpp
  editor/ImageViewer.cpp
  editor/Inspector.cpp
  editor/LinkItem.cpp
  editor/MainWindow.cpp
  editor/NodeItem.cpp
  editor/NodePalette.cpp
  editor/ParamEditors.cpp
  editor/GraphParamsPanel.cpp
  editor/PreviewPane.cpp
  editor/PreviewSources.cpp
  editor/PreviewWidget.cpp
  editor/ValueDisplay.cpp
)
set_target_properties(skingraph_editor_lib PROPERTIES AUTOMOC ON)
target_include_directories(skingraph_editor_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/editor)
target_link_libraries(skingraph_editor_lib
  PUBLIC skingraph_nodes skingraph_preview skingraph_runtime Qt6::Widgets Qt6::OpenGL Qt6::OpenGLWidgets
  PRIVATE skingraph_warnings)
target_compile_definitions(skingraph_editor_lib PUBLIC QT_NO_KEYWORDS)

add_executable(skingraph editor/main.cpp)
target_link_libraries(skingraph PRIVATE skingraph_editor_lib skingraph_warnings)
