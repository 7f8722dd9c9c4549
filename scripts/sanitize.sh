#!/usr/bin/env bash
# The sanitizer runs of CI (issue 7). Usage: scripts/sanitize.sh [asan|asan-core|tsan|all]
# (default all: asan then tsan).
#   asan: every library, the CLI and every test program built with AddressSanitizer +
#         UndefinedBehaviorSanitizer (-DLIDARCLUST_SANITIZE=address,undefined) in build/asan,
#         and the ctest suite run there: every test program (test_core, test_io, test_pipeline,
#         test_eval, test_fusion, test_viz, test_cli with the ASan CLI, the 10-million-point
#         limit test's run, the install/find_package consumer). Left out: the label `large`
#         (the 100-million-point limit test: ~6 GB without ASan, and ASan's shadow memory and
#         redzones would take it past this machine's memory; CI runs it without sanitizers), and
#         the two tests that bound the peak RSS (Limits.TenMillionPoints, MaxMemory.RunRefuses...):
#         under ASan the RSS also holds its shadow memory, redzones and quarantine, so their
#         bounds measure ASan, not the tool (run on 2026-12-15: no sanitizer report in either,
#         only the bounds failed, 82.7 > 80 bytes per point and 1.25 GB > the 0.92 GB estimate;
#         both pass without sanitizers, in scripts/test.sh). Not in CI (about 40 min on 2
#         loaded cores); CI runs asan-core.
#   asan-core: the same build, but only test_io, test_core and test_pipeline: what CI runs.
#   tsan: ThreadSanitizer build in build/tsan with the std::thread backend of the parallel
#         layer (-DLIDARCLUST_PARALLEL=std, src/lidarclust/core/parallel.hpp: every hand-off is
#         a std::thread start or join, which TSan sees; Debian's libtbb is not instrumented, so
#         the tbb backend cannot be checked by TSan). The programs that run parallel code:
#         test_core (every method also with 1..8 threads), test_pipeline (all but its
#         determinism test, see below), test_eval (batch with several workers), test_fusion (the
#         fusion determinism test, extrinsic refinement with 1 and 2 threads) and test_viz (the
#         renders run the pipeline); TSAN_PROGRAMS="..." runs a subset (CI: test_core,
#         test_pipeline, test_eval, test_fusion). scripts/tsan.supp: only entries for GDAL and OpenCV (it says
#         why).
# Any finding aborts the test that hit it, so the run fails. Benchmarks are not built here.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${LIDARCLUST_JOBS:-$(nproc)}
what=${1:-all}
shared=${LIDARCLUST_SHARED_DATA_DIR:-$PWD/../shared/data}

configure() {  # configure DIR SANITIZERS [CMAKE ARGS...]
  cmake -S . -B "$1" -G Ninja -DCMAKE_BUILD_TYPE=Release -DLIDARCLUST_WERROR=ON \
    -DLIDARCLUST_SANITIZE="$2" -DLIDARCLUST_BUILD_TESTS=ON -DLIDARCLUST_BUILD_BENCH=OFF \
    -DLIDARCLUST_SHARED_DATA_DIR="$shared" "${@:3}" >/dev/null
}

export ASAN_OPTIONS=halt_on_error=1:abort_on_error=1:detect_leaks=1:check_initialization_order=1:strict_init_order=1:detect_stack_use_after_return=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1

if [ "$what" = asan ] || [ "$what" = all ]; then
  echo "== AddressSanitizer + UndefinedBehaviorSanitizer (build/asan): build everything"
  configure build/asan address,undefined
  cmake --build build/asan -j "$jobs"
  echo "== AddressSanitizer + UndefinedBehaviorSanitizer: every test but the label 'large' and the two RSS bounds"
  ctest --test-dir build/asan --output-on-failure -j "$jobs" -LE large \
    -E '^(Limits\.TenMillionPoints|MaxMemory\.RunRefusesBeforeLoadingAndRunsWithinTheEstimate)$'
fi

if [ "$what" = asan-core ]; then
  echo "== AddressSanitizer + UndefinedBehaviorSanitizer (build/asan): test_io, test_core, test_pipeline"
  configure build/asan address,undefined
  cmake --build build/asan -j "$jobs" --target test_io test_core test_pipeline
  for program in test_io test_core test_pipeline; do
    "build/asan/tests/$program" --gtest_brief=1
  done
fi

if [ "$what" = tsan ] || [ "$what" = all ]; then
  # TSAN_PROGRAMS narrows the list (CI: test_core test_pipeline test_eval, for time).
  read -r -a programs <<<"${TSAN_PROGRAMS:-test_core test_pipeline test_eval test_fusion test_viz}"
  echo "== ThreadSanitizer (build/tsan, std::thread backend): build ${programs[*]}"
  configure build/tsan thread -DLIDARCLUST_PARALLEL=std
  cmake --build build/tsan -j "$jobs" --target "${programs[@]}"
  for program in "${programs[@]}"; do
    filter=()
    # Left out under TSan, and only it: the pipeline determinism test (45 whole pipelines: 9
    # methods x 5 runs with 1, 2 and 8 threads, the study preset's k = 200 K-means and exact
    # silhouette among them) ran over 13 minutes under TSan on this loaded 2-core machine
    # without finishing. Its parallel code is what test_core runs under TSan, method by method
    # with 1..8 threads; the test itself runs in every normal build (both backends).
    if [ "$program" = test_pipeline ]; then
      filter=(--gtest_filter=-Determinism.EveryMethodIdenticalForOneTwoAndEightThreadsAndAcrossRuns)
    fi
    echo "== ThreadSanitizer: $program ${filter[*]}"
    TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$PWD/scripts/tsan.supp" \
      "build/tsan/tests/$program" --gtest_brief=1 "${filter[@]}"
  done
fi
