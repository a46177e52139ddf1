#!/usr/bin/python3
"""Plot the outputs of one `sphlub run` folder as PNG figures.

Usage:
    /usr/bin/python3 scripts/plot_run.py RUN_DIR [--out DIR]

Inputs (read from RUN_DIR):
    summary.json           required: schema 2 (README "summary.json": mode, particles, rheology
                           with eta_r, eta_r_err, gdot_eff, gdot_nominal, gdot_star, phi, and
                           describe with the resolved scene); the earlier layouts (lubrication
                           dynamics flat, SPH {describe, results}) are still read.
    timeseries.csv         required: a `# ... scene NAME; ...` comment, then the header
                           step,strain,time,gdot_eff,sigma_particles,eta_r_inst,sigma_<effect>...,
                           min_gap,sweeps,substeps,kinetic
    velocity_profile.csv   optional (runs with walls): `#` comments, one of them
                           `# fit: vx = A + B z over the bulk, A = <float>, B = <float>`,
                           then columns z,vx_mean,count,in_bulk,vx_fit
    gap_samples.csv        optional: a `#` comment, then s,v_n,gdot_loc,gdot_loc_over_gdot

Outputs (written to DIR, default RUN_DIR; each path is printed):
    timeseries.png         wall shear stress (total and per effect), instantaneous eta_r with the
                           run mean +- error after the transient, smallest surface gap, implicit
                           sweeps and repulsion sub-steps per step, all against strain
    velocity_profile.png   mean vx(z) with the bulk linear fit and the nominal wall velocities
    gap_shear_rates.png    distribution of log10(gdot_loc/gdot) and gdot_loc/gdot against the
                           surface gap s (cf. Fig. 2 of Vazquez-Quesada, Tanner & Ellero,
                           PRL 116, 2016)
An SPH suspension folder (summary.json mode "sph_suspension"; timeseries.csv with
step,time,...,sigma_bottom,sigma_top,...,strain,sigma_effects_bottom,sigma_effects_top,gdot_eff,
eta_r,min_gap) gives timeseries.png (wall stress of the fluid and the effects, eta_r with the
run mean +- error, gdot_eff over nominal, smallest gap, density deviation), profiles.png (the
last layer-averaged vx(z) of profiles.csv) and gap_shear_rates.png as above.
An optional input that is missing or empty is skipped with a message.

Units are sphlub's reduced units: length a, viscosity eta0, force F0, time eta0 a^2/F0.

Exit status: 0 on success; 2 when RUN_DIR does not exist, lacks timeseries.csv or summary.json,
or an input file is malformed (the message names the file). All inputs are read and checked
before any figure is written.

Only numpy, matplotlib (Agg backend) and the standard library are used.
"""

import argparse
import json
import math
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (the backend must be chosen first)
import numpy as np  # noqa: E402

PROG = "plot_run"

# Reduced-unit strings used in axis labels (matplotlib mathtext).
U_STRESS = r"$F_0/a^2$"
U_RATE = r"$F_0/(\eta_0 a^2)$"
U_VELOCITY = r"$a\,F_0/(\eta_0 a^2)$"

TIMESERIES_COLUMNS = ("strain", "sigma_particles", "eta_r_inst", "min_gap", "sweeps", "substeps")
PROFILE_COLUMNS = ("z", "vx_mean", "count", "in_bulk", "vx_fit")
GAP_COLUMNS = ("s", "gdot_loc_over_gdot")
SPH_COLUMNS = ("strain", "sigma_bottom", "sigma_top", "sigma_effects_bottom", "sigma_effects_top",
               "gdot_eff", "eta_r", "min_gap", "density_dev")
SPH_PROFILE_COLUMNS = ("time", "z", "value", "count")


class InputError(Exception):
    """A missing or malformed input; the message names the file."""


# --------------------------------------------------------------------------------------------
# Reading the inputs
# --------------------------------------------------------------------------------------------

