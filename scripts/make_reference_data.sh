#!/usr/bin/env bash
# Regenerates every cross-check reference file in data/reference/ with LAMMPS and OpenMM, with
# the fixed seeds the stored files were made with. Usage: scripts/make_reference_data.sh [BUILD]
set -euo pipefail
BUILD=${1:-build}
ROOT=$(cd "$(dirname "$0")/.." && pwd)
OUT=$ROOT/data/reference
for code in lammps openmm; do
  exe=$BUILD/bin/sphlub_ref_$code
  if [ ! -x "$exe" ]; then
    echo "make_reference_data: $exe not built (is $code installed? run scripts/setup_deps.sh)" >&2
    exit 1
  fi
done
LD_LIBRARY_PATH=/usr/lib/x86_64-linux-gnu/openmm "$BUILD/bin/sphlub_ref_lammps" --seed 20261216 --out-dir "$OUT"
LD_LIBRARY_PATH=/usr/lib/x86_64-linux-gnu/openmm "$BUILD/bin/sphlub_ref_openmm" --seed 20261216 --out-dir "$OUT"
echo "make_reference_data: wrote $(ls "$OUT"/*.h5 | wc -l) files in $OUT"
