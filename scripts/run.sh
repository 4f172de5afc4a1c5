#!/usr/bin/env bash
# The main job: set up, build, then cook the default full-face graph headless
# and print where its maps went. (Opens the editor instead once it exists and a
# display is available.) Extra arguments go to skingraph-cook.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
bash scripts/build.sh
out="${SKINGRAPH_OUT:-$root/out/full_face}"
mkdir -p "$out"
exec build/app/skingraph-cook presets/full_face.json --output-dir "$out" --report "$out/report.json" "$@"
