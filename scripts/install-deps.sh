#!/usr/bin/env bash
# Installs the Debian 12 packages phase needs to build, test and benchmark, skipping those that
# are already there. Runs apt-get as root (or through sudo).
set -euo pipefail

packages=(
  build-essential cmake git pkg-config clang-format clang libclang-rt-14-dev
  libeigen3-dev libcli11-dev libfmt-dev libtomlplusplus-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libboost-dev libsundials-dev
  gnuplot-nox
  # Seeing it: OpenGL through glvnd + EGL with Mesa's software rasteriser (no GPU, no display),
  # GLFW and Dear ImGui for the viewer, stb for PNG, ffmpeg for video, Xvfb for the viewer test.
  libgl-dev libegl-dev libegl-mesa0 libgl1-mesa-dri libglfw3-dev libimgui-dev libstb-dev
  ffmpeg xvfb xauth libxml2-utils
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]} == 0)); then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
sudo=()
if [ "$(id -u)" -ne 0 ]; then sudo=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update -qq
"${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
