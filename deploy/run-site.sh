#!/usr/bin/env bash
# Starts the DEVRE components that a scenario deploys on one site of a lab, e.g. on the onboard
# computer:   deploy/run-site.sh scenarios/lab_depth.yaml onboard
#
# Every machine of the lab runs this with its own site name; the scenario's deploy.sites section
# says which components each site hosts. The participants use the lab network profile (UDP and,
# within the machine, shared memory; multicast discovery). Where multicast does not pass, set
# ROS_DISCOVERY_SERVER=IP:PORT[;IP:PORT] (servers: deploy/run-discovery.sh). docs/LAB.md.
# Environment: DEVRE (the devre executable, default build/bin/devre), DEVRE_DOMAIN_ID,
# DEVRE_INTERFACE (the address(es) of the lab network's interface, on a machine with several),
# ROS_DISCOVERY_SERVER, DEVRE_PEERS (initial peers: every machine's address, comma-separated).
set -euo pipefail
usage() { sed -n '2,11p' "$0" | sed 's/^# \{0,1\}//'; }
case "${1:-}" in -h|--help) usage; exit 0 ;; esac
if [ $# -ne 2 ]; then usage >&2; exit 2; fi
cd "$(dirname "$0")/.."
DEVRE=${DEVRE:-build/bin/devre}
"$DEVRE" check --quiet "$1"
exec env DEVRE_NETWORK=${DEVRE_NETWORK:-lab} "$DEVRE" node --scenario "$1" --site "$2"
