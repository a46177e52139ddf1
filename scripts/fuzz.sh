#!/usr/bin/env bash
# Fuzzes sphlub's input readers with libFuzzer (fuzz/): configures a clang build in build-fuzz/
# with SPHLUB_FUZZ=ON (coverage + ASan + UBSan), builds the fuzz targets, runs each one in turn
# and prints, per target, executions, executions/s and findings.
#
# Usage: scripts/fuzz.sh [--time S] [--runs N] [--keep-going] [--no-build] [TARGET...]
#   --time S       fuzz each target for at most S seconds (default 60)
#   --runs N       ... and for at most N executions (1e6 is fine): whichever comes first
#   --keep-going   libFuzzer's fork mode: carry on past crashes, timeouts and OOMs, keeping each
#   --no-build     use the targets already in build-fuzz/
#   TARGET         scene, sphere_csv, lammps_data, checkpoint (default: all four)
# Environment: BUILD (default build-fuzz), JOBS (build jobs, default 2), FUZZ_CC / FUZZ_CXX
# (default clang / clang++). Needs clang and libFuzzer (Debian: clang, libclang-rt-14-dev;
# scripts/setup_deps.sh installs them).
#
# Per target, in BUILD/fuzz/work/TARGET/: log.txt (libFuzzer's output), corpus/ (inputs found
# new; the committed seeds in fuzz/corpus/TARGET/ are only read), artifacts/ (crash-*, leak-*,
# timeout-*, oom-*: each reproduces with `BUILD/bin/fuzz_TARGET FILE`). Exit status 1 if any
# target had a finding.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD=${BUILD:-$ROOT/build-fuzz}
JOBS=${JOBS:-2}
ALL=(scene sphere_csv lammps_data checkpoint)
time_s=60
runs=""
keep=0
build=1
targets=()
while [ $# -gt 0 ]; do
  case $1 in
    --time) time_s=$2; shift 2 ;;
    --runs) runs=$(printf '%.0f' "$2"); shift 2 ;;
    --keep-going) keep=1; shift ;;
    --no-build) build=0; shift ;;
    -h | --help) sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
    -*) echo "fuzz.sh: unknown option $1 (see --help)" >&2; exit 2 ;;
    *) targets+=("$1"); shift ;;
  esac
done
[ ${#targets[@]} -eq 0 ] && targets=("${ALL[@]}")
for t in "${targets[@]}"; do
  case " ${ALL[*]} " in *" $t "*) ;; *) echo "fuzz.sh: no target '$t' (${ALL[*]})" >&2; exit 2 ;; esac
done

if [ $build -eq 1 ]; then
  cc=${FUZZ_CC:-clang}
  cxx=${FUZZ_CXX:-clang++}
  command -v "$cxx" > /dev/null || { echo "fuzz.sh: $cxx not found (scripts/setup_deps.sh)" >&2; exit 2; }
  echo "fuzz.sh: configuring $BUILD ($cxx, SPHLUB_FUZZ=ON)"
  mkdir -p "$BUILD"
  # -O1 -g without NDEBUG: assertions (Eigen's index checks among them) stay on
  nice -n 10 cmake -S "$ROOT" -B "$BUILD" -DCMAKE_C_COMPILER="$cc" -DCMAKE_CXX_COMPILER="$cxx" \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g" \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DSPHLUB_FUZZ=ON -DSPHLUB_BUILD_TESTS=OFF \
    -DSPHLUB_BUILD_BENCH=OFF > "$BUILD/configure.log" 2>&1 ||
    { cat "$BUILD/configure.log" >&2; exit 2; }
  echo "fuzz.sh: building ${targets[*]/#/fuzz_} (-j $JOBS)"
  nice -n 10 cmake --build "$BUILD" -j "$JOBS" --target "${targets[@]/#/fuzz_}"
fi

symbolizer=$(command -v llvm-symbolizer || command -v llvm-symbolizer-14 || true)
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$ROOT/fuzz/lsan.supp}
[ -n "$symbolizer" ] && export ASAN_SYMBOLIZER_PATH=${ASAN_SYMBOLIZER_PATH:-$symbolizer}

status=0
summary=()
for t in "${targets[@]}"; do
  bin=$BUILD/bin/fuzz_$t
  [ -x "$bin" ] || { echo "fuzz.sh: $bin missing (run without --no-build)" >&2; exit 2; }
  work=$BUILD/fuzz/work/$t
  mkdir -p "$work/corpus" "$work/artifacts"
  args=(-max_total_time="$time_s" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1
        -artifact_prefix="$work/artifacts/")
  [ -n "$runs" ] && args+=(-runs="$runs")
  [ -f "$ROOT/fuzz/$t.dict" ] && args+=(-dict="$ROOT/fuzz/$t.dict")
  [ $keep -eq 1 ] && args+=(-fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1)
  echo "fuzz.sh: fuzz_$t ${args[*]} (log: $work/log.txt)"
  marker=$(mktemp)
  start=$(date +%s.%N)
  set +e
  (cd "$work" && nice -n 10 "$bin" "${args[@]}" "$work/corpus" "$ROOT/fuzz/corpus/$t") \
    > "$work/log.txt" 2>&1
  rc=$?
  set -e
  wall=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }')
  execs=$(grep -oP 'stat::number_of_executed_units:\s*\K[0-9]+' "$work/log.txt" | tail -1 || true)
  [ -z "$execs" ] && execs=$(grep -oP '^#\K[0-9]+' "$work/log.txt" | tail -1 || true)
  execs=${execs:-0}
  eps=$(awk -v n="$execs" -v w="$wall" 'BEGIN { printf "%.0f", (w > 0 ? n / w : 0) }')
  mapfile -t found < <(find "$work/artifacts" -type f -newer "$marker" | sort)
  rm -f "$marker"
  note="none"
  if [ ${#found[@]} -gt 0 ] || [ $rc -ne 0 ]; then
    status=1
    note="${#found[@]} input(s), libFuzzer exit $rc"
  fi
  summary+=("$(printf '%-12s %10s execs %8.0f s %7s execs/s  findings: %s' "$t" "$execs" "$wall" "$eps" "$note")")
  echo "  ${summary[-1]}"
  for f in "${found[@]}"; do echo "    $f"; done
  if [ "$note" != none ]; then
    # the kinds of finding, with addresses and process ids taken out so that repeats merge
    grep -E 'ERROR: [A-Za-z]+Sanitizer|runtime error:|==sphlub-fuzz== FINDING|terminate called|what\(\):|ERROR: libFuzzer|ALARM' \
      "$work/log.txt" | sed -E 's/==[0-9]+==//g; s/0x[0-9a-f]+/0x_/g; s/ \(pc .*//; s/ \(thread T0\)//' |
      sort | uniq -c | sort -rn | head -10 | sed 's/^/    /'
  fi
done
echo "fuzz.sh: summary"
printf '  %s\n' "${summary[@]}"
exit $status
