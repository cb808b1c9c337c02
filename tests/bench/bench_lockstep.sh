#!/usr/bin/env bash
# Lockstep speed (issue: runtime): experiment 1, 160 s of scenario time, as fast as the machine
# allows, in one process (scenarios/virtual_depth.yaml) and as the paper's three sites in three
# processes (scenarios/lab_depth.yaml). Prints the median wall time of REPS runs of each and its
# factor over real time, against a baseline measured in the same run: the same command for 0.02 s
# of scenario time (process start, participants, discovery and matching: what a run pays before
# its first tick). Not a test: docs/BENCHMARKS.md records its figures.
#
#   tests/bench/bench_lockstep.sh [BUILD_DIR] [REPS]      (defaults: build, 5)
set -euo pipefail
cd "$(dirname "$0")/../.."
BUILD=${1:-build}
REPS=${2:-5}
DEVRE="$BUILD/bin/devre"
DOMAIN=${DEVRE_BENCH_DOMAIN:-201}
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
cd "$OUT"
ROOT=$(cd "$OLDPWD" && pwd)
DEVRE="$ROOT/$DEVRE"
[ -x "$DEVRE" ] || { echo "bench_lockstep: no $DEVRE (build first)" >&2; exit 2; }

now() { date +%s.%N; }
median() { sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }

one_process() {  # $1 = duration [s of scenario time]
  local t0 t1
  t0=$(now)
  "$DEVRE" run "$ROOT/scenarios/virtual_depth.yaml" --clock lockstep --speed max --duration "$1" \
    --domain "$DOMAIN" >"$OUT/run.log" 2>&1 || { cat "$OUT/run.log" >&2; exit 1; }
  t1=$(now)
  echo "$t1 - $t0" | bc -l
}

three_sites() {  # $1 = duration [s of scenario time]
  local t0 t1 pids=()
  t0=$(now)
  for site in console onboard simulator; do
    "$DEVRE" node --scenario "$ROOT/scenarios/lab_depth.yaml" --site "$site" --clock lockstep --duration "$1" \
      --domain "$DOMAIN" >"$OUT/$site.log" 2>&1 &
    pids+=($!)
  done
  for p in "${pids[@]}"; do wait "$p" || { cat "$OUT"/*.log >&2; exit 1; }; done
  t1=$(now)
  echo "$t1 - $t0" | bc -l
}

report() {  # $1 = name, $2 = function
  local base full
  base=$(for _ in $(seq "$REPS"); do "$2" 0.02; done | median)
  full=$(for _ in $(seq "$REPS"); do "$2" 160; done | median)
  printf '%-28s baseline (0.02 s) %6.2f s   160 s run %6.2f s   %5.0fx real time   ticks alone %5.0fx\n' \
    "$1" "$base" "$full" "$(echo "160 / $full" | bc -l)" "$(echo "160 / ($full - $base)" | bc -l)"
}

echo "bench_lockstep: median of $REPS runs each, $(nproc) cores, load $(cut -d' ' -f1 /proc/loadavg)"
report "virtual_depth, 1 process" one_process
grep -E "us/step" "$OUT/run.log" | sed 's/^.*info/  /' | head -4
report "lab_depth, 3 processes" three_sites
