#!/usr/bin/env bash
# The whole test suite, as CI runs it (.ci/run):
#  1. set up and build (scripts/build.sh), every test through ctest;
#  2. ThreadSanitizer: a canary that must be reported, the runtime's, the
#     cook's and the editor scheduler's tests (scripts/tsan.sh, build-tsan/);
#  3. AddressSanitizer + UndefinedBehaviorSanitizer with leak detection: the
#     non-GUI suite minus its long soaks (scripts/sanitize.sh --quick,
#     build-sanitize/);
#  4. the five libFuzzer targets, 20 s each on their seed corpora
#     (scripts/fuzz.sh, the same instrumented tree).
# Steps 2-4 have their own builds (with them, about 21 minutes cold on 2
# cores; the whole command about 39 minutes, docs/benchmarks.md);
# SKINGRAPH_SANITIZERS=0 skips them for a quick local run.
# Extra arguments go to ctest (e.g. -R MikkTSpace).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
bash scripts/build.sh
(cd build && ctest --output-on-failure --parallel "$(nproc)" "$@")
if [ "${SKINGRAPH_SANITIZERS:-1}" = "0" ]; then
  echo "test: sanitizer and fuzzer steps skipped (SKINGRAPH_SANITIZERS=0)"
  exit 0
fi
bash scripts/tsan.sh
bash scripts/sanitize.sh --quick
bash scripts/fuzz.sh 20
