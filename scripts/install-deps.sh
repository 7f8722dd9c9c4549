#!/usr/bin/env bash
# Installs everything lidarclust needs to build and test, from Debian 12 packages only.
# Usage: sudo scripts/install-deps.sh [--references]
#   --references  also installs PCL 1.13 and Open3D 0.16 (C++ and Python), used only by
#                 bench/references/ to compare (never by the library).
set -euo pipefail
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
packages=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev libnanoflann-dev libtbb-dev libcli11-dev nlohmann-json3-dev libfmt-dev
  libyaml-cpp-dev libopencv-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  clang-format clang-tidy
  clang libclang-rt-14-dev  # libFuzzer + ASan/UBSan runtimes: scripts/fuzz.sh (fuzz/)
  python3 python3-numpy python3-sklearn
  chromium  # headless browser test of the HTML viewer (tests/viz/browser_viewer_test.cpp)
)
if [ "${1:-}" = "--references" ]; then
  packages+=(libpcl-dev python3-open3d libopen3d-dev python3-threadpoolctl)
fi
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${packages[@]}"
