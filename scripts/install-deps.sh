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
  libosmesa6-dev libegl-dev libegl-mesa0 libgl-dev libgles-dev mesa-common-dev libgbm-dev
  qt6-base-dev qt6-base-dev-tools libqt6opengl6-dev libqt6openglwidgets6
  xvfb xauth
  # the sanitizer, ThreadSanitizer and libFuzzer builds (scripts/sanitize.sh, tsan.sh, fuzz.sh)
  clang libclang-rt-14-dev
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
