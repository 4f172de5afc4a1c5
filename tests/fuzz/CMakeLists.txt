# libFuzzer targets. The whole tree is instrumented by the build's flags
# (scripts/fuzz.sh: clang, -fsanitize=fuzzer-no-link,address,undefined); each
# target adds libFuzzer's main.
function(skingraph_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE skingraph_nodes skingraph_runtime skingraph_warnings)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

skingraph_fuzzer(fuzz_graph_file)
skingraph_fuzzer(fuzz_param_text)
skingraph_fuzzer(fuzz_photo_set)
skingraph_fuzzer(fuzz_mesh_file)
skingraph_fuzzer(fuzz_image_file)
