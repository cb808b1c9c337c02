#!/usr/bin/env bash
# Build time of the devre executable from a fresh clone (issue: install and ship), in variants
# built one after another on the same machine, so that each is compared with the baseline of the
# same run. Each variant: a clone of HEAD, configure (tests off), then the devre executable and the
# console's page at -j JOBS; the wall time of each step and the compile's CPU time (user + sys)
# from GNU time. Not a test: docs/BENCHMARKS.md records its figures.
#
#   tests/bench/bench_build.sh [VARIANT...]     (default: baseline current)
#     baseline   no unity build, full debug information (-g): the build before this issue
#     g1         no unity build, line tables only (-g1)
#     current    the project's defaults (unity build, -g1)
#     clang      the defaults, compiled by clang instead of GCC
#     ninja      the defaults, built by Ninja instead of Make (package ninja-build)
#     at:REV     the defaults, at revision REV (one change against its parent: at:HEAD~1 at:HEAD)
# Environment: JOBS (default: the number of cores).
set -euo pipefail
cd "$(dirname "$0")/../.."
ROOT=$(pwd)
JOBS=${JOBS:-$(nproc)}
[ $# -gt 0 ] || set -- baseline current
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT

flags() {
  case "$1" in
    baseline) echo "-DCMAKE_UNITY_BUILD=OFF -DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2\ -g\ -DNDEBUG" ;;
    g1) echo "-DCMAKE_UNITY_BUILD=OFF" ;;
    current) echo "" ;;
    clang) echo "-DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++" ;;
    ninja) echo "-G Ninja" ;;
    at:*) echo "" ;;
    *) echo "bench_build: unknown variant '$1' (baseline, g1, current, clang, ninja, at:REV)" >&2; exit 2 ;;
  esac
}

printf "%-10s %12s %10s %14s\n" variant configure_s build_s build_cpu_s
for v in "$@"; do
  f=$(flags "$v")
  rm -rf "$WORK/src"
  git clone -q "$ROOT" "$WORK/src"
  case "$v" in at:*) git -C "$WORK/src" checkout -q "$(git -C "$ROOT" rev-parse "${v#at:}")" ;; esac
  # The console's page needs its npm packages: the ones of this checkout, not downloaded again.
  [ -d "$ROOT/bridge/web/console/node_modules" ] && ln -s "$ROOT/bridge/web/console/node_modules" "$WORK/src/bridge/web/console/node_modules"
  /usr/bin/time -f "%e" -o "$WORK/t_cfg" sh -c "cmake -S '$WORK/src' -B '$WORK/src/build' -DDEVRE_BUILD_TESTS=OFF $f >/dev/null"
  /usr/bin/time -f "%e %U %S" -o "$WORK/t_build" cmake --build "$WORK/src/build" -j "$JOBS" --target devre devre_console_page >"$WORK/log" 2>&1 ||
    { tail -30 "$WORK/log" >&2; exit 1; }
  read -r wall user sys <"$WORK/t_build"
  printf "%-10s %12s %10s %14s\n" "$v" "$(cat "$WORK/t_cfg")" "$wall" "$(echo "$user + $sys" | bc)"
done
