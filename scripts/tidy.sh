#!/usr/bin/env bash
# clang-tidy over every source of src/ and apps/ with the checks of .clang-tidy (warnings are
# errors there). Usage: scripts/tidy.sh [BUILD_DIR]  (default build/test, configured if needed;
# only its compile_commands.json is used, nothing is built). Fails listing the findings.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${1:-build/test}
jobs=${LIDARCLUST_JOBS:-$(nproc)}
if [ ! -f "$build_dir/compile_commands.json" ]; then
  cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
fi
# The viewer's generated asset file is in the build dir, not in src/, so the filter skips it.
run-clang-tidy -p "$build_dir" -j "$jobs" -quiet "$PWD/(src|apps)/" >"$build_dir/clang-tidy.log" 2>&1 \
  || { sed 's/\x1b\[[0-9;]*m//g' "$build_dir/clang-tidy.log" | grep -E "(error|warning):" | sort -u; \
       echo "clang-tidy: findings above (full log: $build_dir/clang-tidy.log)"; exit 1; }
echo "clang-tidy: src/ and apps/ clean"
