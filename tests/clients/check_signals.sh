#!/usr/bin/env bash
# Crash safety and clean stops of `sphlub run` (issue: runs that survive).
#  1. SIGTERM mid-run: the run finishes its step, writes a checkpoint and its outputs, exits 143;
#     the checkpoint then continues with --restart.
#  2. SIGKILL mid-run: trajectory.h5 still opens (h5py) and holds every frame up to the last flush,
#     with step/time/value of equal length and finite values.
# Usage: check_signals.sh SPHLUB WORKDIR
set -uo pipefail
SPHLUB=$1
WORK=$2
PY=/usr/bin/python3
rm -rf "$WORK"
mkdir -p "$WORK"
ARGS=(run ld_thinning --set run.strain=50 --set output.trajectory_every=50 --quiet)
fail() { echo "FAIL: $*"; exit 1; }

"$SPHLUB" "${ARGS[@]}" --out "$WORK/term" > "$WORK/term.out" 2>&1 &
pid=$!
sleep 2
kill -TERM $pid
wait $pid
rc=$?
[ $rc -eq 143 ] || fail "SIGTERM: exit code $rc, expected 143 (128 + 15)"
grep -q "stopped at step" "$WORK/term.out" || fail "SIGTERM: no 'stopped at step' line"
for f in checkpoint.h5 summary.json timeseries.csv trajectory.h5 spheres_final.csv; do
  [ -s "$WORK/term/$f" ] || fail "SIGTERM: $f missing"
done
k=$(sed -n 's/.*stopped at step \([0-9]*\) of.*/\1/p' "$WORK/term.out")
"$SPHLUB" run --restart "$WORK/term/checkpoint.h5" --out "$WORK/term" --quiet \
  --stop-after $((k + 100)) > "$WORK/restart.out" 2>&1 || fail "restart failed: $(cat "$WORK/restart.out")"
grep -q "stopped at step $((k + 100)) of" "$WORK/restart.out" || fail "restart did not reach step $((k + 100))"
echo "SIGTERM: stopped cleanly at step $k (exit 143); restart continued to step $((k + 100))"

"$SPHLUB" "${ARGS[@]}" --out "$WORK/kill" > /dev/null 2>&1 &
pid=$!
sleep 2.5
kill -KILL $pid
wait $pid 2> /dev/null
$PY - "$WORK/kill/trajectory.h5" <<'PYEOF' || fail "SIGKILL: trajectory unreadable"
import sys
import h5py
import numpy as np
f = h5py.File(sys.argv[1], "r")
p = f["particles/spheres/position"]
n = p["value"].shape[0]
assert n >= 1, "no frame"
assert len(p["step"]) == n and len(p["time"]) == n, "step/time/value lengths differ"
assert np.isfinite(p["value"][:]).all(), "non-finite positions"
obs = f["observables/eta_r"]
assert len(obs["step"]) == obs["value"].shape[0] >= 1, "observables inconsistent"
print(f"SIGKILL: trajectory opens with {n} frames and {obs['value'].shape[0]} samples")
PYEOF
