#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz/) in build-sanitize/ (CMake preset
# `sanitize`: clang, AddressSanitizer, UndefinedBehaviorSanitizer), then runs
# each for SECONDS (default 60) on a seed corpus made from the shipped
# presets, the test fixtures, small files of every format, and the inputs of
# every crash found so far (tests/fuzz/regressions/). A crash, leak or
# timeout leaves its input in build-sanitize/fuzz-crashes/ and fails the run;
# turn each into a regression test. Usage: scripts/fuzz.sh [SECONDS]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
seconds="${1:-60}"
bash scripts/install-deps.sh
[ -f build-sanitize/build.ninja ] || cmake --preset sanitize >/dev/null
targets=(fuzz_graph_file fuzz_param_text fuzz_photo_set fuzz_mesh_file fuzz_image_file skingraph-cook)
cmake --build build-sanitize --parallel "$(nproc)" --target "${targets[@]}"
corpus=build-sanitize/fuzz-corpus
rm -rf "$corpus"
mkdir -p "$corpus"/{graph,param,photo,mesh,image} build-sanitize/fuzz-crashes
# Graph files: every JSON document shipped.
find presets docs tests/fixtures -name '*.json' -size -1024k -exec cp {} "$corpus/graph/" \;
# --set values: two bytes pick the parameter, the rest is the text.
printf '\x00\x00[{"name":"a","uv":[0.5,0.5]}]' > "$corpus/param/points"
printf '\x01\x00#ff8800' > "$corpus/param/colour"
printf '\x02\x000.2,0.3' > "$corpus/param/vec"
# Photo sets: the bundled lights.json (even first byte) and a DiLiGenT triple (odd).
(printf '\x00'; sed 's/photo_/p/g' presets/examples/capture_nose/lights.json) > "$corpus/photo/lights"
printf '\x01p0.png\np1.png\np2.png\np3.png\n\x000.5 0 0.866\n0 0.5 0.866\n-0.5 0 0.866\n0 -0.5 0.866\n\x001 1 1\n1 1 1\n1 1 1\n1 1 1\n' \
  > "$corpus/photo/diligent"
# Meshes: the first byte picks .ply .obj .glb .gltf.
printf '\x01v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nf 1/1 2/2 3/3\nf 1/1 3/3 4/4\n' > "$corpus/mesh/quad_obj"
printf '\x00ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nproperty float s\nproperty float t\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n0 0 0 0 0\n1 0 0 1 0\n1 1 0 1 1\n0 1 0 0 1\n3 0 1 2\n3 0 2 3\n' \
  > "$corpus/mesh/quad_ply"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
cat > "$tmp/mesh.json" <<'JSON'
{"format":"skingraph","version":2,"nodes":[{"id":"head","type":"DefaultHead","params":{"albedo_width":64}},
 {"id":"bake","type":"TangentBake","params":{"basis":"standard"}},{"id":"save","type":"SaveMesh","params":{"path":"head.glb"}}],
 "links":[{"from":"head.mesh","to":"bake.mesh"},{"from":"bake.mesh","to":"save.mesh"}]}
JSON
source "$root/scripts/sanitizer-env.sh"
ASAN_OPTIONS=detect_leaks=0 "${sanitizer_run[@]}" build-sanitize/app/skingraph-cook "$tmp/mesh.json" --output-dir "$tmp" --quiet
(printf '\x02'; head -c 60000 "$tmp/head.glb") > "$corpus/mesh/head_glb"
# Images: the first byte picks .png .exr .tif .jpg .hdr .pfm.
i=0
for ext in png exr tif jpg hdr pfm; do
  oiiotool presets/examples/capture_nose/photo_0.png --resize 16x16 -o "$tmp/seed.$ext" >/dev/null 2>&1 &&
    (printf "\\x$(printf %02x $i)"; cat "$tmp/seed.$ext") > "$corpus/image/seed_$ext"
  i=$((i + 1))
done
for f in tests/fuzz/regressions/*; do
  case "$(basename "$f")" in mesh-*) cp "$f" "$corpus/mesh/" ;; image-*) cp "$f" "$corpus/image/" ;;
    photo-*) cp "$f" "$corpus/photo/" ;; graph-*) cp "$f" "$corpus/graph/" ;; esac
done
export ASAN_OPTIONS="detect_leaks=1:fast_unwind_on_malloc=0"
export LSAN_OPTIONS="suppressions=$root/tests/sanitizers/lsan.supp:print_suppressions=0"
status=0
for target in fuzz_graph_file fuzz_param_text fuzz_photo_set fuzz_mesh_file fuzz_image_file; do
  dir="$corpus/${target#fuzz_}"
  case $target in fuzz_graph_file) dir="$corpus/graph" ;; fuzz_param_text) dir="$corpus/param" ;; fuzz_photo_set) dir="$corpus/photo" ;;
    fuzz_mesh_file) dir="$corpus/mesh" ;; fuzz_image_file) dir="$corpus/image" ;; esac
  seeds=$(ls "$dir" | wc -l)
  log="$tmp/$target.log"
  if "${sanitizer_run[@]}" "build-sanitize/tests/fuzz/$target" -max_total_time="$seconds" -max_len=65536 -timeout=20 -rss_limit_mb=2560 \
      -artifact_prefix=build-sanitize/fuzz-crashes/ -print_final_stats=1 "$dir" >"$log" 2>&1; then
    result=ok
  else
    result=FAILED
    status=1
    grep -E "ERROR|SUMMARY|Test unit written|#[0-9]+ " "$log" | head -n 30
  fi
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo 0)
  echo "fuzz: $target ${seconds}s: $result, $runs executions, corpus $seeds seeds -> $(ls "$dir" | wc -l) inputs"
done
exit $status