class Table:
    """A CSV file: its `#` comment lines, its column names and its rows as a float array."""

    def __init__(self, path, comments, columns, data):
        self.path = path
        self.comments = comments
        self.columns = columns
        self.data = data

    def __len__(self):
        return self.data.shape[0]

    def has(self, name):
        return name in self.columns

    def col(self, name):
        return self.data[:, self.columns.index(name)]


def read_table(path, required):
    """Read a sphlub CSV: `#` comments anywhere, then a header line and numeric rows."""
    comments, columns, rows = [], None, []
    try:
        with open(path, encoding="utf-8") as f:
            for lineno, line in enumerate(f, start=1):
                line = line.strip()
                if not line:
                    continue
                if line.startswith("#"):
                    comments.append(line)
                    continue
                fields = [x.strip() for x in line.split(",")]
                if columns is None:
                    columns = fields
                    continue
                if len(fields) != len(columns):
                    raise InputError(f"{path}: line {lineno}: {len(fields)} fields, "
                                     f"the header has {len(columns)}")
                try:
                    rows.append([float(x) for x in fields])
                except ValueError:
                    raise InputError(f"{path}: line {lineno}: non-numeric field in {line!r}")
    except OSError as e:
        raise InputError(f"{path}: cannot read: {e.strerror}")
    except UnicodeDecodeError:
        raise InputError(f"{path}: not a text file")
    if columns is None:
        raise InputError(f"{path}: no header line")
    missing = [c for c in required if c not in columns]
    if missing:
        raise InputError(f"{path}: header lacks column(s) {', '.join(missing)} "
                         f"(has {','.join(columns)})")
    data = np.array(rows, dtype=float).reshape(len(rows), len(columns))
    return Table(path, comments, columns, data)


def read_summary(path):
    try:
        with open(path, encoding="utf-8") as f:
            summary = json.load(f)
    except OSError as e:
        raise InputError(f"{path}: cannot read: {e.strerror}")
    except (json.JSONDecodeError, UnicodeDecodeError) as e:
        raise InputError(f"{path}: not valid JSON: {e}")
    if not isinstance(summary, dict):
        raise InputError(f"{path}: expected a JSON object at the top level")
    return summary


def number(summary, key):
    """A finite number from summary.json, or None when absent or not a number."""
    value = summary.get(key)
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return None
    return float(value) if math.isfinite(value) else None


class Scene:
    """The few scene facts the plots need, from summary.json's `scene` entry.

    sphlub writes `scene` as an object (name, per-section resolved values, `scene_toml`); a bare
    TOML string is accepted as well. Resolved values in `sections` include defaults, so they are
    preferred; otherwise the TOML text is searched with regular expressions.
    """

    def __init__(self, entry):
        self.name = None
        self.sections = {}
        self.text = ""
        if isinstance(entry, str):
            self.text = entry
        elif isinstance(entry, dict):
            self.name = entry.get("scene") if isinstance(entry.get("scene"), str) else None
            if isinstance(entry.get("sections"), dict):
                self.sections = entry["sections"]
            if isinstance(entry.get("scene_toml"), str):
                self.text = entry["scene_toml"]

    def _resolved(self, section, key):
        item = self.sections.get(section, {})
        item = item.get(key) if isinstance(item, dict) else None
        if isinstance(item, dict) and isinstance(item.get("value"), str):
            return item["value"]
        return None

    def _toml(self, key):
        m = re.search(rf"^\s*{key}\s*=\s*(.+?)\s*(?:#.*)?$", self.text, re.MULTILINE)
        return m.group(1) if m else None

    def transient_strain(self):
        raw = self._resolved("run", "transient_strain") or self._toml("transient_strain")
        try:
            return float(raw) if raw is not None else 0.0
        except ValueError:
            return 0.0

    def box_length_z(self):
        raw = self._resolved("box", "length") or self._toml("length")
        if raw is None:
            return None
        m = re.fullmatch(r"\[\s*([^,\]]+),\s*([^,\]]+),\s*([^,\]]+?)\s*\]", raw.strip())
        try:
            return float(m.group(3)) if m else None
        except ValueError:
            return None


