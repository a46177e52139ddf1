#!/usr/bin/env bash
# Builds sphlub with AddressSanitizer + UBSan (the `asan` preset of CMakePresets.json:
# SPHLUB_SANITIZE=ON, RelWithDebInfo, build-asan/, the default compiler) and runs, under the
# sanitizers, the unit tests and the quick lubrication-dynamics validation cases.
#
# Usage: scripts/sanitize.sh [--no-build] [--ctest-args "ARGS"] [--cases "CASE..."]
#   --cases   the validation cases to run (default: the eight lubrication-dynamics ones below;
#             "" runs none). Under ASan on 2 busy cores they took ~70 min wall (all 39 checks
#             passed), thinning_limits most of it; the unit tests ~6 min, the build ~28 min.
# Environment: JOBS (build and ctest jobs, default 2).
#
# Left out of the ctest run: the quick validation cases (gtest Cases/ValidationQuick.*). The
# lubrication-dynamics ones run instead through `sphlub validate --quick` below; the SPH ones
# (sph_*, stokes_drag, rotating_sphere, two_spheres_in_fluid and the four SPH suspension cases)
# take 30-600 s each without sanitizers, several times that under ASan.
# UBSan halts on its first report (halt_on_error), so a report fails the test it occurs in;
# LeakSanitizer is on (ASan's default on Linux). Exit status non-zero if anything failed.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
JOBS=${JOBS:-2}
BUILD=$ROOT/build-asan
build=1
ctest_extra=""
cases_given=0
cases_arg=""
while [ $# -gt 0 ]; do
  case $1 in
    --no-build) build=0; shift ;;
    --ctest-args) ctest_extra=$2; shift 2 ;;
    --cases) cases_arg=$2; cases_given=1; shift 2 ;;
    -h | --help) sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
    *) echo "sanitize.sh: unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
done
LD_CASES=(two_sphere_resistance squeeze_approach sphere_wall_approach head_on_stability
          dense_shear_stability momentum_conservation thinning_limits ld_viscosity_phi)
# shellcheck disable=SC2206
[ $cases_given -eq 1 ] && LD_CASES=($cases_arg)

cd "$ROOT"
if [ $build -eq 1 ]; then
  nice -n 10 cmake --preset asan
  nice -n 10 cmake --build --preset asan -j "$JOBS"
fi

symbolizer=$(command -v llvm-symbolizer || command -v llvm-symbolizer-14 || true)
[ -n "$symbolizer" ] && export ASAN_SYMBOLIZER_PATH=${ASAN_SYMBOLIZER_PATH:-$symbolizer}
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

status=0
echo "sanitize.sh: ctest -L unit (without Cases/ValidationQuick) in $BUILD"
t0=$(date +%s)
# shellcheck disable=SC2086
nice -n 10 ctest --test-dir "$BUILD" -L unit -E '^Cases/ValidationQuick' -j "$JOBS" \
  --timeout 3000 --output-on-failure $ctest_extra || status=1
echo "sanitize.sh: unit tests took $(( $(date +%s) - t0 )) s"

if [ ${#LD_CASES[@]} -gt 0 ]; then
  echo "sanitize.sh: sphlub validate --quick ${LD_CASES[*]}"
  t0=$(date +%s)
  (cd "$BUILD" && OMP_NUM_THREADS=${OMP_NUM_THREADS:-1} nice -n 10 bin/sphlub validate --quick \
    --json "$BUILD/validation_ld_quick.json" "${LD_CASES[@]}") || status=1
  echo "sanitize.sh: validation took $(( $(date +%s) - t0 )) s"
fi

# A sanitizer report in a process whose exit status was nonetheless 0 (e.g. inside a test that
# catches it) would still be in the logs:
if grep -lE 'ERROR: (AddressSanitizer|LeakSanitizer)|runtime error:' \
     "$BUILD"/Testing/Temporary/LastTest*.log 2> /dev/null; then
  echo "sanitize.sh: sanitizer reports in the ctest logs above" >&2
  status=1
fi
[ $status -eq 0 ] && echo "sanitize.sh: all passed" || echo "sanitize.sh: FAILED" >&2
exit $status
