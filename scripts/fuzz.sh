#!/usr/bin/env bash
# Builds the libFuzzer targets of fuzz/ (clang, ASan + UBSan) in build/fuzz and runs them.
#   scripts/fuzz.sh smoke [SECONDS_PER_TARGET]  each target over its committed corpus for that
#                                               long (default 60); fails on any finding
#   scripts/fuzz.sh campaign [RUNS]             the long campaign: per target RUNS executions
#                                               (default 10000000) or one hour, whichever comes
#                                               first; figures to build/fuzz/campaign/table-<time>-<pid>.md
#   scripts/fuzz.sh build                       only configure and build
# Environment: FUZZ_TARGETS="pcd ply" restricts the targets; FUZZ_MAX_TIME (campaign, seconds,
# default 3600). One fuzzer at a time in one process (no -jobs/-fork): the machine is shared.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
mode=${1:-smoke}
build=build/fuzz
all_targets=(kitti_bin semantic_kitti pcd ply kitti_object_calib kitti_raw_calib odometry_calib
             kitti_label camera_yaml timestamps detections config)
read -r -a targets <<<"${FUZZ_TARGETS:-${all_targets[*]}}"

# The dictionary of a target, if its format is a text one.
dict_of() {
  case $1 in
    pcd) echo fuzz/dict/pcd.dict ;;
    ply) echo fuzz/dict/ply.dict ;;
    kitti_object_calib | kitti_raw_calib | odometry_calib) echo fuzz/dict/kitti_calib.dict ;;
    kitti_label) echo fuzz/dict/kitti_label.dict ;;
    camera_yaml) echo fuzz/dict/camera_yaml.dict ;;
    timestamps) echo fuzz/dict/timestamps.dict ;;
    detections) echo fuzz/dict/detections.dict ;;
    config) echo fuzz/dict/config.dict ;;
  esac
}

build_fuzzers() {
  if [ ! -f "$build/build.ninja" ]; then
    CXX=clang++ cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=None \
      "-DCMAKE_CXX_FLAGS=-O1 -gline-tables-only" -DLIDARCLUST_BUILD_FUZZERS=ON \
      -DLIDARCLUST_BUILD_TESTS=OFF -DLIDARCLUST_BUILD_BENCH=OFF -DLIDARCLUST_WERROR=ON >/dev/null
  fi
  local exes=()
  for t in "${targets[@]}"; do exes+=("${t}_fuzz"); done
  cmake --build "$build" --target "${exes[@]}" -j2
}

# Runs one target; libFuzzer exits non-zero on a crash, leak, timeout or OOM and writes the
# input to the artifact prefix.
run_target() {
  local t=$1 log=$2
  shift 2
  local dict args=()
  dict=$(dict_of "$t")
  if [ -n "$dict" ]; then args+=("-dict=$root/$dict"); fi
  local findings="$root/$build/findings/$t"
  mkdir -p "$findings"
  # ASan never hands freed memory back to the kernel, and recycles its quarantine in small
  # batches: its madvise calls and the memset of a 256 MB quarantine's recycling stalled for over
  # a second on a loaded machine and were reported as timeouts (findings 8 and 11).
  ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}allocator_release_to_os_interval_ms=-1:quarantine_size_mb=16" \
    "$root/$build/fuzz/${t}_fuzz" -timeout=1 -rss_limit_mb=2048 \
      -print_final_stats=1 -artifact_prefix="$findings/" "${args[@]}" "$@" >"$log" 2>&1
}

case $mode in
  build)
    build_fuzzers
    ;;
  smoke)
    seconds=${2:-60}
    build_fuzzers
    mkdir -p "$build/smoke"
    failed=()
    for t in "${targets[@]}"; do
      # A scratch copy of the corpus: new inputs must not land in the committed one.
      scratch="$build/smoke/corpus-$t"
      rm -rf "$scratch"
      mkdir -p "$scratch"
      cp fuzz/corpus/"$t"/* "$scratch"/
      if run_target "$t" "$build/smoke/$t.log" -max_total_time="$seconds" "$root/$scratch"; then
        echo "fuzz smoke $t: ok ($(grep -o 'stat::number_of_executed_units: *[0-9]*' \
          "$build/smoke/$t.log" | grep -o '[0-9]*$') runs)"
      else
        echo "fuzz smoke $t: FAILED (log: $build/smoke/$t.log)"
        tail -n 30 "$build/smoke/$t.log"
        failed+=("$t")
      fi
    done
    if [ ${#failed[@]} -gt 0 ]; then
      echo "fuzz smoke: findings in ${failed[*]}" >&2
      exit 1
    fi
    ;;
  campaign)
    runs=${2:-10000000}
    max_time=${FUZZ_MAX_TIME:-3600}
    build_fuzzers
    out="$build/campaign"
    mkdir -p "$out"
    # One table per invocation, so that campaigns on different targets can run side by side
    # (each target's log and corpus are its own).
    table="$out/table-$(date -u +%Y%m%dT%H%M%SZ)-$$.md"
    {
      echo "| target | executions | exec/s | cov | ft | corpus (files) | findings |"
      echo "|---|---:|---:|---:|---:|---:|---|"
    } >"$table"
    status=0
    for t in "${targets[@]}"; do
      corpus="$out/corpus-$t"
      mkdir -p "$corpus"
      cp -n fuzz/corpus/"$t"/* "$corpus"/ 2>/dev/null || true
      echo "fuzz campaign $t: -runs=$runs -max_total_time=$max_time ($(date -u +%H:%M:%S))"
      finding="none"
      if ! run_target "$t" "$out/$t.log" -runs="$runs" -max_total_time="$max_time" \
        "$root/$corpus"; then
        finding="$(grep -m1 -oE 'ERROR: [A-Za-z]+: [a-z-]+|ERROR: libFuzzer: [a-z-]+|fuzz check failed' \
          "$out/$t.log" || echo crash) (see $out/$t.log)"
        status=1
      fi
      execs=$(grep -oE 'stat::number_of_executed_units: *[0-9]+' "$out/$t.log" | grep -oE '[0-9]+$' || echo 0)
      speed=$(grep -oE 'stat::average_exec_per_sec: *[0-9]+' "$out/$t.log" | grep -oE '[0-9]+$' || echo 0)
      last=$(grep -E '^#[0-9]+' "$out/$t.log" | grep -E 'cov: [0-9]+' | tail -n 1)
      cov=$(echo "$last" | grep -oE 'cov: [0-9]+' | grep -oE '[0-9]+' || echo ?)
      ft=$(echo "$last" | grep -oE 'ft: [0-9]+' | grep -oE '[0-9]+' || echo ?)
      files=$(find "$corpus" -type f | wc -l)
      echo "| $t | $execs | $speed | $cov | $ft | $files | $finding |" >>"$table"
    done
    cat "$table"
    exit $status
    ;;
  *)
    echo "usage: scripts/fuzz.sh smoke [SECONDS_PER_TARGET] | campaign [RUNS] | build" >&2
    exit 2
    ;;
esac
