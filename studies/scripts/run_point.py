#!/usr/bin/env python3
"""Runs one point of the studies' campaign and reduces its outputs to point.json.

    run_point.py --sphlub BIN --scene SCENE --out DIR --threads N --meta JSON [--set K=V ...]

- Runs `sphlub run SCENE --out DIR --set ...` (lubrication-dynamics points checkpoint every
  few minutes of work: an interrupted point, e.g. a Slurm job past its time limit that got
  SIGTERM, continues from DIR/checkpoint.h5 when the workflow is run again).
- Measures the cost in core-seconds (user + system CPU time of the run, summed over resumed
  chunks in DIR/cost.json).
- Writes DIR/point.json: the point's parameters, eta_r with its block-average error, gdot_eff,
  strain, stress by component, gap statistics for Fig. 2 (fraction of lubricated pairs above
  gdot_c = 10 gdot*_in,max, smallest gaps, quantiles, a 2-D histogram), cost and provenance
  (commit, sphlub version, date, command); and DIR/gaps.csv, a subsample of at most 2500
  (s, gdot_loc) pairs for the scatter plot. Large files (trajectory, checkpoint, the full gap
  samples) are removed once the point is reduced; summary.json and timeseries.csv stay.
Exit status: that of sphlub when it fails (the workflow then marks the point incomplete).
"""
from __future__ import annotations

import argparse
import datetime
import json
import math
import os
import random
import re
import resource
import socket
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import gapstats  # noqa: E402


