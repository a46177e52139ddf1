#!/usr/bin/env python3
"""The seed paper's qualitative claims, each judged on the measured numbers (issue 15).

    claims.py --results studies/results --json claims.json --md claims.md

Reads the target tables (results/<target>.json) that exist; a claim whose table is missing is
reported as "not run". The criteria were fixed before the campaign ran (issue 15, acceptance):
(i)   the Newtonian curve thickens mildly: b_N > 0 by more than 2 standard errors;
(ii)  ratio 100 turns it into slight thinning over about one decade: the slope over the top
      decade (gdot*_in in [11.3, 113]) is negative by more than 2 standard errors;
(iii) lowering the ratio strengthens the thinning: b(1) < b(10) < b(100) < b_N, each step by
      more than 2 combined standard errors;
(iv)  at ratio 10, m >= 0.1 changes thickening into thinning: b < 0 (2 sigma) for every m >= 0.1,
      while b(m = 0) > 0;
(v)   |b| < 0.08 for phi < 0.35 (thinning solvent) and |b| grows with phi (b at the largest phi
      below b at the smallest by more than 2 combined standard errors, and no step up in b
      beyond 2 combined errors);
(vi)  tau^-1 = 1e-2 a shows the same trend: b_N > b_10 by 2 combined errors and b_10 < 0.
Fits: analysis.power_fit (weighted, error scaled by sqrt(chi^2/dof) when > 1).
"""
from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import analysis  # noqa: E402


def load(results: Path, target: str):
    f = results / f"{target}.json"
    return json.loads(f.read_text())["points"] if f.exists() else None


def fit_of(rows, lo=0.0, hi=math.inf, **match):
    sel = [r for r in rows if all(r.get(k) == v for k, v in match.items())]
    if not sel:
        return None
    return analysis.fit_curve(sel, lo, hi)


def valid(f):
    return f is not None and math.isfinite(f["b"]) and math.isfinite(f["b_err"])


def sep(a, b):
    """(a - b) in combined standard errors (NaN when either fit is missing)."""
    if not (valid(a) and valid(b)):
        return float("nan")
    return (a["b"] - b["b"]) / math.hypot(a["b_err"], b["b_err"])


def fb(f):
    return "n/a" if f is None or not math.isfinite(f["b"]) else f"{f['b']:+.4f} ± {f['b_err']:.4f}"


def md_table(header: list[str], rows: list[list[str]]) -> list[str]:
    """A Markdown table (a blank line, the header, the rows)."""
    return (["", "| " + " | ".join(header) + " |", "|" + "---|" * len(header)] +
            ["| " + " | ".join(r) + " |" for r in rows])


