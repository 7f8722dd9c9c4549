#!/usr/bin/env python3
"""Runs several pipeline_bench binaries (e.g. two commits, or a portable and a native build)
side by side on one thread: ROUNDS rounds, each running every binary once with the default
preset, the order shifted by one binary each round, so that a slow stretch of a shared machine
falls on all of them. Prints, per binary, the median over the rounds of each stage's median and
of each round's load + total (with its min and max).

Usage: bench/compare_pipeline_benches.py ROUNDS BENCH [BENCH ...] [-- EXTRA pipeline_bench ARGS]
Example (BENCHMARK.md section 2):
  bench/compare_pipeline_benches.py 10 old/bench/pipeline_bench build/bench/pipeline_bench
"""
import os
import re
import statistics
import subprocess
import sys

STAGES = ["load", "roi", "ground", "cluster", "remnants", "fragments", "boxes", "total (no load)"]


def main(argv):
    if len(argv) < 3 or not argv[1].isdigit():
        sys.exit(__doc__)
    args = argv[2:]
    extra = []
    if "--" in args:
        extra = args[args.index("--") + 1:]
        args = args[:args.index("--")]
    rounds, benches = int(argv[1]), args
    data = {b: {s: [] for s in STAGES} for b in benches}
    for r in range(rounds):
        order = benches[r % len(benches):] + benches[:r % len(benches)]
        for bench in order:
            run = subprocess.run([bench, "--preset", "default", "--repeats", "5", "--threads", "1",
                                  "--set", "indices_enabled=false", *extra],
                                 capture_output=True, text=True, check=True)
            for line in run.stdout.splitlines():
                m = re.match(r"^\| ([a-z ()]+?) \| ([0-9.]+) \|", line)
                if m and m.group(1) in STAGES:
                    data[bench][m.group(1)].append(float(m.group(2)))
        print(f"round {r + 1}/{rounds}, load average {os.getloadavg()[0]:.2f}", file=sys.stderr)
    for bench in benches:
        d = data[bench]
        if any(len(d[s]) != rounds for s in STAGES):
            sys.exit(f"{bench}: a stage is missing from its output")
        with_load = [a + b for a, b in zip(d["load"], d["total (no load)"])]
        stages = " ".join(f"{s.split()[0]}={statistics.median(d[s]):.2f}" for s in STAGES)
        print(f"{bench} {stages} with-load median={statistics.median(with_load):.2f} "
              f"min={min(with_load):.2f} max={max(with_load):.2f} rounds={rounds}")


if __name__ == "__main__":
    main(sys.argv)
