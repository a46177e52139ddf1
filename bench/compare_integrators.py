#!/usr/bin/python3
"""The sweeps against the global backward-Euler solve (issue 17): the same sheared suspension
(ld_thinning: Ball-Melrose lubrication with shear-thinning gaps, repulsion, walls; L = 16 a, the
same packing per phi) run with integrator.type = splitting (sweep_tol 1e-2, the default) and
global_implicit (solve_tol as given), for strain 4 with the first unit as transient. Reports per
point eta_r +- its block error, the difference in units of the combined error, the wall seconds
per unit strain and the implicit work per step (sweeps; CG iterations), and writes
bench/results/integrator_comparison.{csv,md}.

Usage: bench/compare_integrators.py [--jobs 2] [--sphlub build/bin/sphlub] [--quick]
  --quick: strain 1.5 (transient 0.5), for a smoke run; the committed table is the full one.
Runs in parallel `--jobs` at a time, each on one thread (OMP_NUM_THREADS=1); the wall seconds
are those of runs sharing the machine with the other jobs.
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor

HERE = os.path.dirname(os.path.abspath(__file__))
POINTS = [(0.3, 10.0), (0.4, 1.0), (0.4, 10.0), (0.4, 113.0), (0.5, 10.0)]
VARIANTS = [("splitting", {}), ("global_implicit", {"integrator.solve_tol": "1e-6"}),
            ("global_implicit", {"integrator.solve_tol": "1e-10"})]


def run(sphlub, out, phi, gs, itype, extra, strain, transient):
    sets = {"spheres.phi": str(phi), "walls.gdot_star": str(gs), "integrator.type": itype,
            "run.strain": str(strain), "run.transient_strain": str(transient),
            "output.trajectory_every": "0", "output.progress": "false"}
    sets.update(extra)
    cmd = [sphlub, "run", "ld_thinning", "--out", out]
    for k, v in sets.items():
        cmd += ["--set", f"{k}={v}"]
    env = dict(os.environ, OMP_NUM_THREADS="1")
    p = subprocess.run(cmd, capture_output=True, text=True, env=env)
    if p.returncode != 0:
        sys.exit(f"compare_integrators: {' '.join(cmd)} failed:\n{p.stderr}")
    s = json.load(open(os.path.join(out, "summary.json")))
    rows = list(csv.DictReader(l for l in open(os.path.join(out, "timeseries.csv"))
                               if not l.startswith("#")))
    sweeps = sum(float(r["sweeps"]) for r in rows) / max(len(rows), 1)
    return {"phi": phi, "gdot_star": gs, "integrator": itype,
            "tol": extra.get("integrator.solve_tol", "1e-2 (sweep_tol)"),
            "eta_r": s["rheology"]["eta_r"], "eta_r_err": s["rheology"]["eta_r_err"],
            "seconds_per_strain": s["run"]["wall_seconds"] / strain,
            "work_per_step": sweeps,
            "unconverged_steps": s["integrator"]["warnings"]["unconverged_sweep_steps"],
            "min_gap": s["rheology"]["min_gap"]}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--sphlub", default=os.path.join(HERE, "..", "build", "bin", "sphlub"))
    ap.add_argument("--quick", action="store_true")
    a = ap.parse_args()
    strain, transient = (1.5, 0.5) if a.quick else (4.0, 1.0)
    tmp = tempfile.mkdtemp(prefix="sphlub_compare_")
    jobs = []
    for phi, gs in POINTS:
        for itype, extra in VARIANTS:
            if extra.get("integrator.solve_tol") == "1e-10" and (phi, gs) != (0.4, 10.0):
                continue  # the tight tolerance at one point only
            tag = f"{phi}_{gs}_{itype}_{extra.get('integrator.solve_tol', '')}"
            jobs.append((os.path.join(tmp, tag), phi, gs, itype, extra))
    with ThreadPoolExecutor(a.jobs) as ex:
        res = list(ex.map(lambda j: run(a.sphlub, j[0], j[1], j[2], j[3], j[4], strain,
                                        transient), jobs))
    ver = subprocess.run(["git", "-C", HERE, "rev-parse", "--short", "HEAD"],
                         capture_output=True, text=True).stdout.strip()
    outdir = os.path.join(HERE, "results")
    os.makedirs(outdir, exist_ok=True)
    name = "integrator_comparison" + ("_quick" if a.quick else "")
    with open(os.path.join(outdir, name + ".csv"), "w") as f:
        w = csv.DictWriter(f, fieldnames=list(res[0].keys()))
        w.writeheader()
        w.writerows(res)
    ref = {(r["phi"], r["gdot_star"]): r for r in res if r["integrator"] == "splitting"}
    lines = [f"# Sweeps against the global backward-Euler solve (bench/compare_integrators.py)",
             "",
             f"ld_thinning at L = 16 a, strain {strain} (transient {transient}), one thread per "
             f"run, {a.jobs} runs at a time on this machine; sphlub {ver}. eta_r +- its block "
             "error; diff = (eta_r - eta_r,splitting) / sqrt(err^2 + err_splitting^2); s/strain = "
             "wall seconds per unit strain; work = sweeps (splitting) or CG iterations "
             "(global_implicit) per step.", "",
             "| phi | gdot* | integrator | tol | eta_r | diff | s/strain | work/step | "
             "unconverged steps |",
             "|---|---|---|---|---|---|---|---|---|"]
    for r in res:
        b = ref[(r["phi"], r["gdot_star"])]
        d = (r["eta_r"] - b["eta_r"]) / math.hypot(r["eta_r_err"], b["eta_r_err"])
        lines.append(f"| {r['phi']} | {r['gdot_star']:g} | {r['integrator']} | {r['tol']} | "
                     f"{r['eta_r']:.3f} +- {r['eta_r_err']:.3f} | "
                     f"{'' if r is b else f'{d:+.2f}'} | {r['seconds_per_strain']:.1f} | "
                     f"{r['work_per_step']:.1f} | {r['unconverged_steps']} |")
    open(os.path.join(outdir, name + ".md"), "w").write("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