def scene_name_from_comments(comments):
    for line in comments:
        m = re.search(r"\bscene\s+([^;\s]+)", line)
        if m:
            return m.group(1)
    return None


class Run:
    """Everything read from one run folder."""

    def __init__(self, run_dir):
        if not os.path.isdir(run_dir):
            raise InputError(f"{run_dir}: no such run folder")
        self.dir = run_dir
        for name in ("summary.json", "timeseries.csv"):
            if not os.path.isfile(os.path.join(run_dir, name)):
                raise InputError(f"{os.path.join(run_dir, name)}: missing (not a sphlub run folder?)")
        self.summary = read_summary(os.path.join(run_dir, "summary.json"))
        self.sph = False
        if str(self.summary.get("schema", "")).startswith("sphlub-summary/"):
            self._flatten_schema()
        # summary.json of sphlub before schema 2: SPH = {describe, results}, LD flat
        elif isinstance(self.summary.get("describe"), dict) and isinstance(
                self.summary.get("results"), dict):
            self.sph = True
            d = self.summary["describe"]
            flat = dict(self.summary["results"])
            derived = d.get("derived", {}) if isinstance(d.get("derived"), dict) else {}
            try:
                flat["phi"] = float(derived.get("phi (volume fraction)"))
            except (TypeError, ValueError):
                pass
            spheres = str(derived.get("spheres (boundary particles)", "?")).split(" ")[0]
            flat["N"] = spheres
            flat["sphlub_version"] = "(SPH suspension)"
            self.scene = Scene({"scene": d.get("scene"), "sections": d.get("sections"),
                                "scene_toml": d.get("scene_toml")})
            try:
                flat["gdot_star"] = float(self.scene._resolved("walls", "gdot_star"))
            except (TypeError, ValueError):
                pass
            self.summary = flat
        else:
            self.scene = Scene(self.summary.get("scene"))
        self.timeseries = read_table(os.path.join(run_dir, "timeseries.csv"),
                                     SPH_COLUMNS if self.sph else TIMESERIES_COLUMNS)
        if len(self.timeseries) == 0:
            raise InputError(f"{self.timeseries.path}: no data rows")
        self.profile = self._optional("profiles.csv" if self.sph else "velocity_profile.csv",
                                      SPH_PROFILE_COLUMNS if self.sph else PROFILE_COLUMNS)
        self.gaps = self._optional("gap_samples.csv", GAP_COLUMNS)
        self.scene_name = (scene_name_from_comments(self.timeseries.comments)
                           or self.scene.name or "?")

    def _flatten_schema(self):
        """summary.json schema 2 (one layout for every mode) into the flat keys the plots use."""
        s = self.summary
        mode = s.get("mode")
        self.sph = mode in ("sph_fluid", "sph_suspension")
        rheo = s.get("rheology") if isinstance(s.get("rheology"), dict) else {}
        parts = s.get("particles") if isinstance(s.get("particles"), dict) else {}
        flat = dict(rheo)
        flat["gdot"] = rheo.get("gdot_nominal")
        flat["N"] = parts.get("spheres", "?")
        flat["sphlub_version"] = s.get("sphlub_version", "?")
        d = s.get("describe") if isinstance(s.get("describe"), dict) else {}
        self.scene = Scene({"scene": (s.get("scene") or {}).get("name"),
                            "sections": d.get("sections"), "scene_toml": d.get("scene_toml")})
        self.summary = flat

    def _optional(self, name, required):
        path = os.path.join(self.dir, name)
        return read_table(path, required) if os.path.isfile(path) else None

    def provenance(self):
        """One line naming what produced the data, for figure titles."""
        s = self.summary
        phi, gdot_star = number(s, "phi"), number(s, "gdot_star")
        n = s.get("N", "?")
        version = s.get("sphlub_version", "?")
        phi_txt = f"{phi:.4f}" if phi is not None else "?"
        gdot_txt = f"{gdot_star:g}" if gdot_star is not None else "?"
        return (f"sphlub {version}, scene {self.scene_name}: "
                rf"$\phi$ = {phi_txt}, N = {n}, $\dot\gamma^*$ = {gdot_txt}")