def git_commit(root: Path) -> str:
    try:
        rev = subprocess.run(["git", "-C", str(root), "rev-parse", "--short=12", "HEAD"],
                             capture_output=True, text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(root), "status", "--porcelain", "--", "src"],
                               capture_output=True, text=True).stdout.strip()
        return rev + ("+dirty-src" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def child_cpu_seconds() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def run_sphlub(a, out: Path) -> tuple[int, list[str]]:
    env = dict(os.environ, OMP_NUM_THREADS=str(a.threads))
    ckpt = out / "checkpoint.h5"
    if a.mode == "ld" and ckpt.exists():
        cmd = [a.sphlub, "run", "--restart", str(ckpt), "--out", str(out)]
    else:
        cmd = [a.sphlub, "run", a.scene, "--out", str(out)]
        for s in a.set:
            cmd += ["--set", s]
    if a.mode == "ld":
        cmd += ["--checkpoint-every", str(a.checkpoint_every)]
    log = open(out / "run.log", "a")
    log.write(f"# {datetime.datetime.now().isoformat(timespec='seconds')} {' '.join(cmd)}\n")
    log.flush()
    rc = subprocess.run(cmd, env=env, stdout=log, stderr=subprocess.STDOUT).returncode
    return rc, cmd


def results_of(summary: dict, mode: str) -> dict:
    """The fields of a run's summary.json the studies use, under one set of names (schema 2, one
    layout for every mode; the two earlier layouts are still read)."""
    if str(summary.get("schema", "")).startswith("sphlub-summary/"):
        run, rh, parts = summary["run"], summary["rheology"], summary["particles"]
        out = {
            "eta_r": rh["eta_r"], "eta_r_err": rh["eta_r_err"], "gdot_eff": rh["gdot_eff"],
            "gdot_nominal": rh["gdot_nominal"], "min_gap": rh["min_gap"],
            "samples_averaged": rh["samples_averaged"], "steps": run["steps_done"],
            "interrupted": run["interrupted"], "wall_seconds": run["wall_seconds"],
            "warnings": (summary.get("integrator") or {}).get("warnings"),
            "n_spheres": parts["spheres"],
        }
        if mode == "sph":
            sph = summary["sph"]
            dd = sph["density_deviation"]
            out.update({
                "phi_bulk": sph.get("phi_bulk"),
                "eta_r_by_component": rh.get("eta_r_by_effect"),
                "virial_eta_r_by_effect": sph.get("virial_eta_r_by_effect"),
                "density_deviation_max": dd.get("max"),
                "density_deviation_p99_mean": dd.get("p99_mean"),
                "density_deviation_max_sphere_distance": dd.get("max_sphere_distance"),
                "density_deviation_max_wall_distance": dd.get("max_wall_distance"),
                "n_boundary_particles": f"{parts['spheres']} ({parts['sphere_boundary']})",
            })
        else:
            out.update({
                "sigma_xz_by_component": rh.get("sigma_xz_by_effect"),
                "max_sweeps_used": summary["integrator"]["max_sweeps_used"],
                "phi": rh["phi"],
            })
        return out
    if mode == "sph":
        r = summary["results"]
        derived = summary["describe"].get("derived", {})
        return {
            "eta_r": r["eta_r"], "eta_r_err": r["eta_r_err"], "gdot_eff": r["gdot_eff"],
            "gdot_nominal": r["gdot"], "min_gap": r["min_gap"], "phi_bulk": r.get("phi_bulk"),
            "samples_averaged": r["samples_averaged"], "steps": r["steps_done"],
            "interrupted": r["interrupted"], "wall_seconds": r["wall_seconds"],
            "eta_r_by_component": r.get("eta_r_by_component"),
            "virial_eta_r_by_effect": r.get("virial_eta_r_by_effect"),
            "density_deviation_max": r.get("density_deviation_max"),
            "density_deviation_p99_mean": r.get("density_deviation_p99_mean"),
            "density_deviation_max_sphere_distance": r.get(
                "density_deviation_max_sphere_distance"),
            "density_deviation_max_wall_distance": r.get("density_deviation_max_wall_distance"),
            "n_spheres": int(str(derived.get("spheres (boundary particles)", "0")).split()[0]),
            "n_boundary_particles": derived.get("spheres (boundary particles)"),
        }
    return {
        "eta_r": summary["eta_r"], "eta_r_err": summary["eta_r_err"],
        "gdot_eff": summary["gdot_eff"], "gdot_nominal": summary["gdot_nominal"],
        "min_gap": summary["min_gap"], "samples_averaged": summary["samples_averaged"],
        "steps": summary["steps"], "wall_seconds": summary["wall_seconds"],
        "sigma_xz_by_component": summary.get("sigma_xz_by_component"),
        "warnings": summary.get("warnings"), "max_sweeps_used": summary.get("max_sweeps_used"),
        "n_spheres": summary["N"], "phi": summary["phi"],
    }


def compact_json(obj) -> str:
    """Indented JSON with lists of numbers on one line (histograms stay readable)."""
    text = json.dumps(obj, indent=1)
    return re.sub(r"\[\s*([-0-9.eE+,\s]*?)\s*\]",
                  lambda m: "[" + ", ".join(x.strip() for x in m.group(1).split(",")) + "]"
                  if m.group(1).strip() else "[]", text)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sphlub", required=True)
    ap.add_argument("--scene", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--mode", choices=["ld", "sph"], required=True)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--meta", required=True, help="JSON of the point's parameters")
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--checkpoint-every", type=int, default=5000)
    ap.add_argument("--root", default=str(HERE.parents[1]))
    a = ap.parse_args()
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    meta = json.loads(a.meta)

    cost_file = out / "cost.json"
    cost = json.loads(cost_file.read_text()) if cost_file.exists() else {"chunks": []}
    t0, c0 = time.time(), child_cpu_seconds()
    rc, cmd = run_sphlub(a, out)
    cost["chunks"].append({"rc": rc, "wall_seconds": time.time() - t0,
                           "core_seconds": child_cpu_seconds() - c0, "host": socket.gethostname(),
                           "threads": a.threads,
                           "date": datetime.datetime.now().isoformat(timespec="seconds")})
    cost_file.write_text(json.dumps(cost, indent=1) + "\n")
    if rc != 0:
        print(f"run_point: sphlub exited {rc} for {out} (see {out / 'run.log'}); the point stays "
              f"incomplete and resumes from its checkpoint on the next run", file=sys.stderr)
        return rc

    summary = json.loads((out / "summary.json").read_text())
    res = results_of(summary, a.mode)
    gap_file = out / "gap_samples.csv"
    gdot_in = float(meta["gdot_in_star"])
    gdot_in_max = float(meta["gdot_in_max_star"])
    s, ratio = gapstats.read_gap_samples(gap_file)  # ratio = gdot_loc / gdot_nominal
    # gdot_loc / gdot*_in,max: gdot_loc/gdot times gdot*_in/gdot*_in,max
    loc_over_max = [r * gdot_in / gdot_in_max for r in ratio]
    gaps = gapstats.summarise(s, loc_over_max, threshold=10.0)
    rng = random.Random(12345)
    idx = list(range(len(s)))
    if len(idx) > 2500:
        idx = sorted(rng.sample(idx, 2500))
    with open(out / "gaps.csv", "w") as g:
        g.write("# subsample of the lubricated pairs' gap samples after the transient; "
                "s in a, gdot_loc over gdot*_in,max (gdot_loc = (9/8)(|n.v|/s) sqrt(3a'/(2s)))\n")
        g.write("s,gdot_loc_over_gdot_in_max\n")
        for i in idx:
            g.write(f"{s[i]:.4e},{loc_over_max[i]:.4e}\n")

    core = sum(c["core_seconds"] for c in cost["chunks"])  # every chunk, failed ones too
    point = {
        "id": out.name, "mode": a.mode, "parameters": meta, "results": res,
        "strain": meta["strain"], "transient_strain": meta["transient_strain"],
        "gaps": gaps,
        "cost": {"core_seconds": core, "wall_seconds": sum(c["wall_seconds"] for c in
                                                              cost["chunks"]),
                 "chunks": len(cost["chunks"]), "threads": a.threads},
        "provenance": {"commit": git_commit(Path(a.root)),
                       "sphlub_version": summary.get("sphlub_version",
                                                     summary.get("describe", {}).get("version")),
                       "date": datetime.datetime.now().isoformat(timespec="seconds"),
                       "command": " ".join(cmd), "scene": a.scene, "overrides": a.set},
    }
    if not (math.isfinite(res["eta_r"]) and math.isfinite(res["eta_r_err"])):
        print(f"run_point: {out}: eta_r is not finite", file=sys.stderr)
        return 3
    for big in ("trajectory.h5", "trajectory.xdmf", "checkpoint.h5", "gap_samples.csv",
                "gap_shear_rates.svg"):
        (out / big).unlink(missing_ok=True)
    tmp = out / "point.json.tmp"
    tmp.write_text(compact_json(point) + "\n")
    tmp.replace(out / "point.json")
    print(f"{out.name}: eta_r = {res['eta_r']:.4f} +- {res['eta_r_err']:.4f}, "
          f"{core:.0f} core-s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
