#!/usr/bin/env bash
# Crash safety and clean stops of `sphlub run` (issue: runs that survive).
#  1. SIGTERM mid-run: the run finishes its step, writes a checkpoint and its outputs, exits 143;
#     the checkpoint then continues with --restart.
#  2. SIGKILL mid-run: trajectory.h5 still opens (h5py) and holds every frame up to the last flush,
#     with step/time/value of equal length and finite values.
#  3. The same SIGTERM and restart for an SPH suspension (fluid, walls, spheres); after each
#     restart the trajectory continues in the same file with strictly increasing frame steps
#     (no frame twice) in every particle group and observable.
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

# frames after a restart: one file, steps strictly increasing, observables at the frame steps
check_continued() {
  $PY - "$1" "$2" <<'PYEOF' || fail "restarted trajectory $1: $(cat "$WORK/continued.err")"
import sys
import h5py
import numpy as np
f = h5py.File(sys.argv[1], "r")
last = int(sys.argv[2])
for g in f["particles"]:
    s = f["particles"][g]["position/step"][:]
    assert np.all(np.diff(s) > 0), f"{g}: frame steps not strictly increasing: {list(s)}"
    assert s[-1] == last, f"{g}: last frame at step {s[-1]}, the run stopped at {last}"
    steps = s
for name in f["observables"]:
    o = f["observables"][name]["step"][:]
    assert np.array_equal(o, steps), f"observable {name} steps {list(o)} are not the frames'"
print(f"{sys.argv[1]}: {len(steps)} frames, steps {steps[0]} .. {steps[-1]}, no duplicates")
PYEOF
}
[ -e "$WORK/term/trajectory_from_step$k.h5" ] && fail "a restart wrote a second trajectory file"
check_continued "$WORK/term/trajectory.h5" $((k + 100)) 2> "$WORK/continued.err"

# 3. the SPH suspension: a small box (phi 0.2), frames every 10 steps, checkpoints every 25
SPH_ARGS=(run sph_suspension --set "box.length=[7.0, 7.0, 7.0]" --set spheres.phi=0.2
          --set spheres.min_gap=0.1 --set run.strain=20 --set output.trajectory_every=10 --quiet)
"$SPHLUB" "${SPH_ARGS[@]}" --checkpoint-every 25 --out "$WORK/sph" > "$WORK/sph.out" 2>&1 &
pid=$!
# the set-up (lattice, carving) takes seconds on a loaded machine: trajectory.h5 appears just
# before the signal handlers are installed, so wait for it, then let the run step a while
for _ in $(seq 600); do [ -e "$WORK/sph/trajectory.h5" ] && break; sleep 0.1; done
sleep 2
kill -TERM $pid
wait $pid
rc=$?
[ $rc -eq 143 ] || fail "SPH SIGTERM: exit code $rc, expected 143 ($(cat "$WORK/sph.out"))"
grep -q "stopped at step" "$WORK/sph.out" || fail "SPH SIGTERM: no 'stopped at step' line"
for f in checkpoint.h5 summary.json timeseries.csv trajectory.h5 spheres_final.csv; do
  [ -s "$WORK/sph/$f" ] || fail "SPH SIGTERM: $f missing"
done
k=$(sed -n 's/.*stopped at step \([0-9]*\) of.*/\1/p' "$WORK/sph.out")
"$SPHLUB" run --restart "$WORK/sph/checkpoint.h5" --out "$WORK/sph" --quiet \
  --stop-after $((k + 15)) > "$WORK/sph_restart.out" 2>&1 ||
  fail "SPH restart failed: $(cat "$WORK/sph_restart.out")"
grep -q "stopped at step $((k + 15)) of" "$WORK/sph_restart.out" ||
  fail "SPH restart did not reach step $((k + 15)): $(cat "$WORK/sph_restart.out")"
grep -q "continued from step $k" "$WORK/sph_restart.out" ||
  fail "SPH restart did not continue trajectory.h5: $(cat "$WORK/sph_restart.out")"
check_continued "$WORK/sph/trajectory.h5" $((k + 15)) 2> "$WORK/continued.err"
echo "SPH SIGTERM: stopped cleanly at step $k (exit 143); restart continued to step $((k + 15))"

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
