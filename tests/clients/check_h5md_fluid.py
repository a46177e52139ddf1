"""Checks the H5MD trajectory of an SPH-fluid run (/particles/fluid) with h5py.

Usage: /usr/bin/python3 check_h5md_fluid.py RUN_DIR [EXPECTED_STEPS]
RUN_DIR is the --out folder of `sphlub run` on a fluid scene with walls (e.g. sph_couette); it
must hold trajectory.h5, summary.json and scene.toml. EXPECTED_STEPS, if given, is a
comma-separated list of the frame steps. Exit code 0 if every check passes.
"""
import json
import os
import sys

import h5py
import numpy as np

from h5md_common import check, report, timed  # noqa: E402


def main(run_dir, expected_steps=None):
    with open(os.path.join(run_dir, "summary.json")) as fh:
        summary = json.load(fh)
    derived = summary["describe"]["derived"]
    fluid_sec = summary["describe"]["sections"]["fluid"]
    check(summary["mode"] == "sph_fluid", f"summary.json mode {summary['mode']}")
    n_fluid = summary["particles"]["fluid"]
    n_wall = summary["particles"]["wall"]
    rho_ref = float(derived["rho_ref = m d_lattice [eta0^2/(F0 a^2)]"])
    v_wall = float(derived["V_w (wall speed) [a/t0]"])
    mass = float(fluid_sec["density"]["value"]) * float(fluid_sec["dx"]["value"]) ** 3

    f = h5py.File(os.path.join(run_dir, "trajectory.h5"), "r")
    check(list(f["h5md"].attrs["version"]) == [1, 1], "h5md version is not [1, 1]")
    check(f["h5md/creator"].attrs["name"] == "sphlub", "creator name")
    check("spheres" not in f["particles"], "a fluid run wrote a spheres group")
    fl = f["particles/fluid"]

    box = fl["box"]
    check(int(box.attrs["dimension"]) == 3, "box dimension")
    boundary = list(box.attrs["boundary"])
    check(boundary == ["periodic", "periodic", "none"], f"box boundary {boundary} (walls in z)")
    pos = timed(fl, "position")
    n_frames, n, _ = pos["value"].shape
    steps = pos["step"][:]
    if expected_steps is not None:
        check(list(steps) == expected_steps, f"frame steps {list(steps)}, expected {expected_steps}")
    edges = timed(box, "edges", n_frames)["value"]
    check(edges.shape == (n_frames, 3, 3), f"box edges shape {edges.shape}")
    for name, shape in (("velocity", (n_frames, n, 3)), ("density", (n_frames, n)),
                        ("pressure", (n_frames, n))):
        g = timed(fl, name, n_frames)
        check(g["value"].shape == shape, f"{name} shape {g['value'].shape}, expected {shape}")
        check(np.array_equal(g["step"][:], steps), f"{name} steps differ from position's")
        check(np.array_equal(g["time"][:], pos["time"][:]), f"{name} times differ from position's")
    units = {"position": "a", "velocity": "a F0/(eta0 a^2)", "density": "eta0^2/(F0 a^2)",
             "pressure": "F0/a^2"}
    for name, unit in units.items():
        check(fl[name]["value"].attrs.get("reduced_unit") == unit, f"{name} reduced_unit")
    check(pos["time"].attrs["reduced_unit"] == "eta0 a^2/F0", "time unit")

    # species: every particle of the solver, fluid and both walls, in equal layers
    sp = fl["species"][:]
    check(fl["species"].shape == (n,) and sp.dtype.kind == "i", "species shape / type")
    counts = [int(np.sum(sp == c)) for c in (0, 1, 2)]
    check(n == n_fluid + n_wall, f"{n} particles, summary.json has {n_fluid} + {n_wall}")
    check(counts[0] == n_fluid, f"{counts[0]} fluid particles, summary.json has {n_fluid}")
    check(counts[1] + counts[2] == n_wall and counts[1] == counts[2],
          f"wall particles {counts[1]} + {counts[2]}, summary.json has {n_wall}")

    # the last frame: finite; fluid inside the box, wall layers below z = 0 and above L_z
    L = np.diag(edges[-1])
    x = pos["value"][-1]
    v = fl["velocity/value"][-1]
    rho = fl["density/value"][-1]
    p = fl["pressure/value"][-1]
    check(all(np.all(np.isfinite(a)) for a in (x, v, rho, p)), "non-finite values in the last frame")
    check(np.all((x[:, :2] >= 0) & (x[:, :2] < L[:2])), "positions outside the periodic x, y range")
    fz = x[sp == 0, 2]
    check(np.all((fz > 0) & (fz < L[2])), "fluid particles outside 0 < z < L_z")
    check(np.all(x[sp == 1, 2] < 0) and np.all(x[sp == 2, 2] > L[2]), "wall layers not outside")
    check(np.allclose(v[sp == 1, 0], -v_wall) and np.allclose(v[sp == 2, 0], v_wall),
          "wall particles do not move at -V_w / +V_w")

    # densities near rho_ref; the observables agree with the particle data. The lattice starts
    # at rho_ref exactly, so frame 0 gives it to full precision (summary.json has 6 digits).
    rho0 = fl["density/value"][0, sp == 0]
    check(np.allclose(rho0, rho_ref, rtol=1e-5, atol=0), "frame 0 fluid densities are not rho_ref")
    rho_ref = float(np.median(rho0))
    dev = np.abs(fl["density/value"][:, sp == 0] / rho_ref - 1.0)
    check(np.max(dev) < 0.05, f"fluid densities off rho_ref by up to {np.max(dev):.3g}")
    # observables: one entry per frame, at the frame steps (MDAnalysis's H5MD reader indexes
    # them by frame)
    obs = f["observables"]
    for name in ("kinetic_energy", "density_deviation", "sigma_xz_wall_bottom", "sigma_xz_wall_top"):
        check(name in obs, f"observable {name} missing")
        if name in obs:
            g = timed(obs, name, n_frames)
            check(np.array_equal(g["step"][:], steps), f"observable {name} steps differ")
    if "density_deviation" in obs:
        check(np.allclose(obs["density_deviation/value"][:], np.max(dev, axis=1), rtol=1e-6,
                          atol=1e-12), "density_deviation differs from the particle densities")
    if "kinetic_energy" in obs:
        vf = fl["velocity/value"][:, sp == 0]
        ke = 0.5 * mass * np.sum(vf * vf, axis=(1, 2))
        check(np.allclose(obs["kinetic_energy/value"][:], ke, rtol=1e-9, atol=1e-300),
              "kinetic_energy differs from the particle velocities")

    with open(os.path.join(run_dir, "scene.toml")) as fh:
        check(f["parameters/scene"][()].decode().strip() in fh.read(),
              "parameters/scene differs from the run's scene.toml")

    print(f"{n_frames} frames (steps {list(steps)}) of {n} particles ({counts[0]} fluid, "
          f"{counts[1]} + {counts[2]} wall); max |rho/rho_ref - 1| = {np.max(dev):.2e}")
    return report()


if __name__ == "__main__":
    want = [int(s) for s in sys.argv[2].split(",")] if len(sys.argv) > 2 else None
    sys.exit(main(sys.argv[1], want))
