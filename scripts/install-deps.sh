#!/usr/bin/env bash
# Installs every Debian 12 package SkinGraph needs to build, test and run.
# Idempotent: packages already present are skipped, `apt-get update` runs at most once.
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build ccache pkg-config
  libgtest-dev libgmock-dev libbenchmark-dev
  nlohmann-json3-dev libglm-dev libtbb-dev
  # openimageio-tools: Debian's OpenImageIO CMake config refers to its binaries
  libopencv-dev libopenimageio-dev openimageio-tools libopenexr-dev
  libassimp-dev
  # zlib and libdeflate: SkinGraph's own parallel PNG and EXR encoders (nodes/io/)
  zlib1g-dev libdeflate-dev
  libosmesa6-dev libegl-dev libegl-mesa0 libgl-dev libgles-dev mesa-common-dev libgbm-dev
  qt6-base-dev qt6-base-dev-tools libqt6opengl6-dev libqt6openglwidgets6
  xvfb xauth
  # the sanitizer, ThreadSanitizer and libFuzzer builds (scripts/sanitize.sh, tsan.sh, fuzz.sh)
  clang libclang-rt-14-dev
  # Node.js runs the Khronos glTF-Validator (tools/npm) in the interop tests;
  # Blender imports the written glTF and computes its own MikkTSpace tangents
  # (its glTF importer needs numpy)
  nodejs
  blender python3-numpy
  # the farm tests start a one-node Slurm cluster on localhost (scripts/slurm-local.sh);
  # the install test validates the .desktop file and builds the .deb (dpkg-shlibdeps)
  slurm-wlm munge
  desktop-file-utils dpkg-dev
  # script(1), which gives the cook a terminal in the live-progress test
  bsdutils
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

# Debian's nodejs comes without npm; a Node.js that bundles npm needs no package.
if ! command -v npm >/dev/null 2>&1; then missing+=(npm); fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
else
  echo "install-deps: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# npm tools the tests run (Debian lacks them), pinned by tools/npm/package-lock.json.
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
stamp="$root/tools/npm/node_modules/.skingraph-installed-lock.json"
if ! cmp -s "$root/tools/npm/package-lock.json" "$stamp" 2>/dev/null; then
  echo "install-deps: npm ci in tools/npm"
  (cd "$root/tools/npm" && npm ci --no-audit --no-fund --loglevel=error)
  cp "$root/tools/npm/package-lock.json" "$stamp"
fi
