#!/usr/bin/env bash
# DEVRE set-up on Debian 12: installs what is missing, builds, then runs the main job or the tests.
#
#   deploy/setup.sh main    what devre needs, build devre, install it, run the main job (the
#                           embedded default: every component on this machine, virtual mode)
#   deploy/setup.sh test    everything, build all (tests, benchmarks), install devre, run the tests
#   deploy/setup.sh build   what devre needs, build devre, install it
#   deploy/setup.sh deps    install every package only
#
# devre is installed with `cmake --install` under PREFIX (/usr/local as root, else ~/.local), so
# `devre` is on the PATH. Idempotent: packages already installed and an up-to-date build cost a
# few seconds. Environment: BUILD_DIR (default build), JOBS (default: number of cores), PREFIX.
set -euo pipefail

cd "$(dirname "$0")/.."
ROOT=$(pwd)
BUILD_DIR=${BUILD_DIR:-build}
JOBS=${JOBS:-$(nproc)}
MODE=${1:-}

# Debian 12 packages. The main job needs only what builds and runs the devre executable; the
# tests add the rest (a browser, a second compiler, a one-node Slurm, ...).
MAIN_PACKAGES=(
  build-essential cmake pkg-config git
  libfastrtps-dev libfastcdr-dev fastddsgen default-jre-headless   # fastddsgen (Java): the IDL's C++ types
  libeigen3-dev libopencv-core-dev libopencv-imgproc-dev libpng-dev libzstd-dev liblz4-dev zlib1g-dev
  libyaml-cpp-dev libspdlog-dev libcli11-dev nlohmann-json3-dev libfuzzylite-dev
  libboost-dev                        # Beast and Asio: the web bridge (bridge/web)
  libssl-dev                          # the keystore (devre security) and the console's TLS
)
TEST_PACKAGES=(
  bc time                             # the benchmark scripts (tests/bench)
  fastdds-tools                       # the discovery server of the lab tests
  libgtest-dev libgmock-dev libbenchmark-dev
  chromium                            # the console's browser tests (Playwright drives it headless)
  iproute2 util-linux                 # the three-host test: ip netns, unshare, nsenter
  clang libclang-rt-14-dev            # the parsers' libFuzzer targets (tests/fuzz)
  slurmctld slurmd slurm-client munge # devre batch --slurm against a one-node Slurm (tests/campaign/slurm_test)
  dpkg-dev                            # deploy/package.sh: dpkg-shlibdeps (tests/package)
  systemd                             # systemd-analyze verify of the package's units (tests/package)
  openssl                             # a self-signed certificate for the console's TLS test (tests/web)
)

# Node.js and npm: the console's page and its bundler (bridge/web/console, for every build), the
# independent reader of the recorder's files (tests/mcap_js), the bridge's and the console's tests
# (tests/web: the Foxglove WebSocket client, Playwright). Debian's nodejs and npm unless a Node.js
# with its own npm is installed.
MAIN_NPM_DIRS=(bridge/web/console)
TEST_NPM_DIRS=(tests/mcap_js tests/web)

usage() {
  sed -n "2,13p" "$0" | sed "s/^# \{0,1\}//"
}