# --------------------------------------------------------------------------------------------
# Figures
# --------------------------------------------------------------------------------------------

def save(fig, out_dir, name):
    path = os.path.join(out_dir, name)
    fig.savefig(path, dpi=130)
    plt.close(fig)
    print(path)


def plot_timeseries(run, out_dir):
    ts = run.timeseries
    strain = ts.col("strain")
    fig, axes = plt.subplots(4, 1, sharex=True, figsize=(8, 11),
                             gridspec_kw={"height_ratios": [1.2, 1.2, 1, 0.8]})
    ax_s, ax_eta, ax_gap, ax_it = axes

    # (a) wall shear stress: particle total and each effect's share
    components = [c for c in ts.columns if c.startswith("sigma_") and c != "sigma_particles"]
    for i, c in enumerate(components):
        ax_s.plot(strain, ts.col(c), lw=2.2 if i == 0 else 1.4, color=f"C{i}",
                  label=c[len("sigma_"):])
    # the total is drawn last, dashed, so that an effect carrying all of it stays visible
    ax_s.plot(strain, ts.col("sigma_particles"), color="k", ls="--", lw=1.2,
              label="particles (total)")
    ax_s.set_ylabel(rf"wall shear stress $\sigma_{{xz}}$ [{U_STRESS}]")
    ax_s.legend(fontsize=8, loc="best")
    ax_s.set_title("(a)", loc="left", fontsize=9)

    # (b) instantaneous relative viscosity with the run mean after the transient
    ax_eta.plot(strain, ts.col("eta_r_inst"), color="C0", lw=1.2, label=r"instantaneous $\eta_r$")
    eta, err = number(run.summary, "eta_r"), number(run.summary, "eta_r_err")
    transient = run.scene.transient_strain()
    if eta is not None:
        x0, x1 = transient, float(np.nanmax(strain))
        err = err or 0.0
        ax_eta.fill_between([x0, x1], eta - err, eta + err, color="C1", alpha=0.3, lw=0)
        ax_eta.plot([x0, x1], [eta, eta], color="C1", lw=1.5,
                    label=rf"mean $\eta_r$ = {eta:.4g} $\pm$ {err:.2g}")
    if transient > 0:
        ax_eta.axvline(transient, color="0.5", ls=":", lw=1, label=f"transient ends ({transient:g})")
    ax_eta.set_ylabel(r"$\eta_r = 1 + \sigma_{xz}/(\eta_0\dot\gamma_{\rm eff})$ [1]")
    ax_eta.legend(fontsize=8, loc="best")
    ax_eta.set_title("(b)", loc="left", fontsize=9)

    # (c) smallest surface gap
    gap = ts.col("min_gap")
    positive = np.isfinite(gap) & (gap > 0)
    ax_gap.plot(strain[positive], gap[positive], color="C2", lw=1.2)
    ax_gap.set_yscale("log")
    ax_gap.set_ylabel("smallest surface gap [a]")
    ax_gap.set_title("(c)", loc="left", fontsize=9)

    # (d) implicit sweeps and repulsion sub-steps per step
    sweeps, substeps = ts.col("sweeps"), ts.col("substeps")
    ax_it.plot(strain, sweeps, color="C3", lw=1.2, label="implicit sweeps")
    ax_it.plot(strain, substeps, color="C4", lw=1.2, label="repulsion sub-steps")
    both = np.concatenate([sweeps, substeps])
    both = both[np.isfinite(both) & (both > 0)]
    if both.size and both.max() / both.min() > 50:
        ax_it.set_yscale("log")
    else:
        ax_it.set_ylim(bottom=0)
    ax_it.set_ylabel("per step (mean over\nthe output interval)")
    ax_it.legend(fontsize=8, loc="best")
    ax_it.set_title("(d)", loc="left", fontsize=9)
    ax_it.set_xlabel(r"strain $\dot\gamma t$ [1]")

    for ax in axes:
        ax.grid(alpha=0.3)
    fig.suptitle(f"time series\n{run.provenance()}", fontsize=10)
    fig.tight_layout()
    save(fig, out_dir, "timeseries.png")


