#!/usr/bin/env python3
"""Side-by-side SPH speed of two builds (issue 17): the same benchmark binaries of a baseline
build and of the current one, run alternately in one session on one machine, so that the
numbers compare (a machine's speed drifts between sessions).

Usage: bench/compare_builds.py OLD_BIN NEW_BIN [--out FILE.md] [--repeat N] [--states DIR]
  OLD_BIN, NEW_BIN  folders holding bench_sph, bench_suspension and bench_production (e.g. a
                    worktree of the previous commit built with `make`, and build/bin)
  --states DIR      the sheared states of bench/make_states.sh (default build/bench_states;
                    the production rows are skipped when a state is missing)
  --repeat N        runs of each (binary, case), alternating; the table gives the median
Prints a markdown table of particle-steps/s per core (and seconds per unit strain for the
production states) with the ratio new/old; --out writes it to a file as well.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys

# (label, binary, filter, threads, counter): counter is read from the benchmark's JSON
CASES = [
    ("pure fluid step, N = 1e5", "bench_sph", "BM_SphStep/100000/1/", 1, "per_core"),
    ("pure fluid step, N = 1e5", "bench_sph", "BM_SphStep/100000/2/", 2, "per_core"),
    ("suspension step from t = 0, L = 8 a", "bench_suspension", "BM_SuspensionStep/8/", 1,
     "per_core"),
    ("suspension step from t = 0, L = 8 a", "bench_suspension", "BM_SuspensionStep/8/", 2,
     "per_core"),
    ("suspension, sheared state, L = 8 a", "bench_production", "BM_SphSuspension/phi04_L8/", 1,
     "per_core"),
    ("suspension, sheared state, L = 8 a", "bench_production", "BM_SphSuspension/phi04_L8/", 2,
     "per_core"),
    ("suspension, sheared state, L = 16 a", "bench_production", "BM_SphSuspension/phi04_L16/",
     1, "per_core"),
    ("suspension, sheared state, L = 16 a", "bench_production", "BM_SphSuspension/phi04_L16/",
     2, "per_core"),
]


def run(binary, filt, threads, states):
    env = dict(os.environ, OMP_NUM_THREADS=str(threads), SPHLUB_BENCH_STATES=states)
    out = subprocess.run([binary, f"--benchmark_filter={filt}", "--benchmark_format=json"],
                         env=env, capture_output=True, text=True, check=False)
    if out.returncode != 0:
        sys.exit(f"compare_builds: {binary} {filt} failed:\n{out.stderr[-2000:]}")
    rows = [b for b in json.loads(out.stdout)["benchmarks"] if b.get("run_type") != "aggregate"]
    return rows[0] if rows else None


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("old")
    ap.add_argument("new")
    ap.add_argument("--out")
    ap.add_argument("--repeat", type=int, default=2)
    ap.add_argument("--states", default="build/bench_states")
    a = ap.parse_args()
    states = os.path.abspath(a.states)
    lines = ["| case | threads | old, per core | new, per core | new/old | old s/strain | "
             "new s/strain |", "|---|---|---|---|---|---|---|"]
    for label, exe, filt, threads, counter in CASES:
        vals = {"old": [], "new": []}
        strain = {"old": [], "new": []}
        for _ in range(a.repeat):
            for side in ("old", "new"):
                r = run(os.path.join(getattr(a, side), exe), filt, threads, states)
                if r is None or counter not in r:
                    continue
                vals[side].append(r[counter])
                if "seconds_per_strain" in r:
                    strain[side].append(r["seconds_per_strain"])
        if not vals["old"] or not vals["new"]:
            print(f"compare_builds: skipped {label} ({threads} threads): no result",
                  file=sys.stderr)
            continue
        o, n = statistics.median(vals["old"]), statistics.median(vals["new"])
        so = f"{statistics.median(strain['old']):.0f}" if strain["old"] else "-"
        sn = f"{statistics.median(strain['new']):.0f}" if strain["new"] else "-"
        lines.append(f"| {label} | {threads} | {o:.3g} | {n:.3g} | {n / o:.2f} | {so} | {sn} |")
        print(lines[-1], flush=True)
    text = "\n".join(lines) + "\n"
    if a.out:
        with open(a.out, "w") as f:
            f.write(text)


if __name__ == "__main__":
    main()
