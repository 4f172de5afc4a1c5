#!/usr/bin/env bash
# AddressSanitizer + UndefinedBehaviorSanitizer run of the editor: its whole GUI
# test suite and the `--select NODE --screenshot` path, in build-asan/.
# Fails on any UBSan report, any ASan error, and any leak with a frame in
# SkinGraph's own code; leaks wholly inside third-party libraries (libdbus,
# Mesa's driver, Qt's plugins) are listed and allowed (docs/reliability.md).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
bash scripts/install-deps.sh
if [ ! -f build-asan/build.ninja ]; then
  cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined" \
    -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined"
fi
cmake --build build-asan --parallel "$(nproc)" --target test_editor skingraph
logs="$(mktemp -d)"
trap 'rm -rf "$logs"' EXIT
export ASAN_OPTIONS="detect_leaks=1:halt_on_error=0:log_path=$logs/asan"
export UBSAN_OPTIONS="print_stacktrace=1:log_path=$logs/ubsan"
export QT_QPA_PLATFORM=xcb
status=0
bash tests/app/editor/run-under-xvfb.sh build-asan/tests/test_editor || status=$?
xvfb-run -a -s "-screen 0 1920x1080x24 -nolisten tcp" build-asan/app/skingraph tests/fixtures/editor_small.json \
  --select grow --screenshot "$logs/shot.png" --timeout 300 || status=$?
python3 - "$logs" <<'PY' || status=1
import glob, re, sys
bad, allowed = [], []
for path in sorted(glob.glob(sys.argv[1] + "/*san.*")):
    text = open(path, errors="replace").read()
    if "runtime error" in text:
        bad.append(f"{path}: undefined behaviour\n{text[:2000]}")
    for report in re.split(r"\n(?=(?:Direct|Indirect) leak)", text):
        if not re.match(r"(Direct|Indirect) leak", report):
            if "ERROR: AddressSanitizer" in report:
                bad.append(f"{path}: {report[:2000]}")
            continue
        ours = re.search(r"skg::|/app/|/graph_runtime/|/nodes/|/preview/", report)
        (bad if ours else allowed).append(report.split("\n\n")[0])
print(f"sanitize-editor: {len(allowed)} leak report(s) wholly in third-party libraries (allowed)")
for b in bad:
    print("sanitize-editor: PROJECT FINDING\n" + b)
sys.exit(1 if bad else 0)
PY
if [ "$status" -ne 0 ]; then echo "sanitize-editor: FAILED"; exit "$status"; fi
echo "sanitize-editor: clean of project frames"
