#!/usr/bin/env bash
# The whole test suite: set up, build, run every test through ctest.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
bash scripts/build.sh
cd build
ctest --output-on-failure --parallel "$(nproc)" "$@"
