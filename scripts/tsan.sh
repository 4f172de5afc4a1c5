#!/usr/bin/env bash
# ThreadSanitizer run of the runtime's tests (evaluator, caches, cancellation,
# atomic writes, concurrent cooks of one graph) in build-tsan/ (CMake preset
# `tsan`, clang). Fails on any report; tests/sanitizers/tsan.supp holds the
# third-party suppressions, each with its reason. Node kernels are not in it:
# their cv::parallel_for_ runs on Debian's uninstrumented TBB, whose joins
# ThreadSanitizer cannot see (docs/reliability.md). Usage: scripts/tsan.sh
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
bash scripts/install-deps.sh
[ -f build-tsan/build.ninja ] || cmake --preset tsan >/dev/null
cmake --build build-tsan --parallel "$(nproc)" --target test_graph_runtime
export TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 suppressions=$root/tests/sanitizers/tsan.supp"
source "$root/scripts/sanitizer-env.sh"
# If ThreadSanitizer still cannot start ("unexpected memory mapping": high ASLR
# entropy where setarch -R is not allowed), that is the machine, not the code:
# say so and skip, as tests skip when their data is absent.
if ! probe="$("${sanitizer_run[@]}" build-tsan/tests/test_graph_runtime --gtest_list_tests 2>&1)"; then
  if grep -q "unexpected memory mapping" <<<"$probe"; then
    echo "tsan: SKIPPED: ThreadSanitizer cannot run on this kernel (vm.mmap_rnd_bits=$(cat /proc/sys/vm/mmap_rnd_bits 2>/dev/null || echo '?'));"
    echo "      'sysctl vm.mmap_rnd_bits=28' lets it run"
    exit 0
  fi
  echo "$probe" | tail -n 20
  exit 1
fi
# The 100,000-node chain is a size test, not a threading one (and 15x slower here).
"${sanitizer_run[@]}" build-tsan/tests/test_graph_runtime --gtest_filter='-*HundredThousand*' --gtest_brief=1
echo "tsan: the runtime's tests ran with no ThreadSanitizer report"
