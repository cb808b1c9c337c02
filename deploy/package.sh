#!/usr/bin/env bash
# Builds the Debian package of devre for the vehicle's computer (and any lab machine):
#   deploy/package.sh [--no-build] [OUT_DIR]   -> OUT_DIR/devre_<version>_amd64.deb (default: BUILD_DIR)
# from the build in BUILD_DIR (default build; configured and built here if needed: only the devre
# executable and the console's page; --no-build packages the build as it is). The package
# installs under /usr with its data in /usr/share/devre, the systemd units and
# /etc/devre/devre.env; its Depends are the runtime libraries devre links (dpkg-shlibdeps): no
# compiler, no -dev package, no Java, no browser.
# On a clean Debian 12:  apt-get install ./devre_<version>_amd64.deb      (docs/LAB.md)
# Environment: BUILD_DIR, JOBS (default: the number of cores).
set -euo pipefail
usage() { sed -n '2,10p' "$0" | sed 's/^# \{0,1\}//'; }
case "${1:-}" in -h|--help) usage; exit 0 ;; esac
NO_BUILD=0
if [ "${1:-}" = "--no-build" ]; then NO_BUILD=1; shift; fi
if [ $# -gt 1 ]; then usage >&2; exit 2; fi
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
JOBS=${JOBS:-$(nproc)}
OUT_DIR=$(realpath -m "${1:-$BUILD_DIR}")
command -v dpkg-shlibdeps >/dev/null || { echo "package: dpkg-shlibdeps not found (apt install dpkg-dev)" >&2; exit 1; }
if [ "$NO_BUILD" -eq 0 ]; then
  if [ ! -f "$BUILD_DIR/CMakeCache.txt" ]; then
    cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDEVRE_BUILD_TESTS=OFF >/dev/null
  fi
  cmake --build "$BUILD_DIR" -j "$JOBS" --target devre devre_console_page
fi
[ -x "$BUILD_DIR/bin/devre" ] || { echo "package: $BUILD_DIR/bin/devre is not built" >&2; exit 1; }
mkdir -p "$OUT_DIR"
log=$(cd "$BUILD_DIR" && cpack -G DEB -B "$OUT_DIR/_cpack" 2>&1) || { echo "$log" >&2; echo "package: cpack failed" >&2; exit 1; }
deb=$(ls -t "$OUT_DIR"/_cpack/devre_*_amd64.deb | head -1)
mv -f "$deb" "$OUT_DIR/"
rm -rf "$OUT_DIR/_cpack"
echo "package: $OUT_DIR/$(basename "$deb")"
dpkg-deb --field "$OUT_DIR/$(basename "$deb")" Package Version Architecture Depends | sed 's/^/package:   /'
