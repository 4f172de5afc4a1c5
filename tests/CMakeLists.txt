find_package(GTest REQUIRED)
include(GoogleTest)

add_library(skingraph_test_support STATIC support/TestNodes.cpp support/TestPaths.cpp support/KillTrials.cpp support/GltfValidator.cpp)
target_include_directories(skingraph_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(skingraph_test_support PUBLIC skingraph_runtime GTest::gtest PRIVATE skingraph_warnings)
target_compile_definitions(skingraph_test_support PRIVATE
  SKINGRAPH_SHARED_DATA="${SKINGRAPH_SHARED_DATA}"
  SKINGRAPH_FIXTURES="${CMAKE_CURRENT_SOURCE_DIR}/fixtures"
  SKINGRAPH_PRESETS="${SKINGRAPH_PRESET_DIR}"
  SKINGRAPH_COOK_EXE="$<TARGET_FILE:skingraph-cook>")

# One executable per module, mirroring the source tree.
function(skingraph_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE skingraph_test_support ${T_LIBS} GTest::gtest_main skingraph_warnings)
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

skingraph_test(test_graph_runtime
  SOURCES
    graph_runtime/test_hash.cpp
    graph_runtime/test_parameters.cpp
    graph_runtime/test_graph.cpp
    graph_runtime/test_evaluator.cpp
    graph_runtime/test_caches.cpp
    graph_runtime/test_disk_cache_limits.cpp
    graph_runtime/test_graph_file.cpp
    graph_runtime/test_preset.cpp
    graph_runtime/test_proxy.cpp
    graph_runtime/test_atomic_file.cpp
    graph_runtime/test_output_paths.cpp
    graph_runtime/test_cost_limits.cpp
    graph_runtime/test_file_references.cpp
    graph_runtime/test_rename_node.cpp
    graph_runtime/test_bypass.cpp
    graph_runtime/test_graph_instance.cpp)

skingraph_test(test_nodes
  SOURCES
    nodes/test_image_io.cpp
    nodes/test_png_encoder.cpp
    nodes/test_exr_encoder.cpp
    nodes/test_huffman_deflate.cpp
    nodes/test_diligent.cpp
    nodes/test_capture.cpp
    nodes/test_synthesis.cpp
    nodes/test_mesh.cpp
    nodes/test_mesh_import_process.cpp
    nodes/test_mikktspace.cpp
    nodes/MikkTSpaceReference.cpp
    nodes/test_export.cpp
    nodes/test_maps.cpp
    nodes/test_default_head.cpp
    nodes/test_uv_distortion.cpp
    nodes/test_mesh_flattening.cpp
    nodes/test_assembly.cpp
    nodes/test_multiresolution_spline.cpp
    nodes/test_curve_spline_incremental.cpp
    nodes/test_kill_during_write.cpp
  LIBS skingraph_nodes assimp::assimp OpenImageIO::OpenImageIO ZLIB::ZLIB)
target_compile_definitions(test_nodes PRIVATE SKINGRAPH_PRESETS="${SKINGRAPH_PRESET_DIR}")

skingraph_test(test_preview
  SOURCES
    preview/test_preview.cpp
    preview/test_lobe_table.cpp
    preview/test_environment_lighting.cpp
    preview/test_skin_scattering.cpp
    preview/test_scattering_preview.cpp
    preview/test_environment_preview.cpp
    preview/test_cluster_culling.cpp
    preview/test_mikktspace_preview.cpp
    preview/test_specular_antialiasing.cpp
    preview/test_prefiltered_lobes.cpp
    preview/test_shader_variants.cpp
    preview/test_seam_visibility.cpp
  LIBS skingraph_nodes skingraph_preview_headless OpenEXR::IlmThread)

skingraph_test(test_app
  SOURCES
    app/test_cook_cli.cpp
    app/test_cook_pipeline.cpp
    app/test_cook_cache.cpp
    app/test_install.cpp
    app/dispatch/test_farm_plan.cpp
    app/dispatch/test_farm_local.cpp
    app/dispatch/test_farm_slurm.cpp
    app/test_presets.cpp
    app/test_output_safety.cpp
    app/test_bad_input_corpus.cpp
    app/BadInputCorpusRunner.cpp
    app/BadInputCorpusGraphs.cpp
    app/BadInputCorpusFiles.cpp
  LIBS skingraph_nodes skingraph_cook_lib)
add_dependencies(test_app skingraph-cook)
target_compile_definitions(test_app PRIVATE SKINGRAPH_SOURCE_DIR="${CMAKE_SOURCE_DIR}" SKINGRAPH_BUILD_ROOT="${CMAKE_BINARY_DIR}"
  SKINGRAPH_PRESETS="${SKINGRAPH_PRESET_DIR}")
# The install tests install every program.
add_dependencies(test_app skingraph skingraph-mesh-import)

# The editor's GUI tests drive the real window under xvfb-run (xcb platform).
find_package(Qt6 REQUIRED COMPONENTS Test)
add_executable(test_editor
  app/editor/editor_test_main.cpp
  app/editor/EditorTestSupport.cpp
  app/editor/test_editor_files.cpp
  app/editor/test_editor_window.cpp
  app/editor/test_editor_outputs.cpp
  app/editor/test_thread_mailbox.cpp
  app/editor/test_editor_file_references.cpp
  app/editor/test_editor_undo_fields.cpp
  app/editor/test_editor_layout.cpp
  app/editor/test_editor_rename.cpp
  app/editor/test_editor_preview_status.cpp
  app/editor/test_editor_map_preview.cpp
  app/editor/test_editor_bypass.cpp
  app/editor/test_editor_graph_params.cpp
  app/editor/test_editor_instances.cpp
  app/editor/test_editor_drag_trail.cpp
  app/editor/test_viewer_readout.cpp
  app/editor/test_viewer_compare.cpp
  app/editor/test_inspector.cpp)
target_include_directories(test_editor PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/app/editor)
target_link_libraries(test_editor PRIVATE skingraph_test_support skingraph_editor_lib Qt6::Test GTest::gtest skingraph_warnings)
target_compile_definitions(test_editor PRIVATE SKINGRAPH_EDITOR_EXE="$<TARGET_FILE:skingraph>")
add_dependencies(test_editor skingraph skingraph-cook)
find_program(XVFB_RUN xvfb-run REQUIRED)
set_target_properties(test_editor PROPERTIES CROSSCOMPILING_EMULATOR
  "${CMAKE_CURRENT_SOURCE_DIR}/app/editor/run-under-xvfb.sh")
gtest_discover_tests(test_editor DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 600 ENVIRONMENT "QT_QPA_PLATFORM=xcb" RESOURCE_LOCK xvfb)

# Not a test: scripts/tsan.sh runs it to show that a race in a kernel's loop is reported.
add_executable(tsan_canary sanitizers/tsan_canary.cpp)
target_include_directories(tsan_canary PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(tsan_canary PRIVATE opencv_core skingraph_warnings)
