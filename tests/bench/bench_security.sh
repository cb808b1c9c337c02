#!/usr/bin/env bash
# What DDS-Security costs (issue: security), secured (every topic encrypted) and signed (devre
# security init --protect sign: the commands and safety topics encrypted, the others signed)
# against plain in the same run, alternating REPS times so that all see the same machine: medians of
#   discovery  experiment 2 (scenarios/virtual_dock.yaml, 15 participants in one process) in
#              lockstep: from "starting N components" to "site(s) matched; clock starts" [s]
#   lockstep   experiment 1 over three processes (scenarios/lab_depth.yaml, three `devre node`):
#              the tick loop's factor over real time, and the whole commands' wall time
#   latency    a sensor sample to the propellers (bench_latency, one process, step: data): p50, p99
# Not a test: docs/BENCHMARKS.md ("Security") records its figures.
#
#   tests/bench/bench_security.sh [BUILD_DIR] [REPS]      (defaults: build, 5)
set -euo pipefail
cd "$(dirname "$0")/../.."
ROOT=$(pwd)
BUILD=$(cd "${1:-build}" && pwd)
REPS=${2:-5}
DEVRE="$BUILD/bin/devre"
LATENCY="$BUILD/tests/bench/bench_latency"
DOMAIN=${DEVRE_BENCH_DOMAIN:-202}
[ -x "$DEVRE" ] || { echo "bench_security: no $DEVRE (build first)" >&2; exit 2; }
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
cd "$OUT"
KEYS="$OUT/keys"            # devre security init: every topic encrypted
SIGNED="$OUT/signed-keys"   # --protect sign: the commands and safety topics encrypted, the others signed
"$DEVRE" security init "$KEYS" >/dev/null
"$DEVRE" security init "$SIGNED" --protect sign >/dev/null
for k in "$KEYS" "$SIGNED"; do
  for s in scenarios/virtual_dock.yaml scenarios/lab_depth.yaml tests/bench/latency_chain.yaml; do
    "$DEVRE" security add "$k" --scenario "$ROOT/$s" >/dev/null
  done
done

median() { sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }
now() { date +%s.%N; }
secs() { date -d "$1" +%s.%N; }  # "HH:MM:SS.mmm" today -> seconds

# $1: plain|secured|signed -> the options of devre for it
mode() {
  case "$1" in
    secured) echo "--keystore $KEYS" ;;
    signed) echo "--keystore $SIGNED" ;;
    *) echo "--security off" ;;
  esac
}

discovery() {  # $1 = mode
  # shellcheck disable=SC2046
  "$DEVRE" run "$ROOT/scenarios/virtual_dock.yaml" --clock lockstep --duration 0.02 --domain "$DOMAIN" $(mode "$1") \
    >"$OUT/dock.log" 2>&1 || { cat "$OUT/dock.log" >&2; exit 1; }
  local start matched
  start=$(grep -m1 "starting .* components" "$OUT/dock.log" | cut -d' ' -f1)
  matched=$(grep -m1 "site(s) matched; clock starts" "$OUT/dock.log" | cut -d' ' -f1)
  echo "$(secs "$matched") - $(secs "$start")" | bc -l
}

three_sites() {  # $1 = mode -> "whole_s tick_s"
  local t0 t1 pids=()
  t0=$(now)
  for site in console onboard simulator; do
    # shellcheck disable=SC2046
    "$DEVRE" node --scenario "$ROOT/scenarios/lab_depth.yaml" --site "$site" --clock lockstep --duration 160 \
      --domain "$DOMAIN" $(mode "$1") >"$OUT/$site.log" 2>&1 &
    pids+=($!)
  done
  for p in "${pids[@]}"; do wait "$p" || { cat "$OUT"/*.log >&2; exit 1; }; done
  t1=$(now)
  echo "$(echo "$t1 - $t0" | bc -l) $(grep -ho "[0-9.]* s of wall time for the ticks" "$OUT/simulator.log" | cut -d' ' -f1)"
}

latency() {  # $1 = mode -> "p50 p99" [us] of DEVRE's chain in one process
  local extra=()
  [ "$1" = secured ] && extra=(--keystore "$KEYS")
  [ "$1" = signed ] && extra=(--keystore "$SIGNED")
  "$LATENCY" "${extra[@]}" --samples 2000 --benchmark_filter='one_process/step_data' \
    --benchmark_out="$OUT/latency.json" --benchmark_out_format=json >"$OUT/latency.log" 2>&1 ||
    { cat "$OUT/latency.log" >&2; exit 1; }
  python3 -c 'import json,sys; b=json.load(open(sys.argv[1]))["benchmarks"][0]; print(b["p50_us"], b["p99_us"], b["bare_p50_us"])' \
    "$OUT/latency.json"
}

echo "bench_security: $REPS alternating runs each, $(nproc) cores, load $(cut -d' ' -f1 /proc/loadavg)"
for m in plain secured signed; do : >"$OUT/disc.$m"; : >"$OUT/lock.$m"; : >"$OUT/lat.$m"; done
for i in $(seq "$REPS"); do
  for m in plain secured signed; do
    discovery "$m" >>"$OUT/disc.$m"
    three_sites "$m" >>"$OUT/lock.$m"
    [ -x "$LATENCY" ] && latency "$m" >>"$OUT/lat.$m"
  done
  echo "  round $i of $REPS done" >&2
done
for m in plain secured signed; do
  d=$(median <"$OUT/disc.$m")
  whole=$(cut -d' ' -f1 "$OUT/lock.$m" | median)
  ticks=$(cut -d' ' -f2 "$OUT/lock.$m" | median)
  printf '%-8s discovery of experiment 2 %5.2f s   experiment 1 over 3 processes: tick loop %5.2f s (%4.0fx), whole %5.2f s' \
    "$m" "$d" "$ticks" "$(echo "160 / $ticks" | bc -l)" "$whole"
  if [ -s "$OUT/lat.$m" ]; then
    printf '   latency p50 %4.0f us p99 %4.0f us (bare plain p50 %4.0f us)' \
      "$(cut -d' ' -f1 "$OUT/lat.$m" | median)" "$(cut -d' ' -f2 "$OUT/lat.$m" | median)" "$(cut -d' ' -f3 "$OUT/lat.$m" | median)"
  fi
  echo
done
