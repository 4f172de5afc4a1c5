#!/usr/bin/env bash
# The main job: set up, build, then open the node editor on the default
# full-face graph when a display is available; without one, cook that graph
# headless and print where its maps and the rendered head went.
# Extra arguments go to skingraph (with a display) or skingraph-cook.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
bash scripts/build.sh
if [ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ] && [ -z "${SKINGRAPH_HEADLESS:-}" ]; then
  exec build/app/skingraph presets/full_face.json "$@"
fi
out="${SKINGRAPH_OUT:-$root/out/full_face}"
mkdir -p "$out"
exec build/app/skingraph-cook presets/full_face.json --output-dir "$out" --report "$out/report.json" "$@"