def fit_from_comments(comments):
    """(A, B) of the `# fit: vx = A + B z ...` comment, or None."""
    for line in comments:
        m = re.search(r"A\s*=\s*([-+0-9.eEinfa]+)\s*,\s*B\s*=\s*([-+0-9.eEinfa]+)", line)
        if line.lstrip("# ").startswith("fit") and m:
            try:
                return float(m.group(1)), float(m.group(2))
            except ValueError:
                return None
    return None


def plot_velocity_profile(run, out_dir):
    prof = run.profile
    if prof is None:
        print(f"{PROG}: {os.path.join(run.dir, 'velocity_profile.csv')} not found "
              "(runs without walls write none); velocity_profile.png skipped")
        return
    if len(prof) == 0:
        print(f"{PROG}: {prof.path} has no rows; velocity_profile.png skipped")
        return
    z, vx, bulk = prof.col("z"), prof.col("vx_mean"), prof.col("in_bulk") > 0.5
    fig, ax = plt.subplots(figsize=(7, 5))
    ax.plot(z[bulk], vx[bulk], "o", color="C0", ms=5, label="mean $v_x$ (bulk)")
    ax.plot(z[~bulk], vx[~bulk], "o", mfc="none", mec="C0", ms=5, label="mean $v_x$ (near walls)")

    fit = fit_from_comments(prof.comments)
    if bulk.any():
        zb = np.array([z[bulk].min(), z[bulk].max()])
        if fit is not None:
            a, b = fit
            ax.plot(zb, a + b * zb, "-", color="C1", lw=1.8,
                    label=rf"bulk fit $v_x$ = {a:.3g} + {b:.4g} z")
        else:
            order = np.argsort(z[bulk])
            ax.plot(z[bulk][order], prof.col("vx_fit")[bulk][order], "-", color="C1", lw=1.8,
                    label="bulk fit (vx_fit column)")

    gdot_nominal, lz = number(run.summary, "gdot_nominal"), run.scene.box_length_z()
    if gdot_nominal is not None and lz is not None:
        vw = gdot_nominal * lz / 2
        ax.plot([0, lz], [-vw, vw], "--", color="0.5", lw=1,
                label=rf"nominal affine profile, $V_w$ = {vw:.4g}")
        ax.plot([0, lz], [-vw, vw], "s", color="k", ms=7, label="wall velocities $\\mp V_w$")
        ax.set_xlim(-0.03 * lz, 1.03 * lz)

    ax.set_xlabel("z [a]")
    ax.set_ylabel(rf"$v_x$ [{U_VELOCITY}]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper left")
    gdot_eff = number(run.summary, "gdot_eff")
    rates = (rf"$\dot\gamma_{{\rm eff}}$ = {gdot_eff:.4g}" if gdot_eff is not None
             else r"$\dot\gamma_{\rm eff}$ = ?")
    if gdot_nominal is not None:
        rates += rf", nominal $\dot\gamma$ = {gdot_nominal:.4g}"
    ax.set_title(f"velocity profile ({rates} [{U_RATE}])\n{run.provenance()}", fontsize=10)
    fig.tight_layout()
    save(fig, out_dir, "velocity_profile.png")


