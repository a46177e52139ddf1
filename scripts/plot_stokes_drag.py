#!/usr/bin/python3
"""Plot the Stokes drag convergence of a `sphlub validate stokes_drag --json F` result.

Usage:
    /usr/bin/python3 scripts/plot_stokes_drag.py RESULTS_JSON [--out PNG]

Reads the stokes_drag rows of RESULTS_JSON (any validate JSON holding them, e.g.
validation/results/sph_suspension_validation.json): for each a/L and a/dx the mean over placements
of K / K_Hasimoto ("K / K_Hasimoto, a/L = .., a/dx = .., mean of N placements") and its standard
error ("a/L = .., a/dx = ..: standard error of K / K_ref"). Writes one PNG (default
stokes_drag_convergence.png beside RESULTS_JSON) with two panels: K / K_ref against a/dx with the
5 % band of the acceptance test, and |K / K_ref - 1| against a/dx on log axes with first- and
second-order guides. Prints the path. Exits 1 with a message naming the file if it holds no such
rows or cannot be read.
"""
import argparse
import json
import os
import re
import sys

MEAN = re.compile(r"K / K_Hasimoto, a/L = ([0-9.]+), a/dx = (\d+), mean of (\d+) placements$")
SE = re.compile(r"a/L = ([0-9.]+), a/dx = (\d+): standard error of K / K_ref$")


def load(path):
    """{a/L: {a/dx: [ratio, se, placements]}} from the stokes_drag rows of `path`."""
    try:
        with open(path, encoding="utf-8") as f:
            doc = json.load(f)
    except (OSError, ValueError) as e:
        sys.exit(f"plot_stokes_drag: {path}: cannot read the validate JSON ({e})")
    data = {}
    for row in doc.get("cases", []):
        if row.get("name") != "stokes_drag":
            continue
        m = MEAN.match(row.get("metric", ""))
        if m:
            cell = data.setdefault(float(m.group(1)), {}).setdefault(int(m.group(2)), [0, 0, 0])
            cell[0] = row["value"] / row["reference"]
            cell[2] = int(m.group(3))
            continue
        m = SE.match(row.get("metric", ""))
        if m:
            cell = data.setdefault(float(m.group(1)), {}).setdefault(int(m.group(2)), [0, 0, 0])
            cell[1] = row["value"]
    data = {k: v for k, v in data.items() if any(c[2] for c in v.values())}
    if not data:
        sys.exit(f"plot_stokes_drag: {path}: no stokes_drag rows averaged over placements")
    return doc, data


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[1])
    ap.add_argument("results")
    ap.add_argument("--out", default=None)
    args = ap.parse_args()
    doc, data = load(args.results)
    out = args.out or os.path.join(os.path.dirname(os.path.abspath(args.results)),
                                   "stokes_drag_convergence.png")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.5))
    for a_over_L in sorted(data, reverse=True):
        res = sorted(r for r in data[a_over_L] if data[a_over_L][r][2])
        ratio = [data[a_over_L][r][0] for r in res]
        se = [data[a_over_L][r][1] for r in res]
        n = [data[a_over_L][r][2] for r in res]
        label = f"a/L = {a_over_L:g} ({', '.join(str(k) for k in n)} placements)"
        ax1.errorbar(res, ratio, yerr=se, marker="o", capsize=3, label=label)
        ax2.errorbar(res, [abs(x - 1.0) for x in ratio], yerr=se, marker="o", capsize=3,
                     label=f"a/L = {a_over_L:g}")
    ax1.axhline(1.0, color="k", lw=0.8)
    ax1.axhspan(0.95, 1.05, color="0.9", zorder=0, label="acceptance at a/dx = 4: 5 %")
    ax1.set_xticks([3, 4, 6])
    ax1.set_xlabel("a/dx (lattice spacings per sphere radius)")
    ax1.set_ylabel("K / K_Hasimoto (mean over placements)")
    ax1.legend(fontsize=8)
    lo, hi = 2.8, 6.5
    for order, style in ((1, "--"), (2, ":")):
        x = [lo, hi]
        y0 = 0.08
        ax2.plot(x, [y0 * (xx / lo) ** (-order) for xx in x], "k" + style, lw=0.8,
                 label=f"order {order}")
    ax2.set_xscale("log")
    ax2.set_yscale("log")
    ax2.set_xticks([3, 4, 6])
    ax2.set_xticklabels(["3", "4", "6"])
    ax2.set_xlabel("a/dx")
    ax2.set_ylabel("|K / K_Hasimoto - 1|")
    ax2.legend(fontsize=8)
    # the provenance of these rows: the part of the note about stokes_drag when it has one
    note = doc.get("note", "")
    if "stokes_drag rows:" in note:
        note = note[note.index("stokes_drag rows:"):]
    fig.suptitle("sphlub stokes_drag: fixed sphere in a periodic cube, body-force driven, "
                 "Re_a ~ 0.05; K_ref Hasimoto / Sangani-Acrivos", fontsize=10)
    if note:
        fig.text(0.01, 0.005, note[:170] + ("..." if len(note) > 170 else ""), fontsize=6)
    fig.tight_layout(rect=(0, 0.03, 1, 0.95))
    fig.savefig(out, dpi=120)
    print(out)


if __name__ == "__main__":
    main()
