#!/bin/bash
# SPDX-License-Identifier: MIT
# The measurement chain for a set of passes: roscore, the virtual bin playing TRUTH through
# LCM to the drivers (virtual_bin.launch), the pass recorder (record.launch, one bag per
# pass in BAG_DIR), then each pass commanded with run_pass; everything stopped at the end.
#   scripts/record_passes.sh BUILD_DIR TRUTH.yaml BAG_DIR LOG_DIR "RUN_PASS ARGS" ["RUN_PASS ARGS"...]
# A pass written "!ARGS" is a command that must be refused (the run fails if it is not).
# Runs itself inside scripts/lcm_netns.sh (LCM multicast stays in a private namespace).
set -euo pipefail
cd "$(dirname "$0")/.."
if [ $# -lt 5 ]; then
  echo "usage: $0 BUILD_DIR TRUTH.yaml BAG_DIR LOG_DIR \"RUN_PASS ARGS\"..." >&2; exit 2
fi
if [ "${SOILBIN_IN_NETNS:-}" != 1 ]; then
  exec env SOILBIN_IN_NETNS=1 scripts/lcm_netns.sh bash "$0" "$@"
fi
BUILD="$1"; TRUTH="$(realpath "$2")"; BAG_DIR="$3"; LOG="$4"; shift 4
[ -f "$TRUTH" ] || { echo "record_passes: truth run '$TRUTH' does not exist" >&2; exit 2; }
mkdir -p "$BAG_DIR" "$LOG"
BAG_ABS="$(cd "$BAG_DIR" && pwd)"; LOG_ABS="$(cd "$LOG" && pwd)"
set +u; source "$BUILD/devel/setup.bash"; set -u
export ROS_HOME="$LOG_ABS/ros_home" ROS_MASTER_URI=http://127.0.0.1:11611
BIN="$BUILD/devel/lib/soilbin_twin"

roscore -p 11611 > "$LOG_ABS/roscore.log" 2>&1 &
CORE=$!
for i in $(seq 1 60); do rostopic list > /dev/null 2>&1 && break; sleep 0.5; done
roslaunch soilbin_twin virtual_bin.launch truth:="$TRUTH" > "$LOG_ABS/virtual_bin.log" 2>&1 &
VB=$!
roslaunch soilbin_twin record.launch bag_dir:="$BAG_ABS" > "$LOG_ABS/record.log" 2>&1 &
REC=$!
cleanup() {
  kill -INT $REC $VB 2>/dev/null || true; wait $REC $VB 2>/dev/null || true
  kill -INT $CORE 2>/dev/null || true; wait $CORE 2>/dev/null || true
}
trap cleanup EXIT
for i in $(seq 1 60); do
  if rosservice list 2>/dev/null | grep -q /cart/run_pass && rosnode list 2>/dev/null | grep -q pass_recorder; then break; fi
  sleep 0.5
done
sleep 2   # the tare window before the first pass
for pass in "$@"; do
  # shellcheck disable=SC2086  # the pass's arguments are split on purpose
  if [[ "$pass" == '!'* ]]; then
    echo "  run_pass ${pass#!}   (must be refused)"
    if "$BIN/run_pass" ${pass#!}; then echo "record_passes: '${pass#!}' was not refused" >&2; exit 1; fi
  else
    echo "  run_pass $pass"
    "$BIN/run_pass" $pass
    # the recorder keeps the bag open until the sensor has rested (fusion.pass_end, at most
    # max_wait_s after END): the next pass starts once it is closed
    for i in $(seq 1 300); do compgen -G "$BAG_ABS/*.bag.active" > /dev/null || break; sleep 0.1; done
  fi
  sleep 2
done
