#!/usr/bin/env bash
# Installs gymsim's Debian 12 packages (as root, or with sudo) and builds it in build/.
set -euo pipefail
cd "$(dirname "$0")/.."
packages=(
  cmake g++ pkg-config
  libmujoco-dev libqhull-dev libeigen3-dev
  libosmesa6-dev libavcodec-dev libavformat-dev libavutil-dev libswscale-dev libyuv-dev
  libpng-dev libtinyxml2-dev
  libcli11-dev nlohmann-json3-dev libfmt-dev libslicot-dev
  libopenmpi-dev openmpi-bin
  libgtest-dev libbenchmark-dev
  python3-dev python3-numpy pybind11-dev python3-pytest
  python3-venv python3-pip python3-setuptools python3-wheel
  python3-matplotlib clang-format
)
sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  $sudo apt-get update
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y --no-install-recommends "${missing[@]}"
fi
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
