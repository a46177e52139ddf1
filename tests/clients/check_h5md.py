"""Checks a run's trajectory.h5 against the H5MD 1.1 layout with h5py (a real client).

Usage: /usr/bin/python3 check_h5md.py RUN_DIR
The run folder must hold trajectory.h5, scene.toml and spheres_final.csv (sphlub run writes them).
Exit code 0 if every check passes; the failures are listed otherwise.
"""
import os
import sys

import h5py
import numpy as np

from h5md_common import check, report, spheres_final, timed  # noqa: E402

series = timed


def main(run_dir):
    f = h5py.File(os.path.join(run_dir, "trajectory.h5"), "r")
    check(list(f["h5md"].attrs["version"]) == [1, 1], "h5md version is not [1, 1]")
    check(f["h5md/creator"].attrs["name"] == "sphlub", "creator name")
    check("version" in f["h5md/creator"].attrs, "creator version missing")
    check("name" in f["h5md/author"].attrs, "author name missing")

    sp = f["particles/spheres"]
    box = sp["box"]
    check(int(box.attrs["dimension"]) == 3, "box dimension")
    boundary = list(box.attrs["boundary"])
    check(all(b in ("periodic", "none") for b in boundary), f"box boundary {boundary}")
    edges = series(sp["box"], "edges")["value"]
    pos = series(sp, "position")
    n_frames, n, _ = pos["value"].shape
    check(edges.shape == (n_frames, 3, 3), f"box edges shape {edges.shape}")
    for name in ("velocity", "angular_velocity", "image"):
        g = series(sp, name)
        check(g["value"].shape == (n_frames, n, 3), f"{name} shape {g['value'].shape}")
        check(np.array_equal(g["step"][:], pos["step"][:]), f"{name} steps differ from position's")
    check(sp["image"]["value"].dtype.kind == "i", "image is not integer")
    q = series(sp, "orientation")["value"]
    check(q.shape == (n_frames, n, 4), f"orientation shape {q.shape}")
    check(np.allclose(np.linalg.norm(q[:], axis=2), 1.0, atol=1e-12), "orientations not unit")
    check(sp["species"].shape == (n,) and sp["radius"].shape == (n,), "species/radius shape")
    check(pos["value"].attrs["reduced_unit"] == "a", "position unit")
    check(pos["time"].attrs["reduced_unit"] == "eta0 a^2/F0", "time unit")

    # positions lie in the box in the periodic directions; unwrapped = x + image * L
    L = np.diag(edges[-1])
    x = pos["value"][-1]
    for k, b in enumerate(boundary):
        if b == "periodic":
            check(np.all((x[:, k] >= 0) & (x[:, k] < L[k])), f"positions outside the box along {k}")
        else:
            check(np.all(sp["image"]["value"][:, :, k] == 0), f"image counted along bounded {k}")

    # the last frame is the final state the run wrote as CSV (17 significant digits)
    cols, data = spheres_final(run_dir)
    xyz = data[:, [cols["x"], cols["y"], cols["z"]]]
    check(np.array_equal(xyz, x), "last frame positions differ from spheres_final.csv")
    check(np.array_equal(data[:, cols["radius"]], sp["radius"][:]), "radii differ")

    obs = f["observables"]
    for name in ("eta_r", "gdot_eff", "sigma_xz_particles", "min_gap", "sweeps_per_step"):
        check(name in obs, f"observable {name} missing")
        if name in obs:
            g = series(obs, name)
            # one entry per frame (MDAnalysis's H5MD reader indexes observables by frame)
            check(np.array_equal(g["step"][:], pos["step"][:]), f"observable {name}: not the frame steps")
    stresses = [k for k in obs if k.startswith("stress_")]
    check(stresses and all(obs[k]["value"].shape[1:] == (3, 3) for k in stresses), "stress tensors")

    scene = f["parameters/scene"][()].decode()
    with open(os.path.join(run_dir, "scene.toml")) as fh:
        check(scene.strip() in fh.read(), "parameters/scene differs from the run's scene.toml")
    check("sphlub_version" in f["parameters"].attrs, "parameters lack the sphlub version")

    print(f"{n_frames} frames of {n} spheres, {len(obs)} observables, boundary {boundary}")
    return report()


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
