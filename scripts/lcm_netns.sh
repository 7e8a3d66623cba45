#!/bin/bash
# SPDX-License-Identifier: MIT
# Run a command in a private network namespace whose loopback carries multicast, so
# LCM's default URL (udpm://239.255.76.67:7667?ttl=0) works and no packet can leave
# this host (docs/ROS-DEBIAN.md §9). Needs root (or sudo). Everything the command starts —
# roscore, the drivers, the virtual bin — lives in the namespace and talks over its lo.
#   scripts/lcm_netns.sh COMMAND [ARGS...]
# Exit status: the command's; 77 when no namespace can be made (tests report "skipped").
set -euo pipefail
if [ $# -eq 0 ]; then echo "usage: $0 COMMAND [ARGS...]" >&2; exit 2; fi
SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if sudo -n true 2>/dev/null; then SUDO="sudo -n"; else
    echo "lcm_netns: needs root or passwordless sudo to create a network namespace" >&2; exit 77
  fi
fi
if ! command -v ip >/dev/null; then echo "lcm_netns: 'ip' (iproute2) is not installed" >&2; exit 77; fi
NS="soilbin_$$_$RANDOM"
if ! $SUDO ip netns add "$NS" 2>/dev/null; then
  echo "lcm_netns: cannot create network namespace (no CAP_SYS_ADMIN?)" >&2; exit 77
fi
cleanup() { $SUDO ip netns delete "$NS" 2>/dev/null || true; }
trap cleanup EXIT
$SUDO ip netns exec "$NS" ip link set lo up
$SUDO ip netns exec "$NS" ip link set lo multicast on
$SUDO ip netns exec "$NS" ip route add 224.0.0.0/4 dev lo
set +e
if [ -n "$SUDO" ]; then
  $SUDO ip netns exec "$NS" sudo -n -E -u "$(id -un)" env "PATH=$PATH" "$@"
else
  ip netns exec "$NS" "$@"
fi
rc=$?
exit $rc
