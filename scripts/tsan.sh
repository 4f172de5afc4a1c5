#!/usr/bin/env bash
# ThreadSanitizer run in build-tsan/ (CMake preset `tsan`, clang) of
#   1. a canary that must be reported (a race between two stripes of one
#      parallelFor), so that this step is known to be able to fail;
#   2. the runtime's tests (evaluator, caches, cancellation, atomic writes,
#      concurrent cooks of one graph);
#   3. the cook's tests: skingraph-cook, itself instrumented, cooking the
#      capture preset, the DiLiGenT folder and the default face as a proxy,
#      so every kernel on those paths runs its parallel loops under TSan;
#   4. the editor's scheduler tests: the real editor under xvfb-run cooking
#      previews (proxy then full), edits cancelling cooks, Cook Outputs, the
#      map preview (the default head and environments built on the background
#      pool), bypass, graph parameters and a graph instance's cooks.
# Fails on any report. Debian's TBB and Qt are not instrumented: the orders
# they give are stated to TSan where SkinGraph relies on them
# (graph_runtime/ThreadHandoff.h, nodes/common/Parallel.h,
# app/editor/ThreadMailbox.h), and ignore_noninstrumented_modules keeps their
# own internal memory traffic (Qt's D-Bus thread deleting Qt's events) out of
# the reports; tests/sanitizers/tsan.supp holds the third-party suppressions,
# each with its reason. SKINGRAPH_TSAN_EDITOR=0 skips step 4.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
bash scripts/install-deps.sh
[ -f build-tsan/build.ninja ] || cmake --preset tsan >/dev/null
editor="${SKINGRAPH_TSAN_EDITOR:-1}"
targets=(tsan_canary test_graph_runtime test_app skingraph-cook)
[ "$editor" = 1 ] && targets+=(test_editor skingraph)
cmake --build build-tsan --parallel "$(nproc)" --target "${targets[@]}"
export TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 ignore_noninstrumented_modules=1 suppressions=$root/tests/sanitizers/tsan.supp"
source "$root/scripts/sanitizer-env.sh"
# If ThreadSanitizer still cannot start ("unexpected memory mapping": high ASLR
# entropy where setarch -R is not allowed), that is the machine, not the code:
# say so and skip, as tests skip when their data is absent.
if ! probe="$("${sanitizer_run[@]}" build-tsan/tests/tsan_canary race-free 2>&1)"; then
  if grep -q "unexpected memory mapping" <<<"$probe"; then
    echo "tsan: SKIPPED: ThreadSanitizer cannot run on this kernel (vm.mmap_rnd_bits=$(cat /proc/sys/vm/mmap_rnd_bits 2>/dev/null || echo '?'));"
    echo "      'sysctl vm.mmap_rnd_bits=28' lets it run"
    exit 0
  fi
  echo "$probe" | tail -n 20
  echo "tsan: FAILED: the race-free canary was reported"
  exit 1
fi
if canary="$("${sanitizer_run[@]}" build-tsan/tests/tsan_canary 2>&1)" || ! grep -q "ThreadSanitizer: data race" <<<"$canary"; then
  echo "$canary" | tail -n 20
  echo "tsan: FAILED: the canary's race was not reported, so this step could not catch one"
  exit 1
fi
echo "tsan: the canary's race is reported"
# The 100,000-node chain is a size test, not a threading one (and 15x slower here).
"${sanitizer_run[@]}" build-tsan/tests/test_graph_runtime --gtest_filter='-*HundredThousand*' --gtest_brief=1
"${sanitizer_run[@]}" build-tsan/tests/test_app --gtest_brief=1 \
  --gtest_filter='CookCli.*:Presets.Capture*:Presets.FullFaceCooksAsAProxy*'
if [ "$editor" = 1 ]; then
  "${sanitizer_run[@]}" bash tests/app/editor/run-under-xvfb.sh build-tsan/tests/test_editor --gtest_brief=1 \
    --gtest_filter='EditorWindow.OpensTheDefaultGraph*:EditorWindow.PreviewsCook*:EditorWindow.ABrdfEdit*:EditorWindow.UnlinkingTheNormalMap*:EditorWindow.AFailingNode*:EditorOutputs.*:EditorMapPreview.*:EditorBypass.*:EditorGraphParams.*:EditorInstances.APresetIsOneNode*'
fi
echo "tsan: the runtime's, the cook's and the editor scheduler's tests ran with no ThreadSanitizer report"
