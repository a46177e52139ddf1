"""Checks the H5MD trajectory of an SPH-suspension run with h5py: both particle groups and their
consistency with each other.

Usage: /usr/bin/python3 check_h5md_suspension.py RUN_DIR [EXPECTED_STEPS]
RUN_DIR is the --out folder of `sphlub run` on an SPH suspension scene with walls and a trajectory
(output.trajectory_every > 0); it must hold trajectory.h5, summary.json and spheres_final.csv.
EXPECTED_STEPS, if given, is a comma-separated list of the frame steps. Checks:
- /particles lists `spheres` before `fluid` (MDAnalysis reads the first group: the spheres);
- /particles/spheres has the LD layout (position, velocity, angular_velocity, orientation, image
  as time series of one set of steps; species, radius), one entry per sphere of summary.json;
- /particles/fluid's species count fluid (0), bottom and top wall (1, 2) and sphere boundary (3)
  particles as summary.json does;
- in every frame each boundary particle lies inside a sphere (centre distance < radius, minimum
  image in x and y) and moves with it rigidly: v = v_c + omega x r to round-off;
- observables have one entry per frame, at the frame steps;
- frame steps increase strictly (no duplicate frames after a restart); the
  last frame's spheres are spheres_final.csv.
Exit code 0 if every check passes.
"""
import json
import os
import sys

import h5py
import numpy as np

from h5md_common import check, report, spheres_final, timed


def main(run_dir, expected_steps=None):
    with open(os.path.join(run_dir, "summary.json")) as fh:
        summary = json.load(fh)
    counts_json = summary["particles"]
    f = h5py.File(os.path.join(run_dir, "trajectory.h5"), "r")
    check(list(f["particles"]) == ["spheres", "fluid"],
          f"/particles lists {list(f['particles'])}, expected ['spheres', 'fluid']")
    sp, fl = f["particles/spheres"], f["particles/fluid"]

    pos = timed(sp, "position")
    steps = pos["step"][:]
    n_frames, n_s, _ = pos["value"].shape
    if expected_steps is not None:
        check(list(steps) == expected_steps, f"frame steps {list(steps)}, expected {expected_steps}")
    check(n_s == counts_json["spheres"], f"{n_s} spheres, summary.json has {counts_json['spheres']}")
    for name in ("velocity", "angular_velocity", "orientation", "image"):
        g = timed(sp, name)
        check(np.array_equal(g["step"][:], steps), f"spheres/{name} steps differ from position's")
    check(sp["species"].shape == (n_s,) and sp["radius"].shape == (n_s,), "species/radius shape")
    fpos = timed(fl, "position")
    check(np.array_equal(fpos["step"][:], steps), "fluid frames are not the sphere frames")

    species = fl["species"][:]
    got = {k: int(np.sum(species == c)) for k, c in (("fluid", 0), ("bottom", 1), ("top", 2),
                                                      ("boundary", 3))}
    check(got["fluid"] == counts_json["fluid"], f"{got['fluid']} fluid particles, summary.json "
          f"has {counts_json['fluid']}")
    check(got["bottom"] + got["top"] == counts_json["wall"] and got["bottom"] == got["top"],
          f"wall particles {got['bottom']} + {got['top']}, summary.json has {counts_json['wall']}")
    check(got["boundary"] == counts_json["sphere_boundary"],
          f"{got['boundary']} sphere boundary particles, summary.json has "
          f"{counts_json['sphere_boundary']}")
    check(len(species) == sum(got.values()), "species codes other than 0-3")

    edges = np.diag(sp["box/edges/value"][-1])
    radius = sp["radius"][:]
    bnd = species == 3
    worst_r, worst_v = 0.0, 0.0
    for k in range(n_frames):
        xc, vc = pos["value"][k], sp["velocity/value"][k]
        wc = sp["angular_velocity/value"][k]
        xb, vb = fl["position/value"][k][bnd], fl["velocity/value"][k][bnd]
        # nearest centre, minimum image along the periodic x and y
        d = xb[:, None, :] - xc[None, :, :]
        d[:, :, :2] -= edges[:2] * np.round(d[:, :, :2] / edges[:2])
        dist = np.linalg.norm(d, axis=2)
        owner = np.argmin(dist, axis=1)
        r = d[np.arange(len(xb)), owner]
        worst_r = max(worst_r, float(np.max(dist[np.arange(len(xb)), owner] / radius[owner])))
        rigid = vc[owner] + np.cross(wc[owner], r)
        scale = 1.0 + np.max(np.abs(vc)) + np.max(np.abs(wc)) * np.max(radius)
        worst_v = max(worst_v, float(np.max(np.abs(vb - rigid))) / scale)
    check(worst_r < 1.0, f"a boundary particle lies {worst_r:.4f} radii from its nearest centre")
    check(worst_v < 1e-12, f"boundary particles deviate from rigid motion by {worst_v:.2e}")

    # observables: one entry per frame at the frame steps (MDAnalysis indexes them by frame)
    for name in f["observables"]:
        g = timed(f["observables"], name)
        check(np.array_equal(g["step"][:], steps), f"observable {name} steps are not the frames'")
    check(summary["mode"] == "sph_suspension", f"summary.json mode {summary['mode']}")

    cols, data = spheres_final(run_dir)
    xyz = data[:, [cols["x"], cols["y"], cols["z"]]]
    check(np.array_equal(xyz, pos["value"][-1]), "last frame's spheres differ from spheres_final.csv")

    print(f"{n_frames} frames (steps {list(steps)}): {n_s} spheres; {len(species)} SPH particles "
          f"({got['fluid']} fluid, {got['bottom']} + {got['top']} wall, {got['boundary']} sphere "
          f"boundary); boundary particles within {worst_r:.3f} radii of a centre, rigid to "
          f"{worst_v:.1e}")
    return report()


if __name__ == "__main__":
    want = [int(s) for s in sys.argv[2].split(",")] if len(sys.argv) > 2 else None
    sys.exit(main(sys.argv[1], want))
