#!/usr/bin/env bash
# Lockstep speed (issue: runtime): experiment 1, 160 s of scenario time, as fast as the machine
# allows, in one process (scenarios/virtual_depth.yaml) and as the paper's three sites in three
# processes (scenarios/lab_depth.yaml). Prints, as medians of REPS runs, the wall time of the
# whole command(s) and of the tick loop alone (first tick to stop, as the master reports it), with
# their factors over real time; the baseline measured in the same run is the same command for
# 0.02 s of scenario time (process start, participants, discovery, matching and shutdown: what a
# run pays whatever its length). A third line is lab_depth without its surface site's recorder,
# what recording every topic across processes costs. Not a test: docs/BENCHMARKS.md records its
# figures.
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

# The master's "s of wall time for the ticks" figure of the last run.
tick_loop() { grep -ho "[0-9.]* s of wall time for the ticks" "$1" | cut -d' ' -f1; }

one_process() {  # $1 = duration [s of scenario time]
  local t0 t1
  t0=$(now)
  "$DEVRE" run "$ROOT/scenarios/virtual_depth.yaml" --clock lockstep --speed max --duration "$1" \
    --domain "$DOMAIN" >"$OUT/run.log" 2>&1 || { cat "$OUT/run.log" >&2; exit 1; }
  t1=$(now)
  echo "$(echo "$t1 - $t0" | bc -l) $(tick_loop "$OUT/run.log")"
}

three_sites() {  # $1 = duration [s of scenario time], $2 = scenario (default lab_depth)
  local t0 t1 pids=()
  local scenario=${2:-$ROOT/scenarios/lab_depth.yaml}
  t0=$(now)
  for site in console onboard simulator; do
    "$DEVRE" node --scenario "$scenario" --site "$site" --clock lockstep --duration "$1" \
      --domain "$DOMAIN" >"$OUT/$site.log" 2>&1 &
    pids+=($!)
  done
  for p in "${pids[@]}"; do wait "$p" || { cat "$OUT"/*.log >&2; exit 1; }; done
  t1=$(now)
  echo "$(echo "$t1 - $t0" | bc -l) $(tick_loop "$OUT/simulator.log")"
}

report() {  # $1 = name, $2 = function
  local base runs full ticks
  base=$(for _ in $(seq "$REPS"); do "$2" 0.02; done | cut -d' ' -f1 | median)
  runs=$(for _ in $(seq "$REPS"); do "$2" 160; done)
  full=$(echo "$runs" | cut -d' ' -f1 | median)
  ticks=$(echo "$runs" | cut -d' ' -f2 | median)
  printf '%-26s whole command %5.2f s (%4.0fx)   tick loop %5.3f s (%4.0fx)   baseline 0.02 s run %5.2f s\n' \
    "$1" "$full" "$(echo "160 / $full" | bc -l)" "$ticks" "$(echo "160 / $ticks" | bc -l)" "$base"
}

echo "bench_lockstep: median of $REPS runs each, $(nproc) cores, load $(cut -d' ' -f1 /proc/loadavg)"
report "virtual_depth, 1 process" one_process
grep -E "us/step" "$OUT/run.log" | sed 's/^.*info/  /' | head -4
report "lab_depth, 3 processes" three_sites
# What the surface site's recorder costs: the same three sites without it (every topic it reads
# is another remote reader of every writer).
sed -e '/^  recorder:/,/^    output:/d' -e 's/components: \[depth_log, recorder\]/components: [depth_log]/' \
  -e "s#vehicles/garbi.yaml#$ROOT/scenarios/vehicles/garbi.yaml#" "$ROOT/scenarios/lab_depth.yaml" >"$OUT/lab_depth_unrecorded.yaml"
grep -q recorder "$OUT/lab_depth_unrecorded.yaml" && { echo "bench_lockstep: could not take the recorder out of lab_depth" >&2; exit 1; }
unrecorded() { three_sites "$1" "$OUT/lab_depth_unrecorded.yaml"; }
report "lab_depth without recorder" unrecorded
