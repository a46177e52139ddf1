#!/usr/bin/env bash
# Runs the whole cross-check in a scratch copy: LAMMPS makes config.data and its forces, sphlub
# evaluates the same configuration, compare.sh checks them. Usage: run_example.sh SPHLUB [DIR]
set -euo pipefail
SPHLUB=$1
HERE=$(cd "$(dirname "$0")" && pwd)
WORK=${2:-$(mktemp -d)}
mkdir -p "$WORK"
cp "$HERE"/in.make_config "$HERE"/in.lubricate "$HERE"/scene.toml "$WORK"/
cd "$WORK"
lmp -in in.make_config -log none -screen none
lmp -in in.lubricate -log none -screen none
"$SPHLUB" forces scene.toml --csv sphlub_forces.csv > /dev/null
bash "$HERE"/compare.sh
