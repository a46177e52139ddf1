#!/usr/bin/env bash
# Largest |F_sphlub - F_LAMMPS| / max|F_LAMMPS| (and the same for torques) over the spheres, from
# sphlub_forces.csv (`sphlub forces scene.toml --csv`) and lammps_forces.dump (in.lubricate),
# in the current directory. Exits 1 if either exceeds TOL (default 1e-10).
set -euo pipefail
TOL=${1:-1e-10}
awk -v tol="$TOL" -F'[, ]+' '
  FNR == 1 { file++ }
  file == 1 && /^[0-9]/ { for (k = 2; k <= 7; k++) s[$1, k] = $k; next }
  file == 2 && NF == 7 && $1 ~ /^[0-9]+$/ {
    df = 0; dt = 0; f = 0; t = 0
    for (k = 2; k <= 4; k++) { df += ($k - s[$1, k])^2; f += $k^2 }
    for (k = 5; k <= 7; k++) { dt += ($k - s[$1, k])^2; t += $k^2 }
    if (df > mdf) mdf = df; if (f > mf) mf = f; if (dt > mdt) mdt = dt; if (t > mt) mt = t; n++
  }
  END {
    ef = sqrt(mdf / mf); et = sqrt(mdt / mt)
    printf "%d spheres: max|dF|/max|F| = %.3g, max|dT|/max|T| = %.3g (tolerance %g)\n", n, ef, et, tol
    exit (n == 0 || ef > tol || et > tol) ? 1 : 0
  }
' sphlub_forces.csv lammps_forces.dump
