#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz/) with clang, AddressSanitizer and
# UndefinedBehaviorSanitizer into build-fuzz/, then runs each for SECONDS
# (default 60) on a seed corpus made from the shipped presets and test
# fixtures. A crash leaves its input in build-fuzz/crashes/ and fails the run;
# turn each one into a regression test. Usage: scripts/fuzz.sh [SECONDS]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
seconds="${1:-60}"
bash scripts/install-deps.sh
if ! command -v clang++ >/dev/null || [ ! -d /usr/lib/llvm-14/lib/clang ]; then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get install -y -qq --no-install-recommends clang libclang-rt-14-dev
fi
if [ ! -f build-fuzz/build.ninja ]; then
  CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSKINGRAPH_FUZZ=ON \
    -DSKINGRAPH_BUILD_TESTS=OFF -DSKINGRAPH_BUILD_BENCH=OFF \
    -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
fi
cmake --build build-fuzz --parallel "$(nproc)" --target fuzz_graph_file fuzz_param_text
mkdir -p build-fuzz/corpus/graph build-fuzz/corpus/param build-fuzz/crashes
find presets docs/graphs tests/fixtures -name '*.json' -size -1024k -exec cp {} build-fuzz/corpus/graph/ \;
printf '\x00\x00[{"name":"a","uv":[0.5,0.5]}]' > build-fuzz/corpus/param/points
printf '\x01\x00#ff8800' > build-fuzz/corpus/param/colour
printf '\x02\x000.2,0.3' > build-fuzz/corpus/param/vec
status=0
for target in fuzz_graph_file fuzz_param_text; do
  corpus=build-fuzz/corpus/${target#fuzz_}
  [ "$target" = fuzz_graph_file ] && corpus=build-fuzz/corpus/graph
  [ "$target" = fuzz_param_text ] && corpus=build-fuzz/corpus/param
  echo "fuzz: $target for ${seconds}s on $(ls "$corpus" | wc -l) seeds"
  ASAN_OPTIONS=detect_leaks=1 "build-fuzz/tests/fuzz/$target" -max_total_time="$seconds" -max_len=65536 -timeout=10 \
    -rss_limit_mb=2048 -artifact_prefix=build-fuzz/crashes/ -print_final_stats=1 "$corpus" 2>&1 | tail -n 12 || status=1
done
exit $status
