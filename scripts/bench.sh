#!/usr/bin/env bash
# `make bench`: every Google Benchmark binary of the build, one after another.
set -euo pipefail
build="${1:-build}"
found=0
for b in "$build"/testbench/bench/hfgrid_bench_*; do
  [[ -x "$b" ]] || continue
  found=1
  echo "== $(basename "$b") =="
  "$b" --benchmark_counters_tabular=true
done
[[ $found -eq 1 ]] || { echo "no benchmark binaries in $build/testbench/bench" >&2; exit 1; }
