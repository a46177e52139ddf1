#!/usr/bin/env python3
"""Collects the points of one target into a table: TARGET.json (a list of points) and TARGET.csv.

    aggregate.py --target fig3_top --json OUT.json --csv OUT.csv RUNS/*/point.json

Each row: the point's id, mode, parameters (box, phi, N, gdot*_in, solvent, gdot_c*/gdot*_in,max,
m, tau^-1, seed, variant), eta_r with its block-average error, gdot_eff (and over the nominal
rate), strain and transient, gap statistics (fraction above gdot_c = 10 gdot*_in,max, smallest
gap), the cost in core-seconds and the commit. Units: a, eta0, F0; gdot* = 6 pi eta0 a^2 gdot/F0.
"""
from __future__ import annotations

import argparse
import csv
import json
import sys
from pathlib import Path

COLUMNS = ["id", "mode", "box", "phi", "n_spheres", "gdot_in_star", "solvent",
           "gdot_c_over_gdot_in_max", "m", "tau_inv", "seed", "variant", "eta_r", "eta_r_err",
           "rel_err", "gdot_eff_star", "gdot_eff_over_nominal", "strain", "transient_strain",
           "frac_gdot_loc_above_gdot_c", "gap_min", "gap_q01", "min_gap_run", "core_seconds",
           "commit"]


def row(point: dict) -> dict:
    p, r, g = point["parameters"], point["results"], point.get("gaps", {})
    gdot_in = float(p["gdot_in_star"])
    ratio_eff = r["gdot_eff"] / r["gdot_nominal"] if r["gdot_nominal"] else float("nan")
    return {
        "id": point["id"], "mode": point["mode"], "box": p["box"], "phi": p["phi"],
        "n_spheres": r.get("n_spheres"), "gdot_in_star": gdot_in, "solvent": p["solvent"],
        "gdot_c_over_gdot_in_max": p["gdot_c_over_gdot_in_max"], "m": p["m"],
        "tau_inv": p["tau_inv"], "seed": p["seed"], "variant": p["variant"],
        "eta_r": r["eta_r"], "eta_r_err": r["eta_r_err"],
        "rel_err": r["eta_r_err"] / r["eta_r"] if r["eta_r"] else float("nan"),
        "gdot_eff_star": gdot_in * ratio_eff, "gdot_eff_over_nominal": ratio_eff,
        "strain": point["strain"], "transient_strain": point["transient_strain"],
        "frac_gdot_loc_above_gdot_c": g.get("fraction_above_threshold"),
        "gap_min": g.get("min_gap"), "gap_q01": (g.get("gap_quantiles") or {}).get("0.01"),
        "min_gap_run": r.get("min_gap"), "core_seconds": point["cost"]["core_seconds"],
        "commit": point["provenance"]["commit"],
    }


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--target", required=True)
    ap.add_argument("--json", required=True)
    ap.add_argument("--csv", required=True)
    ap.add_argument("points", nargs="*")
    a = ap.parse_args()
    rows = []
    for f in a.points:
        try:
            rows.append(row(json.loads(Path(f).read_text())))
        except (OSError, ValueError, KeyError) as e:
            print(f"aggregate: {f}: cannot read the point ({e})", file=sys.stderr)
            return 2
    rows.sort(key=lambda x: (x["mode"], x["box"], x["phi"], x["tau_inv"], x["solvent"],
                             x["gdot_c_over_gdot_in_max"] or 0.0, x["m"], x["variant"],
                             x["gdot_in_star"]))
    out = {"target": a.target,
           "units": "lengths in a, eta_r in eta0, gdot* = 6 pi eta0 a^2 gdot / F0 (the seed's "
                    "numbers read as they stand, physics.md Decision 2), cost in core-seconds",
           "eta_r_definition": "wall shear stress / (eta0 gdot_eff), gdot_eff from the bulk "
                               "velocity profile; error = block average",
           "points": rows}
    Path(a.json).parent.mkdir(parents=True, exist_ok=True)
    Path(a.json).write_text(json.dumps(out, indent=1) + "\n")
    with open(a.csv, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS)
        w.writeheader()
        for r in rows:
            w.writerow(r)
    print(f"aggregate: {a.target}: {len(rows)} points -> {a.json}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
