#!/usr/bin/env python3
"""Markdown tables for docs/performance.md from hfgrid_bench_solvers' JSON output.

Usage: build/testbench/bench/hfgrid_bench_solvers --benchmark_out=bench.json --benchmark_out_format=json
       python3 testbench/bench/perf_table.py bench.json
Times are the benchmarks' real (wall-clock) times in seconds; ratios are taken within one run.
"""
import json
import sys


def seconds(b, key="real_time"):
    scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[b.get("time_unit", "ns")]
    return b[key] * scale


def its(b):
    return b.get("its", b.get("iterations", 0))


def main(path):
    with open(path) as f:
        data = json.load(f)
    runs = {}
    for b in data["benchmarks"]:
        if b.get("run_type", "iteration") != "iteration" or b.get("error_occurred"):
            continue
        name = b["name"].split("/")
        runs[name[0] + "/" + name[1]] = b
    ctx = data.get("context", {})
    print(f"Run {ctx.get('date', '?')} on {ctx.get('host_name', '?')}: {ctx.get('num_cpus', '?')} CPUs "
          f"at {ctx.get('mhz_per_cpu', '?')} MHz, load average {ctx.get('load_avg', '?')}.\n")

    # The side-by-side comparison of the performance target.
    hyp = {k: v for k, v in runs.items() if k.startswith("BM_HyprePfmgPcg/")}
    chol = runs.get("BM_Cholmod/random_1024")
    if hyp:
        best_h = min(hyp.values(), key=seconds)
        print("| solver (1024x1024, 20% random, rel. residual 1e-10) | wall s | main-thread CPU s | iterations | "
              "hypre best / this (wall) | CHOLMOD / this (wall) |")
        print("|---|---|---|---|---|---|")
        rows = list(hyp.items())
        rows += [(k, v) for k, v in runs.items() if k.startswith("BM_MultigridChecked/random_1024")]
        if chol:
            rows.append(("BM_Cholmod/random_1024", chol))
        for k, b in rows:
            t = seconds(b)
            vs_c = f"{seconds(chol) / t:.1f}" if chol else "-"
            print(f"| {k} ({b.get('label', '')}) | {t:.3f} | {seconds(b, 'cpu_time'):.3f} | {its(b):.0f} | "
                  f"{seconds(best_h) / t:.2f} | {vs_c} |")
        print()

    # Multigrid and CHOLMOD on the size ladder.
    print("| map | multigrid wall s | multigrid main-thread CPU s | its | CHOLMOD wall s | CHOLMOD / multigrid (wall) |")
    print("|---|---|---|---|---|---|")
    for k, b in runs.items():
        if not k.startswith("BM_Multigrid/"):
            continue
        case = k.split("/", 1)[1]
        c = runs.get("BM_Cholmod/" + case)
        cs = f"{seconds(c):.3f}" if c else "-"
        ratio = f"{seconds(c) / seconds(b):.1f}" if c else "-"
        print(f"| {b.get('label', case)} | {seconds(b):.4f} | {seconds(b, 'cpu_time'):.4f} | {its(b):.0f} | {cs} | "
              f"{ratio} |")
    print()

    # Relaxations.
    print("| relaxation to 1e-10 | seconds | sweeps |")
    print("|---|---|---|")
    for k, b in runs.items():
        if k.startswith("BM_Relax/"):
            print(f"| {k.split('/', 1)[1]} ({b.get('label', '')}) | {seconds(b):.4f} | {its(b):.0f} |")
    print()
    print("| relaxation, time per sweep | seconds per sweep |")
    print("|---|---|")
    for k, b in runs.items():
        if k.startswith("BM_Sweep/"):
            print(f"| {k.split('/', 1)[1]} ({b.get('label', '')}) | {b.get('sweep_s', 0):.5f} |")


if __name__ == "__main__":
    main(sys.argv[1])