def binned_median(x, y, edges):
    """Median of y in each log-spaced bin of x with at least 10 samples."""
    centres, medians = [], []
    idx = np.digitize(x, edges)
    for i in range(1, len(edges)):
        sel = idx == i
        if sel.sum() >= 10:
            centres.append(math.sqrt(edges[i - 1] * edges[i]))
            medians.append(np.median(y[sel]))
    return np.array(centres), np.array(medians)


def plot_gap_shear_rates(run, out_dir):
    gaps = run.gaps
    if gaps is None:
        print(f"{PROG}: {os.path.join(run.dir, 'gap_samples.csv')} not found; "
              "gap_shear_rates.png skipped")
        return
    s, ratio = gaps.col("s"), gaps.col("gdot_loc_over_gdot")
    ok = np.isfinite(ratio) & (ratio > 0)
    if not ok.any():
        print(f"{PROG}: {gaps.path} has no rows with a positive gdot_loc/gdot; "
              "gap_shear_rates.png skipped")
        return
    log_ratio = np.log10(ratio[ok])
    ok_s = ok & np.isfinite(s) & (s > 0)

    fig, (ax_h, ax_s) = plt.subplots(1, 2, figsize=(11, 4.8))
    ax_h.hist(log_ratio, bins=60, density=True, color="C0", alpha=0.8)
    ax_h.axvline(0, color="k", ls="--", lw=1, label=r"$\dot\gamma_{\rm loc} = \dot\gamma$")
    ax_h.set_xlabel(r"$\log_{10}(\dot\gamma_{\rm loc}/\dot\gamma)$")
    ax_h.set_ylabel("probability density")
    ax_h.legend(fontsize=8)
    ax_h.set_title(f"{ok.sum()} pair samples (of {len(gaps)})", fontsize=9)

    if ok_s.any():
        ax_s.scatter(s[ok_s], ratio[ok_s], s=3, alpha=0.25, color="C0", lw=0, rasterized=True,
                     label="pair samples")
        edges = np.logspace(np.log10(s[ok_s].min()), np.log10(s[ok_s].max()), 25)
        xc, med = binned_median(s[ok_s], ratio[ok_s], edges)
        if xc.size:
            ax_s.plot(xc, med, "-o", color="C1", ms=3, lw=1.5, label="median per gap bin")
        ax_s.set_xscale("log")
        ax_s.set_yscale("log")
        ax_s.axhline(1, color="k", ls="--", lw=1)
        ax_s.legend(fontsize=8, loc="best")
    ax_s.set_xlabel("surface gap s [a]")
    ax_s.set_ylabel(r"$\dot\gamma_{\rm loc}/\dot\gamma$ [1]")
    for ax in (ax_h, ax_s):
        ax.grid(alpha=0.3)

    nominal = ""
    for line in gaps.comments:
        m = re.search(r"nominal gdot\s*=\s*([-+0-9.eE]+)", line)
        if m:
            nominal = f", nominal $\\dot\\gamma$ = {float(m.group(1)):.4g} [{U_RATE}]"
    fig.suptitle("local gap shear rates of lubricated pairs after the transient"
                 f"{nominal}\n{run.provenance()}", fontsize=10)
    fig.tight_layout()
    save(fig, out_dir, "gap_shear_rates.png")


