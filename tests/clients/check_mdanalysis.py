"""Opens a run's trajectory.h5 with MDAnalysis's H5MD reader and compares it with sphlub's data.

Usage: /usr/bin/python3 check_mdanalysis.py RUN_DIR
MDAnalysis keeps coordinates in float32 and its default unit conversion would rescale them, so
the reader runs with convert_units=False and positions are compared to float32 rounding.
"""
import os
import sys
import warnings

warnings.filterwarnings("ignore")
import h5py  # noqa: E402
import MDAnalysis as mda  # noqa: E402
import numpy as np  # noqa: E402


def main(run_dir):
    path = os.path.join(run_dir, "trajectory.h5")
    ref = h5py.File(path, "r")["particles/spheres"]
    pos = ref["position/value"]
    n_frames, n, _ = pos.shape
    u = mda.Universe.empty(n, trajectory=False)
    u.load_new(path, format="H5MD", convert_units=False)
    failures = []
    if len(u.trajectory) != n_frames:
        failures.append(f"MDAnalysis sees {len(u.trajectory)} frames, the file has {n_frames}")
    edges = np.diag(ref["box/edges/value"][0])
    worst = 0.0
    for k, ts in enumerate(u.trajectory):
        dev = np.abs(ts.positions - pos[k]).max() / np.abs(pos[k]).max()
        worst = max(worst, dev)
        if ts.time != ref["position/time"][k]:
            failures.append(f"frame {k}: time {ts.time} != {ref['position/time'][k]}")
        if not np.allclose(ts.dimensions[:3], edges, rtol=1e-6):
            failures.append(f"frame {k}: box {ts.dimensions[:3]} != {edges}")
        if ts.has_velocities and np.abs(ts.velocities - ref["velocity/value"][k]).max() > 1e-6 * (
            1 + np.abs(ref["velocity/value"][k]).max()
        ):
            failures.append(f"frame {k}: velocities differ")
    if worst > 2e-7:  # float32 keeps ~6e-8 relative; allow a few ulps
        failures.append(f"positions differ by {worst:.2e} relative (float32 rounding is ~6e-8)")
    print(f"MDAnalysis {mda.__version__}: {len(u.trajectory)} frames, {n} atoms, "
          f"max relative position deviation {worst:.2e}")
    for m in failures:
        print("FAIL:", m)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
