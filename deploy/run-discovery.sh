#!/usr/bin/env bash
# Starts a Fast DDS discovery server (fastdds-tools) for a lab whose network carries no multicast:
#   deploy/run-discovery.sh 0 192.168.1.20      # the primary, on the simulator computer
#   deploy/run-discovery.sh 1 192.168.1.30      # a backup, on the surface computer
# Every site then runs with ROS_DISCOVERY_SERVER listing the servers in the order of their ids,
# separated by ';' (here "192.168.1.20:11811;192.168.1.30:11811"): each participant is a client
# of every server listed, so discovery goes on while any one of them is up. docs/LAB.md.
# Arguments: ID (0-based position in ROS_DISCOVERY_SERVER), ADDRESS to listen on, [PORT] (11811).
set -euo pipefail
usage() { sed -n '2,9p' "$0" | sed 's/^# \{0,1\}//'; }
case "${1:-}" in -h|--help) usage; exit 0 ;; esac
if [ $# -lt 2 ] || [ $# -gt 3 ]; then usage >&2; exit 2; fi
command -v fast-discovery-server >/dev/null || { echo "run-discovery: fast-discovery-server not found (apt install fastdds-tools)" >&2; exit 1; }
# The server itself (what `fastdds discovery` starts), so that stopping this process stops it.
exec fast-discovery-server -i "$1" -l "$2" -p "${3:-11811}"
