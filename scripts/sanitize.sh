#!/usr/bin/env bash
# AddressSanitizer + UndefinedBehaviorSanitizer run of the test suite in
# build-sanitize/ (CMake preset `sanitize`, clang, -fno-sanitize-recover), with
# leak detection on. Any ASan or UBSan report fails its test; leaks wholly in
# third-party libraries are suppressed by tests/sanitizers/lsan.supp, each
# entry with its reason, never one with a SkinGraph frame.
#   scripts/sanitize.sh          every test, the editor's GUI suite included
#   scripts/sanitize.sh --quick  the bounded subset CI runs: the non-GUI tests
#                                except the long soaks (the bad-input corpus's
#                                hundreds of processes, 50-round races, the
#                                synthesis quality sweeps, the farm cooks of the
#                                default graph, the install tests and three
#                                20-70 s size tests)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
quick=0
[ "${1:-}" = "--quick" ] && quick=1
bash scripts/install-deps.sh
[ -f build-sanitize/build.ninja ] || cmake --preset sanitize >/dev/null
targets=(test_graph_runtime test_nodes test_app skingraph-cook)
[ $quick = 0 ] && targets+=(test_editor skingraph)
cmake --build build-sanitize --parallel "$(nproc)" --target "${targets[@]}"
source "$root/scripts/sanitizer-env.sh"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
export LSAN_OPTIONS="suppressions=$root/tests/sanitizers/lsan.supp:print_suppressions=0"
asan="detect_leaks=1:halt_on_error=1:detect_stack_use_after_return=0"
# Tests that render (llvmpipe JIT-compiles shaders): with slow unwinding,
# ASan's malloc hook re-enters libgcc's unwinder while LLVM registers its EH
# frames under the unwinder's lock, and the process deadlocks. They run with
# fast unwinding; the others with full stacks, which leak suppressions need
# (Debian's libstdc++ has no frame pointers).
rendering='Presets\.(FullFace|LeePerrySmith)|ProcessResources|Preview\.|TwoCooksOfTheDefaultGraph|LocalDispatch\.|SlurmCluster\.|Install\.'
editor='^(EditorFiles|EditorWindow|EditorOutputs)\.'
exclude="$editor|_NOT_BUILT\$"
if [ $quick = 1 ]; then
  exclude="$exclude|^BadInputCorpus\.|ParallelCooksOfOnePath|FiveCooksSharing|PatchSynthesis\.Faithful|EveryRegionPreset|AHundredThousandNode|TwoCooksOfTheDefaultGraph|AKillDuringASave|LocalDispatch\.|SlurmCluster\.|Install\."
  # 20-70 s each under ASan, all of it the same loops as shorter tests run
  # (a 200,000-node file, the exhaustive Wei-Levoy search) or Blender's own
  # time: the full run keeps them.
  # The seam measure cooks the default graph's growth three times over
  # (realizations of one computation): the full run keeps it.
  exclude="$exclude|GraphsOverTheNodeOrLinkLimit|ExhaustiveAndTsvqAgreeOnASmallCase|^BlenderImport\.|PatchSynthesis\.SmallExemplars|^SeamVisibility\."
  # Every shader variant: 288 programs, llvmpipe's compiler is most of its
  # 47 s (uncached); the full run keeps it.
  exclude="$exclude|Preview\.EveryShaderVariant"
  # Each of these builds the default head (about 40 s under ASan, once per
  # test process) to check layout figures, not new code paths: the head's
  # meshing, simplification and atlas stay covered by the two structural
  # DefaultHead tests, and the exporters by the tests that write it.
  exclude="$exclude|^DefaultHead\.(Proportions|UvAtlas|OneFace|FramesBake|ScaleOnly|Albedo)|^RegionMask\.DefaultPoints|SaveMeshLeavesTheOldOrTheWholeNewGlb|FullFaceIntegratesHeightAtTheDefaultHeadsFaceTexelSize"
fi
cd build-sanitize
status=0
ASAN_OPTIONS="$asan:fast_unwind_on_malloc=0" "${sanitizer_run[@]}" ctest --output-on-failure --parallel "$(nproc)" -E "$exclude|$rendering" --timeout 900 || status=1
ASAN_OPTIONS="$asan" "${sanitizer_run[@]}" ctest --output-on-failure --parallel "$(nproc)" -R "$rendering" -E "$exclude" --timeout 900 || status=1
if [ $quick = 0 ]; then
  # The editor renders too (fast unwinding). Mesa's llvmpipe driver is kept
  # loaded: it is unloaded at exit otherwise, before the leak check, and the
  # blocks only its globals point to would read as leaks from an unknown module.
  dri="$(ls /usr/lib/*/dri/swrast_dri.so 2>/dev/null | head -n 1)"
  ASAN_OPTIONS="$asan" SKINGRAPH_TEST_PRELOAD="$dri" "${sanitizer_run[@]}" ctest --output-on-failure -R "$editor" -E '_NOT_BUILT$' --timeout 900 || status=1
fi
exit $status
