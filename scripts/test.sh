#!/usr/bin/env bash
# The test command: configures with warnings as errors, builds everything, checks formatting,
# and runs the whole test suite. Usage: scripts/test.sh  (from any directory)
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${LIDARCLUST_TEST_BUILD_DIR:-build/test}
jobs=${LIDARCLUST_JOBS:-$(nproc)}

echo "== format check (clang-format)"
scripts/check-format.sh

echo "== configure and build ($build_dir)"
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release -DLIDARCLUST_WERROR=ON \
  -DLIDARCLUST_BUILD_TESTS=ON -DLIDARCLUST_BUILD_BENCH=ON >/dev/null
cmake --build "$build_dir" -j "$jobs"

echo "== tests"
# The 100-million-point limit test (label `large`, minutes and ~6 GB) runs on its own in CI:
#   ctest --test-dir build/test -L large --output-on-failure
ctest --test-dir "$build_dir" --output-on-failure -j "$jobs" -LE large
