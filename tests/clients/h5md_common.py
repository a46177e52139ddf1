"""Helpers the h5py client checks share (check_h5md*.py): a failure list, the H5MD time-series
check, the run's spheres_final.csv and the failure report."""
import csv
import os

import numpy as np

failures = []


def check(cond, what):
    """Records `what` as a failure unless `cond` holds."""
    if not cond:
        failures.append(what)


def timed(group, name, n_frames=None):
    """An H5MD time-dependent element: step, time and value of one length, steps strictly
    increasing (and n_frames entries, if given)."""
    g = group[name]
    n = len(g["value"])
    check(len(g["step"]) == n and len(g["time"]) == n, f"{g.name}: step/time/value lengths differ")
    check(np.all(np.diff(g["step"][:]) > 0), f"{g.name}: steps not strictly increasing")
    if n_frames is not None:
        check(n == n_frames, f"{g.name}: {n} entries, expected {n_frames}")
    return g


def spheres_final(run_dir):
    """spheres_final.csv of a run: the column index by name and the rows as an array."""
    with open(os.path.join(run_dir, "spheres_final.csv")) as fh:
        rows = [r for r in csv.reader(line for line in fh if not line.startswith("#"))]
    return {name: i for i, name in enumerate(rows[0])}, np.array(rows[1:], dtype=float)


def report():
    """Prints the failures; the exit code (0 if none)."""
    for m in failures:
        print("FAIL:", m)
    return 1 if failures else 0
