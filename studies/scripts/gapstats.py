"""Gap statistics of a run's lubricated pairs (seed Fig. 2): reading and summarising.

gap_samples.csv (written by sphlub for both modes) holds one row per sampled lubricated pair
after the transient: s (surface gap, a), v_n, gdot_loc, gdot_loc_over_gdot with gdot the nominal
applied rate; gdot_loc = (9/8)(|n.v|/s) sqrt(3a'/(2s)) (physics.md 3.5).
"""
from __future__ import annotations

import math
from pathlib import Path

LOG_S_EDGES = [-6.0 + 0.1 * k for k in range(61)]          # log10 s/a in [-6, 0]
LOG_R_EDGES = [-4.0 + 0.1 * k for k in range(121)]         # log10 gdot_loc/gdot*_in,max, [-4, 8]


def read_gap_samples(path: Path) -> tuple[list[float], list[float]]:
    s, r = [], []
    if not path.exists():
        return s, r
    with open(path) as f:
        header = None
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            cols = line.strip().split(",")
            if header is None:
                header = cols
                i_s, i_r = header.index("s"), header.index("gdot_loc_over_gdot")
                continue
            s.append(float(cols[i_s]))
            r.append(float(cols[i_r]))
    return s, r


def quantile(sorted_x: list[float], q: float) -> float:
    if not sorted_x:
        return float("nan")
    k = min(len(sorted_x) - 1, max(0, int(round(q * (len(sorted_x) - 1)))))
    return sorted_x[k]


def histogram(values: list[float], edges: list[float]) -> list[int]:
    counts = [0] * (len(edges) - 1)
    lo, w = edges[0], edges[1] - edges[0]
    for v in values:
        k = int(math.floor((v - lo) / w))
        if 0 <= k < len(counts):
            counts[k] += 1
    return counts


def summarise(s: list[float], loc_over_max: list[float], threshold: float) -> dict:
    """threshold: gdot_c / gdot*_in,max for the 'above gdot_c' fraction (the seed's 10)."""
    n = len(s)
    if n == 0:
        return {"n_samples": 0}
    ss, rr = sorted(s), sorted(loc_over_max)
    pos = [(math.log10(a), math.log10(b)) for a, b in zip(s, loc_over_max) if a > 0 and b > 0]
    return {
        "n_samples": n,
        "threshold_gdot_c_over_gdot_in_max": threshold,
        "fraction_above_threshold": sum(1 for r in loc_over_max if r > threshold) / n,
        "min_gap": ss[0],
        "gap_quantiles": {q: quantile(ss, float(q)) for q in ("0.001", "0.01", "0.1", "0.5")},
        "fraction_gap_below": {f"{g:g}": sum(1 for x in s if x < g) / n
                               for g in (1e-4, 1e-3, 1e-2, 1e-1)},
        "gdot_loc_over_max_quantiles": {q: quantile(rr, float(q))
                                        for q in ("0.5", "0.9", "0.99", "0.999")},
        "max_gdot_loc_over_max": rr[-1],
        "hist_log10_gdot_loc_over_max": {"edges": LOG_R_EDGES,
                                         "counts": histogram([b for _, b in pos], LOG_R_EDGES)},
        "hist_log10_s": {"edges": LOG_S_EDGES, "counts": histogram([a for a, _ in pos],
                                                                   LOG_S_EDGES)},
    }