def plot_sph_timeseries(run, out_dir):
    ts = run.timeseries
    strain = ts.col("strain")
    keep = strain > 0
    fig, axes = plt.subplots(4, 1, sharex=True, figsize=(8, 11))
    ax_s, ax_eta, ax_gd, ax_gap = axes
    for col, label in (("sigma_bottom", "fluid on the bottom wall"),
                       ("sigma_top", "fluid on the top wall"),
                       ("sigma_effects_bottom", "effects on the bottom wall"),
                       ("sigma_effects_top", "effects on the top wall")):
        ax_s.plot(strain[keep], ts.col(col)[keep], lw=1, label=label)
    ax_s.set_ylabel(rf"$\sigma_{{xz}}$ [{U_STRESS}]")
    ax_s.legend(fontsize=8)
    eta = ts.col("eta_r")
    ax_eta.plot(strain[keep], eta[keep], lw=1, color="C0", label=r"$\eta_r$ (instantaneous)")
    mean, err = number(run.summary, "eta_r"), number(run.summary, "eta_r_err")
    tr = run.scene.transient_strain()
    if mean is not None:
        ax_eta.axhline(mean, color="C1", lw=1.5,
                       label=rf"mean after strain {tr:g}: {mean:.3f} $\pm$ {err or 0:.3f}")
        if err:
            ax_eta.axhspan(mean - err, mean + err, color="C1", alpha=0.2)
    ax_eta.axvline(tr, color="k", ls=":", lw=1)
    ax_eta.set_ylabel(r"$\eta_r = \sigma / (\eta_0 \dot\gamma_{\rm eff})$")
    ax_eta.legend(fontsize=8)
    gdot = number(run.summary, "gdot")
    if gdot:
        ax_gd.plot(strain[keep], ts.col("gdot_eff")[keep] / gdot, lw=1, color="C2")
    ax_gd.set_ylabel(r"$\dot\gamma_{\rm eff}/\dot\gamma$ (bulk fit)")
    ax_gap.semilogy(strain[keep], ts.col("min_gap")[keep], lw=1, color="C3",
                    label="smallest surface gap [a]")
    ax_gap.semilogy(strain[keep], ts.col("density_dev")[keep], lw=1, color="C4",
                    label=r"max $|\rho/\rho_0 - 1|$")
    ax_gap.legend(fontsize=8)
    ax_gap.set_xlabel("strain")
    for ax in axes:
        ax.grid(alpha=0.3)
    fig.suptitle(f"SPH suspension run\n{run.provenance()}", fontsize=10)
    fig.tight_layout()
    save(fig, out_dir, "timeseries.png")


def plot_sph_profile(run, out_dir):
    prof = run.profile
    if prof is None:
        print(f"{PROG}: {os.path.join(run.dir, 'profiles.csv')} not found; profiles.png skipped")
        return
    t = prof.col("time")
    last = t == t.max()
    fig, ax = plt.subplots(figsize=(6, 5))
    ax.plot(prof.col("value")[last], prof.col("z")[last], "o-", ms=3,
            label=f"fluid layers, t = {t.max():.4g}")
    ax.set_xlabel(rf"$\langle v_x \rangle$ [{U_VELOCITY}]")
    ax.set_ylabel("z [a]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(run.provenance(), fontsize=9)
    fig.tight_layout()
    save(fig, out_dir, "profiles.png")


# --------------------------------------------------------------------------------------------

def main(argv=None):
    parser = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n\n")[0])
    parser.add_argument("run_dir", metavar="RUN_DIR", help="a `sphlub run` output folder")
    parser.add_argument("--out", metavar="DIR", help="where the PNGs go (default: RUN_DIR)")
    args = parser.parse_args(argv)
    out_dir = args.out or args.run_dir
    try:
        run = Run(args.run_dir)
        try:
            os.makedirs(out_dir, exist_ok=True)
        except OSError as e:
            raise InputError(f"{out_dir}: cannot create the output folder: {e.strerror}")
    except InputError as e:
        print(f"{PROG}: error: {e}", file=sys.stderr)
        return 2
    if run.sph:
        plot_sph_timeseries(run, out_dir)
        plot_sph_profile(run, out_dir)
    else:
        plot_timeseries(run, out_dir)
        plot_velocity_profile(run, out_dir)
    plot_gap_shear_rates(run, out_dir)
    return 0


if __name__ == "__main__":
    sys.exit(main())
