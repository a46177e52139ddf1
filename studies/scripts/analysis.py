"""The studies' analysis: curves eta_r(gdot*_in) from a table and their power-law fits.

Fit (seed Fig. 4): eta_r = K (gdot*_in)^b by weighted least squares on ln eta_r = ln K + b ln
gdot*_in with sigma(ln eta_r) = err/eta_r (the points' block-average errors). The standard error
of b is the formal one from the weights, times sqrt(chi^2/dof) when that exceeds 1 (scatter
beyond the error bars widens it; it never narrows it).
"""
from __future__ import annotations

import math


def power_fit(x: list[float], y: list[float], yerr: list[float]) -> dict:
    pts = [(math.log(a), math.log(b), e / b) for a, b, e in zip(x, y, yerr)
           if a > 0 and b > 0 and e > 0]
    n = len(pts)
    if n < 2:
        return {"n": n, "b": float("nan"), "b_err": float("nan"), "K": float("nan"),
                "chi2_dof": float("nan")}
    w = [1.0 / s ** 2 for _, _, s in pts]
    S = sum(w)
    Sx = sum(wi * p[0] for wi, p in zip(w, pts))
    Sy = sum(wi * p[1] for wi, p in zip(w, pts))
    Sxx = sum(wi * p[0] ** 2 for wi, p in zip(w, pts))
    Sxy = sum(wi * p[0] * p[1] for wi, p in zip(w, pts))
    D = S * Sxx - Sx ** 2
    b = (S * Sxy - Sx * Sy) / D
    lnK = (Sxx * Sy - Sx * Sxy) / D
    b_err_formal = math.sqrt(S / D)
    chi2 = sum(wi * (p[1] - lnK - b * p[0]) ** 2 for wi, p in zip(w, pts))
    dof = n - 2
    chi2_dof = chi2 / dof if dof > 0 else float("nan")
    scale = math.sqrt(chi2_dof) if dof > 0 and chi2_dof > 1.0 else 1.0
    return {"n": n, "b": b, "b_err": b_err_formal * scale, "b_err_formal": b_err_formal,
            "K": math.exp(lnK), "chi2_dof": chi2_dof,
            "x_range": [math.exp(min(p[0] for p in pts)), math.exp(max(p[0] for p in pts))]}


def curve_key(r: dict) -> tuple:
    return (r["mode"], r["box"], r["phi"], r["tau_inv"], r["solvent"],
            r["gdot_c_over_gdot_in_max"], r["m"] if r["solvent"] != "newtonian" else 0.0,
            r["variant"])


def curve_label(key: tuple) -> str:
    mode, box, phi, tau, solvent, ratio, m, variant = key
    s = "Newtonian" if solvent == "newtonian" else f"$\\dot\\gamma_c^*/\\dot\\gamma^*_{{in,max}}$ = {ratio:g}, m = {m:g}"
    return s + (f" [{variant}]" if variant else "")


def curves(rows: list[dict]) -> dict:
    """Rows grouped into curves (same everything but the rate), each sorted by rate."""
    out: dict = {}
    for r in rows:
        out.setdefault(curve_key(r), []).append(r)
    for k in out:
        out[k].sort(key=lambda r: r["gdot_in_star"])
    return out


def fit_curve(rows: list[dict], lo: float = 0.0, hi: float = math.inf) -> dict:
    sel = [r for r in rows if lo <= r["gdot_in_star"] <= hi]
    return power_fit([r["gdot_in_star"] for r in sel], [r["eta_r"] for r in sel],
                     [r["eta_r_err"] for r in sel])


def ratio_with_error(a: float, ea: float, b: float, eb: float) -> tuple[float, float]:
    q = a / b
    return q, abs(q) * math.sqrt((ea / a) ** 2 + (eb / b) ** 2)
