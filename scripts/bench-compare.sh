#!/usr/bin/env bash
# Side-by-side benchmark of two builds in one sitting: for each binary, OLD then NEW with the same
# filter and repetitions; prints a Markdown table of mean +- stddev and the ratio NEW / OLD.
#   scripts/bench-compare.sh OLD_BENCH_DIR NEW_BENCH_DIR [REPETITIONS]
# e.g. scripts/bench-compare.sh /tmp/old/testbench/bench build/testbench/bench 3
# Run it on a quiet machine (nothing else building or testing); it prints the load average.
set -euo pipefail
old="$1" new="$2" reps="${3:-3}"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
declare -A filter=(
  [hfgrid_bench_solvers]='BM_HyprePfmgPcg/random_1024_default/|BM_MultigridChecked/random_1024_(2threads|1thread)/|BM_Multigrid/(empty|random)_(256|1024)/|BM_Cholmod/random_256/|BM_Relax/(jacobi|gs|sor)_random_128/'
  [hfgrid_bench_planner]='BM_Field_Street256|BM_Query_Street256|BM_Field_Street1024'
  [hfgrid_bench_emulator]='BM_EmulatorSettle/n:128/'
)
echo "load at start: $(cut -d' ' -f1-3 /proc/loadavg)"
for b in hfgrid_bench_solvers hfgrid_bench_planner hfgrid_bench_emulator; do
  for tag in old new; do
    dir="$old"; [[ $tag == new ]] && dir="$new"
    "$dir/$b" --benchmark_filter="${filter[$b]}" --benchmark_repetitions="$reps" \
      --benchmark_report_aggregates_only=true --benchmark_format=json > "$out/${tag}_$b.json" 2> /dev/null
  done
done
echo "load at end: $(cut -d' ' -f1-3 /proc/loadavg)"
python3 - "$out" <<'PY'
import json, sys
out = sys.argv[1]
scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}
def load(tag, b):
    r = {}
    for x in json.load(open(f"{out}/{tag}_{b}.json"))["benchmarks"]:
        if x.get("aggregate_name") in ("mean", "stddev"):
            r.setdefault(x["run_name"], {})[x["aggregate_name"]] = x["real_time"] * scale[x["time_unit"]]
    return r
for b in ("hfgrid_bench_solvers", "hfgrid_bench_planner", "hfgrid_bench_emulator"):
    old, new = load("old", b), load("new", b)
    print(f"\n#### {b}\n\n| case | before ms (mean ± sd) | after ms (mean ± sd) | after/before |\n|---|---|---|---|")
    for k, v in old.items():
        if k in new:
            w = new[k]
            print(f"| {k} | {v['mean']:.2f} ± {v.get('stddev', 0):.2f} | {w['mean']:.2f} ± {w.get('stddev', 0):.2f} | {w['mean'] / v['mean']:.3f} |")
PY