install_packages() {  # PACKAGE...
  local missing=()
  for p in "$@"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
      missing+=("$p")
    fi
  done
  if [ ${#missing[@]} -eq 0 ]; then
    echo "setup: all $# Debian packages present"
    return
  fi
  echo "setup: installing ${#missing[@]} Debian packages: ${missing[*]}"
  if [ "$(id -u)" -ne 0 ]; then
    echo "setup: installing packages needs root (run as root, or: sudo $0 $MODE)" >&2
    exit 1
  fi
  apt-get update -q
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
}

# Large samples (a local map, a recording's 1 MiB messages) cross the local transport as 64 KB
# UDP fragments; the kernel's default 208 KiB socket buffers drop them under load (bench_recorder:
# 30% of 1 MiB samples at 100/s arrive). The QoS profiles ask for 4 MiB; the kernel grants up
# to net.core.rmem_max / wmem_max.
raise_socket_buffers() {
  local want=4194304
  for key in net.core.rmem_max net.core.wmem_max; do
    local have
    have=$(sysctl -n "$key" 2>/dev/null || echo 0)
    if [ "$have" -lt "$want" ]; then
      if [ "$(id -u)" -eq 0 ] && sysctl -q -w "$key=$want" 2>/dev/null; then
        echo "setup: $key raised from $have to $want (socket buffers for large samples)"
      else
        echo "setup: warning: $key is $have; large samples may be dropped (as root: sysctl -w $key=$want)" >&2
      fi
    fi
  done
}

install_node() {  # DIR...
  if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
    echo "setup: installing Node.js and npm (Debian packages)"
    if [ "$(id -u)" -ne 0 ]; then
      echo "setup: installing packages needs root (run as root, or: sudo $0 $MODE)" >&2
      exit 1
    fi
    apt-get update -q
    local want=()
    command -v node >/dev/null || want+=(nodejs)
    command -v npm >/dev/null || want+=(npm)
    DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${want[@]}"
  fi
  for d in "$@"; do
    # npm ci installs exactly the lock file; skipped when node_modules is newer than the lock.
    if [ ! "$d/node_modules/.package-lock.json" -nt "$d/package-lock.json" ]; then
      echo "setup: npm ci in $d"
      (cd "$d" && npm ci --no-audit --no-fund --loglevel=error)
    fi
  done
}

configure() {  # ON|OFF: the tests and benchmarks
  cmake -S "$ROOT" -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDEVRE_BUILD_TESTS="$1" >/dev/null
}

# The main job does not need the console's page: where Node.js and npm are not installed, `main`
# builds devre without it rather than install Debian's npm (387 packages, a minute on a bare
# Debian 12); `build`, `test` and `deps` install them.
page_if_node() {
  if command -v node >/dev/null && command -v npm >/dev/null; then
    install_node "${MAIN_NPM_DIRS[@]}"
  else
    echo "setup: no Node.js and npm here: devre is built without the console's page (deploy/setup.sh build installs them and builds it)"
  fi
}

build_main() {
  # Only what the main job runs: the devre executable, its libraries and the console's page. A
  # build configured with the tests keeps them (its packages are there); a new one goes without.
  if [ -f "$BUILD_DIR/CMakeCache.txt" ]; then cmake -S "$ROOT" -B "$BUILD_DIR" >/dev/null; else configure OFF; fi
  echo "setup: building devre in $BUILD_DIR with $JOBS jobs"
  cmake --build "$BUILD_DIR" -j "$JOBS" --target devre devre_console_page
}

build_all() {
  configure ON
  echo "setup: building devre, the tests and the benchmarks in $BUILD_DIR with $JOBS jobs"
  cmake --build "$BUILD_DIR" -j "$JOBS"
}

install_devre() {
  # devre on the PATH: PREFIX/bin/devre and its data under PREFIX/share/devre (stripped; the build
  # tree's bin/devre keeps its debug information). PREFIX: /usr/local as root, else ~/.local.
  local prefix=${PREFIX:-}
  if [ -z "$prefix" ]; then
    if [ "$(id -u)" -eq 0 ]; then prefix=/usr/local; else prefix=$HOME/.local; fi
  fi
  cmake --install "$BUILD_DIR" --prefix "$prefix" --strip >/dev/null
  echo "setup: installed $("$prefix/bin/devre" --version) as $prefix/bin/devre"
  case ":$PATH:" in *":$prefix/bin:"*) ;; *) echo "setup: note: $prefix/bin is not on your PATH" >&2 ;; esac
  DEVRE="$prefix/bin/devre"
}

main_job() {
  # The embedded default: every component on this machine, virtual mode, both of the paper's
  # experiments in lockstep (a couple of seconds of wall time each; `devre run SCENARIO` alone runs
  # one in real time). Experiment 1 alternates the depths 1, 3, 4 m (160 s of scenario time) and
  # leaves out/virtual_depth/depth.png (Fig. 7b); experiment 2 runs the dock mission (about 100 s)
  # and leaves out/virtual_dock/fig7c.png (Fig. 7c).
  "$DEVRE" check scenarios/*.yaml
  "$DEVRE" run scenarios/virtual_depth.yaml --clock lockstep
  echo "setup: experiment 1: figure and data in $ROOT/out/virtual_depth/ (depth.png, depth.csv, experiment1.mcap)"
  "$DEVRE" run scenarios/virtual_dock.yaml --clock lockstep
  echo "setup: experiment 2: figure and data in $ROOT/out/virtual_dock/ (fig7c.png, local_map.png, track.csv, events.csv)"
}

run_tests() {
  ctest --test-dir "$BUILD_DIR" -j 2 --output-on-failure
}

case "${1:-}" in
  main) install_packages "${MAIN_PACKAGES[@]}"; raise_socket_buffers; page_if_node
        build_main; install_devre; main_job ;;
  test) install_packages "${MAIN_PACKAGES[@]}" "${TEST_PACKAGES[@]}"; raise_socket_buffers
        install_node "${MAIN_NPM_DIRS[@]}" "${TEST_NPM_DIRS[@]}"; build_all; install_devre; run_tests ;;
  deps) install_packages "${MAIN_PACKAGES[@]}" "${TEST_PACKAGES[@]}"; raise_socket_buffers
        install_node "${MAIN_NPM_DIRS[@]}" "${TEST_NPM_DIRS[@]}" ;;
  build) install_packages "${MAIN_PACKAGES[@]}"; install_node "${MAIN_NPM_DIRS[@]}"; build_main; install_devre ;;
  -h|--help|help) usage ;;
  *) usage >&2; exit 2 ;;
esac
