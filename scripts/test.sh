#!/usr/bin/env bash
# The whole test suite: set up, build, run every test through ctest, then the
# ThreadSanitizer run of the runtime's tests (scripts/tsan.sh, its own build).
# The AddressSanitizer + UndefinedBehaviorSanitizer suite and the fuzzers are
# scripts/sanitize.sh and scripts/fuzz.sh (docs/reliability.md: too long to
# build within CI's time on 2 cores).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
bash scripts/build.sh
(cd build && ctest --output-on-failure --parallel "$(nproc)" "$@")
bash scripts/tsan.sh
