#!/usr/bin/env bash
# The sanitizer runs of CI (issue 7). Usage: scripts/sanitize.sh [asan|tsan|all]  (default all)
#   asan: every library, the CLI and every test program built with AddressSanitizer +
#         UndefinedBehaviorSanitizer (-DLIDARCLUST_SANITIZE=address,undefined) in build/asan,
#         and the whole ctest suite run there (the install/find_package consumer included).
#   asan-core: the same build, but only test_io, test_core and test_pipeline (what CI runs).
#   tsan: ThreadSanitizer build in build/tsan of the programs that run our parallel (TBB) code:
#         test_core (K-means, Euclidean, DBSCAN, nearest neighbours, RANSAC, indices, voxel hash,
#         each also with 1..8 threads), test_pipeline (the pipeline with TBB's default of one
#         thread per core) and test_eval (batch with several workers); with
#         scripts/tsan.supp (TBB's own internals only, each entry justified there).
# Any finding aborts the test that hit it, so the run fails. Benchmarks are not built here.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${LIDARCLUST_JOBS:-$(nproc)}
what=${1:-all}
shared=${LIDARCLUST_SHARED_DATA_DIR:-$PWD/../shared/data}

configure() {  # configure DIR SANITIZERS
  cmake -S . -B "$1" -G Ninja -DCMAKE_BUILD_TYPE=Release -DLIDARCLUST_WERROR=ON \
    -DLIDARCLUST_SANITIZE="$2" -DLIDARCLUST_BUILD_TESTS=ON -DLIDARCLUST_BUILD_BENCH=OFF \
    -DLIDARCLUST_SHARED_DATA_DIR="$shared" >/dev/null
}

if [ "$what" = asan ] || [ "$what" = all ]; then
  echo "== AddressSanitizer + UndefinedBehaviorSanitizer (build/asan): build"
  configure build/asan address,undefined
  cmake --build build/asan -j "$jobs"
  echo "== AddressSanitizer + UndefinedBehaviorSanitizer: all tests"
  ASAN_OPTIONS=halt_on_error=1:abort_on_error=1:detect_leaks=1:check_initialization_order=1:strict_init_order=1:detect_stack_use_after_return=1 \
  UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
    ctest --test-dir build/asan --output-on-failure -j "$jobs"
fi

if [ "$what" = asan-core ]; then
  # The subset CI runs: the parsers (test_io, the fuzzers' regression inputs among them), the
  # algorithms (test_core) and the pipeline (test_pipeline), each clean under ASan + UBSan.
  echo "== AddressSanitizer + UndefinedBehaviorSanitizer (build/asan): test_io, test_core, test_pipeline"
  configure build/asan address,undefined
  cmake --build build/asan -j "$jobs" --target test_io test_core test_pipeline
  for program in test_io test_core test_pipeline; do
    ASAN_OPTIONS=halt_on_error=1:abort_on_error=1:detect_leaks=1:check_initialization_order=1:strict_init_order=1:detect_stack_use_after_return=1 \
    UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
      "build/asan/tests/$program" --gtest_brief=1
  done
fi

if [ "$what" = tsan ] || [ "$what" = all ]; then
  echo "== ThreadSanitizer (build/tsan): build the parallel code's tests"
  configure build/tsan thread
  cmake --build build/tsan -j "$jobs" --target test_core test_pipeline test_eval
  echo "== ThreadSanitizer: test_core, test_pipeline, test_eval"
  for program in test_core test_pipeline test_eval; do
    TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$PWD/scripts/tsan.supp" \
      "build/tsan/tests/$program" --gtest_brief=1
  done
fi
