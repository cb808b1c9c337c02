#!/usr/bin/env bash
# Campaign throughput (issue: test campaigns): scenarios/campaigns/exp1_robustness.yaml (experiment 1
# x RUNS, 160 s of scenario time each; --jobs workers, each running its runs one after another on
# the participants it keeps) with --jobs 1 and --jobs 2, in aggregate times real time,
# against the baseline measured in the same run: one `devre run scenarios/virtual_depth.yaml
# --clock lockstep` (median of REPS), split into what every run pays whatever its length (the same
# command for 0.02 s of scenario time: process start, participants, discovery, matching, shutdown)
# and its tick loop; with each command's user and system CPU time, which say what bounds it. Not a
# test: docs/BENCHMARKS.md records its figures.
#
#   tests/bench/bench_campaign.sh [BUILD_DIR] [RUNS] [REPS]      (defaults: build, 100, 5)
set -euo pipefail
cd "$(dirname "$0")/../.."
ROOT=$(pwd)
BUILD=${1:-build}
RUNS=${2:-100}
REPS=${3:-5}
DEVRE="$ROOT/$BUILD/bin/devre"
DOMAIN=${DEVRE_BENCH_DOMAIN:-201}
[ -x "$DEVRE" ] || { echo "bench_campaign: no $DEVRE (build first)" >&2; exit 2; }
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
cd "$OUT"

median() { sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }
# wall user sys of a command, from GNU time (exit 1 is a campaign with failed runs: a figure too).
timed() {
  local rc=0
  /usr/bin/time -f "%e %U %S" -o "$OUT/time" "$@" >"$OUT/log" 2>&1 || rc=$?
  [ "$rc" -le 1 ] || { cat "$OUT/log" >&2; exit 1; }
  tail -1 "$OUT/time"
}

for d in 160 0.02; do
  : >"$OUT/one-$d"
  for _ in $(seq "$REPS"); do
    timed "$DEVRE" run "$ROOT/scenarios/virtual_depth.yaml" --clock lockstep --duration "$d" --domain "$DOMAIN" >>"$OUT/one-$d"
  done
done
wall=$(cut -d' ' -f1 "$OUT/one-160" | median)
fixed=$(cut -d' ' -f1 "$OUT/one-0.02" | median)
user=$(cut -d' ' -f2 "$OUT/one-160" | median)
sys=$(cut -d' ' -f3 "$OUT/one-160" | median)
printf "one run (baseline):     %6.2f s wall (%4.0fx real time), %.2f s user, %.2f s sys; of it %.2f s start-up and shutdown, %.2f s ticks\n" \
  "$wall" "$(echo "160 / $wall" | bc -l)" "$user" "$sys" "$fixed" "$(echo "$wall - $fixed" | bc -l)"
for jobs in 1 2; do
  read -r w u s < <(timed "$DEVRE" batch "$ROOT/scenarios/campaigns/exp1_robustness.yaml" --runs "$RUNS" --jobs "$jobs" \
    --out "$OUT/c$jobs" --domain "$DOMAIN")
  printf "campaign, --jobs %d:      %6.2f s wall for %d runs (%4.0fx real time in aggregate, %.2f s a run), %.1f s user, %.1f s sys\n" \
    "$jobs" "$w" "$RUNS" "$(echo "160 * $RUNS / $w" | bc -l)" "$(echo "$w / $RUNS" | bc -l)" "$u" "$s"
done