def claim(cid, text, status, measured, evidence=None):
    return {"id": cid, "claim": text, "status": status, "measured": measured,
            "evidence": evidence or {}}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--results", required=True)
    ap.add_argument("--json", required=True)
    ap.add_argument("--md", required=True)
    ap.add_argument("--progress", help="progress.json of partial_report.py: claims on targets "
                    "with points missing are marked incomplete")
    a = ap.parse_args()
    progress = json.loads(Path(a.progress).read_text()) if a.progress else {}
    res = Path(a.results)
    out = []
    newt = {"solvent": "newtonian"}

    t3 = load(res, "fig3_top")
    if t3:
        bN = fit_of(t3, **newt)
        rise = None
        nrows = sorted([r for r in t3 if r["solvent"] == "newtonian"],
                       key=lambda r: r["gdot_in_star"])
        if len(nrows) >= 2:
            rise = analysis.ratio_with_error(nrows[-1]["eta_r"], nrows[-1]["eta_r_err"],
                                             nrows[0]["eta_r"], nrows[0]["eta_r_err"])
        ok = valid(bN) and bN["b"] > 2 * bN["b_err"]
        out.append(claim("i", "the Newtonian curve thickens mildly",
                         "reproduced" if ok else "not reproduced",
                         f"b_N = {fb(bN)}" + (f"; eta_r(top)/eta_r(bottom) = {rise[0]:.4f} ± "
                                              f"{rise[1]:.4f}" if rise else ""),
                         {"fit": bN}))
        b100 = fit_of(t3, 11.3 * 0.999, math.inf, gdot_c_over_gdot_in_max=100.0)
        bN_top = fit_of(t3, 11.3 * 0.999, math.inf, **newt)
        ok = valid(b100) and b100["b"] < -2 * b100["b_err"]
        out.append(claim("ii", "ratio 100 turns the thickening into slight thinning over about "
                         "one decade", "reproduced" if ok else "not reproduced",
                         f"top-decade slope: ratio 100 {fb(b100)}, Newtonian {fb(bN_top)}",
                         {"ratio100_top_decade": b100, "newtonian_top_decade": bN_top}))
        fits = {r: fit_of(t3, gdot_c_over_gdot_in_max=r) for r in (100.0, 10.0, 1.0)}
        chain = [fits[1.0], fits[10.0], fits[100.0], bN]
        ok = all(valid(f) for f in chain) and all(
            sep(chain[k + 1], chain[k]) > 2 for k in range(3))
        out.append(claim("iii", "lowering gdot_c*/gdot*_in,max strengthens the thinning",
                         "reproduced" if ok else "not reproduced",
                         f"b(1) = {fb(fits[1.0])}, b(10) = {fb(fits[10.0])}, "
                         f"b(100) = {fb(fits[100.0])}, b_N = {fb(bN)}; steps in combined "
                         f"sigma: 10-1 {sep(fits[10.0], fits[1.0]):.1f}, 100-10 "
                         f"{sep(fits[100.0], fits[10.0]):.1f}, N-100 {sep(bN, fits[100.0]):.1f}",
                         {"fits": {str(k): v for k, v in fits.items()}}))
    else:
        for cid, text in (("i", "the Newtonian curve thickens mildly"),
                          ("ii", "ratio 100 turns it into slight thinning over one decade"),
                          ("iii", "lowering the ratio strengthens the thinning")):
            out.append(claim(cid, text, "not run", "fig3_top not aggregated yet"))

    t3b = load(res, "fig3_bottom")
    if t3b:
        fm = {}
        for m in sorted({r["m"] for r in t3b if r["solvent"] != "newtonian"}):
            fm[m] = fit_of(t3b, m=m, solvent="power_law_cutoff")
        f0 = fit_of(t3b, **newt)
        ok = valid(f0) and f0["b"] > 0 and all(
            valid(f) and f["b"] < -2 * f["b_err"] for m, f in fm.items() if m >= 0.1) and any(
            m >= 0.1 for m in fm)
        out.append(claim("iv", "at ratio 10, m >= 0.1 changes thickening into thinning",
                         "reproduced" if ok else "not reproduced",
                         "; ".join([f"m = 0: {fb(f0)}"] + [f"m = {m:g}: {fb(f)}"
                                                          for m, f in fm.items()]) +
                         " (top decade, gdot*_in >= 11.3: " + "; ".join(
                             f"m = {m:g}: {fb(fit_of(t3b, 11.3 * 0.999, math.inf, m=m, solvent='power_law_cutoff'))}"
                             for m in fm) + ")",
                         {"fits": {str(k): v for k, v in fm.items()}, "m0": f0}))
    else:
        out.append(claim("iv", "at ratio 10, m >= 0.1 changes thickening into thinning",
                         "not run", "fig3_bottom not aggregated yet"))

    t4 = load(res, "fig4")
    if t4:
        th = {phi: fit_of(t4, phi=phi, solvent="power_law_cutoff")
              for phi in sorted({r["phi"] for r in t4})}
        nw = {phi: fit_of(t4, phi=phi, **newt) for phi in sorted({r["phi"] for r in t4})}
        phis = sorted(p for p in th if valid(th[p]))
        low_ok = all(abs(th[p]["b"]) < 0.08 for p in phis if p < 0.35)
        grow = len(phis) >= 2 and sep(th[phis[0]], th[phis[-1]]) > 2 and all(
            sep(th[phis[k + 1]], th[phis[k]]) < 2 for k in range(len(phis) - 1))
        out.append(claim("v", "|b| < 0.08 for phi < 0.35 and |b| grows with phi",
                         "reproduced" if (low_ok and grow) else "not reproduced",
                         "; ".join(f"phi {p:g}: b = {fb(th[p])} (Newtonian {fb(nw[p])})"
                                   for p in phis),
                         {"thinning": {str(k): v for k, v in th.items()},
                          "newtonian": {str(k): v for k, v in nw.items()},
                          "low_phi_below_0.08": low_ok, "grows": grow}))
    else:
        out.append(claim("v", "|b| < 0.08 for phi < 0.35 and |b| grows with phi", "not run",
                         "fig4 not aggregated yet"))

    ts = load(res, "supp")
    if ts:
        fN, f10 = fit_of(ts, **newt), fit_of(ts, gdot_c_over_gdot_in_max=10.0)
        ok = valid(fN) and valid(f10) and sep(fN, f10) > 2 and f10["b"] < -2 * f10["b_err"]
        out.append(claim("vi", "tau^-1 = 1e-2 a shows the same trend",
                         "reproduced" if ok else "not reproduced",
                         f"b_N = {fb(fN)}, b(10) = {fb(f10)} ({sep(fN, f10):.1f} combined "
                         f"sigma apart); top decade: b_N = "
                         f"{fb(fit_of(ts, 11.3 * 0.999, math.inf, **newt))}, b(10) = "
                         f"{fb(fit_of(ts, 11.3 * 0.999, math.inf, gdot_c_over_gdot_in_max=10.0))}",
                         {"newtonian": fN, "ratio10": f10}))
    else:
        out.append(claim("vi", "tau^-1 = 1e-2 a shows the same trend", "not run",
                         "supp not aggregated yet"))

    # sensitivity: each variant against its base point
    sens = []
    tsen = load(res, "sensitivity")
    for mode in ("ld", "sph"):
        rows = [r for r in (tsen or []) if r["mode"] == mode]
        base = next((r for r in rows if not r["variant"]), None)
        for r in rows:
            if not r["variant"] or base is None:
                continue
            d = r["eta_r"] - base["eta_r"]
            e = math.hypot(r["eta_r_err"], base["eta_r_err"])
            sens.append({"mode": mode, "variant": r["variant"], "eta_r": r["eta_r"],
                         "eta_r_err": r["eta_r_err"], "base_eta_r": base["eta_r"],
                         "base_eta_r_err": base["eta_r_err"], "difference_sigma": d / e,
                         "gap_q01": r["gap_q01"], "base_gap_q01": base["gap_q01"],
                         "gap_min": r["gap_min"], "base_gap_min": base["gap_min"]})

    # the lubrication model (Decision 6): eta_r at the window's ends and the rise, per model
    model = []
    tmod = load(res, "model")
    for mode in ("ld", "sph"):
        for v in ("", "sqlog", "bm"):
            sel = sorted([r for r in (tmod or []) if r["mode"] == mode and r["variant"] == v],
                         key=lambda r: r["gdot_in_star"])
            if len(sel) >= 2:
                lo, hi = sel[0], sel[-1]
                model.append({"mode": mode, "model": v or "translational",
                              "rates": [lo["gdot_in_star"], hi["gdot_in_star"]],
                              "eta_r": [lo["eta_r"], hi["eta_r"]],
                              "eta_r_err": [lo["eta_r_err"], hi["eta_r_err"]],
                              # None where both errors are 0 (e.g. a run that carried no
                              # particle stress: eta_r = 1 exactly)
                              "rise_sigma": (hi["eta_r"] - lo["eta_r"]) / e if (e := math.hypot(
                                  lo["eta_r_err"], hi["eta_r_err"])) > 0 else None})

    # cost per target and mode, and the SPH-vs-LD difference on the same packings
    cost = []
    for t in ("fig2", "fig3_top", "fig3_bottom", "fig4", "supp", "seedbox", "sph",
              "sensitivity", "model"):
        rows = load(res, t)
        for mode in ("ld", "sph"):
            sel = [r for r in (rows or []) if r["mode"] == mode]
            if sel:
                cs = [r["core_seconds"] for r in sel]
                cost.append({"target": t, "mode": mode, "points": len(sel),
                             "core_seconds_mean": sum(cs) / len(cs),
                             "core_seconds_max": max(cs), "core_seconds_total": sum(cs),
                             "rel_err_mean": sum(r["rel_err"] for r in sel) / len(sel)})
    sph_vs_ld = []
    tsph = load(res, "sph")
    if tsph:
        by = {(r["solvent"], r["gdot_in_star"], r["mode"]): r for r in tsph}
        for (sv, g, mode), r in sorted(by.items()):
            if mode == "sph" and (sv, g, "ld") in by:
                l = by[(sv, g, "ld")]
                q, e = analysis.ratio_with_error(r["eta_r"], r["eta_r_err"], l["eta_r"],
                                                 l["eta_r_err"])
                sph_vs_ld.append({"solvent": sv, "gdot_in_star": g, "eta_r_sph": r["eta_r"],
                                  "eta_r_sph_err": r["eta_r_err"], "eta_r_ld": l["eta_r"],
                                  "eta_r_ld_err": l["eta_r_err"], "ratio": q, "ratio_err": e})

    # finite size: the seed's box (seedbox, L = 32 a) against the same curves at L = 16 a
    # (fig3_top), point by point and by their slopes over the whole window and the top decade
    finite = []
    tseed = load(res, "seedbox")
    if tseed and t3:
        for key in sorted({(r["solvent"], r["gdot_c_over_gdot_in_max"], r["m"]) for r in tseed},
                          key=str):
            match = dict(zip(("solvent", "gdot_c_over_gdot_in_max", "m"), key))
            big = {r["gdot_in_star"]: r for r in tseed if all(r[k] == v for k, v in match.items())}
            small = {r["gdot_in_star"]: r for r in t3 if all(r[k] == v for k, v in match.items())}
            rates = sorted(set(big) & set(small))
            if not rates:
                continue
            diffs = [(big[g]["eta_r"] - small[g]["eta_r"]) /
                     math.hypot(big[g]["eta_r_err"], small[g]["eta_r_err"]) for g in rates]
            ratios = [big[g]["eta_r"] / small[g]["eta_r"] for g in rates]
            fits = {}
            for name, lo in (("window", 0.0), ("top_decade", 11.3 * 0.999)):
                fits[name] = {str(L): analysis.fit_curve([r for r in rows_ if r["gdot_in_star"] >= lo])
                              for L, rows_ in ((32, list(big.values())), (16, list(small.values())))}
            finite.append({"solvent": key[0], "ratio": key[1], "m": key[2], "rates": rates,
                           "eta_r_32": [big[g]["eta_r"] for g in rates],
                           "eta_r_32_err": [big[g]["eta_r_err"] for g in rates],
                           "eta_r_16": [small[g]["eta_r"] for g in rates],
                           "eta_r_16_err": [small[g]["eta_r_err"] for g in rates],
                           "difference_sigma": diffs, "ratio_32_over_16": ratios,
                           "slip_32": [big[g]["gdot_eff_over_nominal"] for g in rates],
                           "slip_16": [small[g]["gdot_eff_over_nominal"] for g in rates],
                           "fits": fits,
                           "b_difference_sigma": {n: sep(f["32"], f["16"]) for n, f in fits.items()}})

    needs = {"i": ["fig3_top"], "ii": ["fig3_top"], "iii": ["fig3_top"], "iv": ["fig3_bottom"],
             "v": ["fig4"], "vi": ["supp"]}
    for c in out:
        missing = [(t, progress[t]) for t in needs[c["id"]] if t in progress and
                   progress[t]["done"] < progress[t]["needed"]]
        if missing and c["status"] != "not run":
            c["status"] = "incomplete (" + ", ".join(f"{t}: {p['done']} of {p['needed']} points"
                                                     for t, p in missing) + f"; so far {c['status']})"
    doc = {"claims": out, "sensitivity": sens, "model": model, "cost": cost, "sph_vs_ld": sph_vs_ld,
           "finite_size": finite,
           "criteria": __doc__}
    Path(a.json).write_text(json.dumps(doc, indent=1) + "\n")
    md = md_table(["claim", "status", "measured"],
                  [[f"({c['id']}) {c['claim']}", c["status"], c["measured"]] for c in out])
    pm = lambda v, e: f"{v:.4f} ± {e:.4f}"  # noqa: E731
    if sens:
        md += md_table(["mode", "variant", "eta_r", "base", "difference / sigma",
                        "1 % gap quantile (base)", "smallest gap (base)"],
                       [[x["mode"], x["variant"], pm(x["eta_r"], x["eta_r_err"]),
                         pm(x["base_eta_r"], x["base_eta_r_err"]), f"{x['difference_sigma']:+.2f}",
                         f"{x['gap_q01']:.2e} ({x['base_gap_q01']:.2e})",
                         f"{x['gap_min']:.2e} ({x['base_gap_min']:.2e})"] for x in sens])
    if model:
        md += md_table(["mode", "lubrication model", "eta_r at the lowest rate", "at the highest",
                        "rise / sigma"],
                       [[x["mode"], x["model"],
                         f"{pm(x['eta_r'][0], x['eta_r_err'][0])} (gdot* {x['rates'][0]:g})",
                         f"{pm(x['eta_r'][1], x['eta_r_err'][1])} (gdot* {x['rates'][1]:g})",
                         "n/a" if x["rise_sigma"] is None else f"{x['rise_sigma']:+.1f}"]
                        for x in model])
    if cost:
        md += md_table(["target", "mode", "points", "core-s per point (mean / max)",
                        "total core-s", "mean relative error of eta_r"],
                       [[x["target"], x["mode"], str(x["points"]),
                         f"{x['core_seconds_mean']:.0f} / {x['core_seconds_max']:.0f}",
                         f"{x['core_seconds_total']:.0f}", f"{100 * x['rel_err_mean']:.2f} %"]
                        for x in cost])
    if sph_vs_ld:
        md += md_table(["solvent", "gdot*_in", "eta_r SPH", "eta_r LD", "SPH / LD"],
                       [[x["solvent"], f"{x['gdot_in_star']:g}",
                         pm(x["eta_r_sph"], x["eta_r_sph_err"]), pm(x["eta_r_ld"], x["eta_r_ld_err"]),
                         pm(x["ratio"], x["ratio_err"])] for x in sph_vs_ld])
    for x in finite:
        label = "Newtonian" if x["ratio"] is None else f"ratio {x['ratio']:g}, m = {x['m']:g}"
        md += ["", f"Finite size, {label}: L = 32 a (seedbox) against L = 16 a (fig3_top); "
               f"b over the window: L = 32 {fb(x['fits']['window']['32'])}, L = 16 "
               f"{fb(x['fits']['window']['16'])} ({x['b_difference_sigma']['window']:+.1f} sigma); "
               f"over the top decade: L = 32 {fb(x['fits']['top_decade']['32'])}, L = 16 "
               f"{fb(x['fits']['top_decade']['16'])} "
               f"({x['b_difference_sigma']['top_decade']:+.1f} sigma)"]
        md += md_table(["gdot*_in", "eta_r L = 32 a", "eta_r L = 16 a", "32 / 16",
                        "difference / sigma", "gdot_eff / gdot (32, 16)"],
                       [[f"{g:g}", pm(x["eta_r_32"][k], x["eta_r_32_err"][k]),
                         pm(x["eta_r_16"][k], x["eta_r_16_err"][k]),
                         f"{x['ratio_32_over_16'][k]:.4f}", f"{x['difference_sigma'][k]:+.1f}",
                         f"{x['slip_32'][k]:.3f}, {x['slip_16'][k]:.3f}"]
                        for k, g in enumerate(x["rates"])])
    Path(a.md).write_text("\n".join(md) + "\n")
    print(f"claims: {sum(c['status'] == 'reproduced' for c in out)} of {len(out)} reproduced, "
          f"{sum(c['status'] == 'not run' for c in out)} not run -> {a.md}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
