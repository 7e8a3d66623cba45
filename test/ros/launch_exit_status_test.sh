#!/bin/bash
# SPDX-License-Identifier: MIT
# A fatal start-up error is an exit status: every node exits 1 with a [FATAL] line naming the
# file and the key, and scripts/soilbin_launch passes a required node's status on through
# launch files (roslaunch itself exits 0 then: ros/ros_comm#919), while a launch that starts
# well and is stopped with Ctrl-C exits 0.
#   launch_exit_status_test.sh DEVEL_ENV_SH BUILD_DIR
set -uo pipefail
ENV_SH="$1"; BUILD="$2"
SRC="$(cd "$(dirname "$0")/../.." && pwd)"
BIN="$BUILD/devel/lib/soilbin_twin"
WORK="$BUILD/test_launch_exit_status"
rm -rf "$WORK"; mkdir -p "$WORK"
command -v roscore > /dev/null || { echo "SKIP: roscore not installed"; exit 77; }
PORT=$((12600 + RANDOM % 400))
export ROS_MASTER_URI="http://127.0.0.1:$PORT" ROS_IP=127.0.0.1 ROS_HOME="$WORK/ros_home"
PIDS=()
cleanup() { for p in "${PIDS[@]}"; do kill -INT "$p" 2> /dev/null; done; wait 2> /dev/null; }
trap cleanup EXIT
ok=1
fail() { echo "FAIL: $*"; ok=0; }

printf 'cart_driver:\n  start_timeout_s: 1.0\n  start_timeout_s: 2.0\n' > "$WORK/cart_driver_duplicate.yaml"
sed 's/^  stale_after_s: 0.5 /  stale_after_s: .inf /' "$SRC/config/imu_driver.yaml" > "$WORK/imu_driver_inf.yaml"
grep -q "stale_after_s: .inf" "$WORK/imu_driver_inf.yaml" || fail "could not write the .inf fixture"
printf 'fusion:\n  max_motion_s: 10.0\n  max_motion_s: 5.0\n' > "$WORK/fusion_duplicate.yaml"

"$ENV_SH" roscore -p "$PORT" > "$WORK/roscore.log" 2>&1 &
PIDS+=($!)
for i in $(seq 1 80); do "$ENV_SH" rosparam list > /dev/null 2>&1 && break; sleep 0.25; done

# node NAME "EXPECTED TEXT" EXE ARGS...: the node exits 1 by itself with [FATAL] and the text.
node() {
  local name="$1" text="$2"
  shift 2
  timeout -s INT 60 "$ENV_SH" "$@" > "$WORK/$name.log" 2>&1
  local rc=$?
  if [ $rc -ne 1 ]; then fail "$name: exit status $rc, not 1"; return; fi
  grep -q "\[FATAL\].*$text" "$WORK/$name.log" || { fail "$name: no [FATAL] line naming '$text'"; tail -3 "$WORK/$name.log"; return; }
  echo "ok: $name: exit 1: $(grep -m1 '\[FATAL\]' "$WORK/$name.log")"
}
DAQ="_daq_config:=$SRC/config/daq.yaml"
node cart_driver "cart_driver_duplicate.yaml: key 'cart_driver.start_timeout_s' appears twice" \
  "$BIN/cart_driver_node" __name:=cart_driver "$DAQ" _node_config:="$WORK/cart_driver_duplicate.yaml"
node imu_driver "imu_driver_inf.yaml: key 'imu_driver.stale_after_s' = '.inf' is not a finite number" \
  "$BIN/imu_driver_node" __name:=imu_driver "$DAQ" _node_config:="$WORK/imu_driver_inf.yaml"
node gauge_driver "parameter '/gauge_driver/gauge' = 'plough' is not a gauge" \
  "$BIN/gauge_driver_node" __name:=gauge_driver _gauge:=plough "$DAQ" _node_config:="$SRC/config/gauge_driver.yaml"
node fusion "fusion_duplicate.yaml: key 'fusion.max_motion_s' appears twice" \
  "$BIN/fusion_node" __name:=fusion _config:="$WORK/fusion_duplicate.yaml"
node pass_recorder "parameter '/pass_recorder/output_dir' is required" "$BIN/pass_recorder_node" __name:=pass_recorder
node truth_publisher "no_such_truth.yaml" "$BIN/truth_publisher_node" __name:=truth_publisher _truth:="$WORK/no_such_truth.yaml"

# launch NAME EXPECTED_STATUS "EXPECTED TEXT" PKG FILE ARGS...: scripts/soilbin_launch ends by itself.
launch() {
  local name="$1" want="$2" text="$3"
  shift 3
  timeout -s INT 120 "$ENV_SH" "$SRC/scripts/soilbin_launch" "$@" > "$WORK/$name.log" 2>&1
  local rc=$?
  if [ $rc -ne "$want" ]; then fail "$name: soilbin_launch exit status $rc, not $want"; tail -5 "$WORK/$name.log"; return; fi
  grep -q "$text" "$WORK/$name.log" || { fail "$name: no line naming '$text'"; tail -5 "$WORK/$name.log"; return; }
  timeout -s INT 120 "$ENV_SH" roslaunch "$@" > "$WORK/$name.plain.log" 2>&1
  echo "ok: $name: soilbin_launch exit $rc ($(grep -m1 "$text" "$WORK/$name.log")); plain roslaunch exit $?"
}
launch record_bad_fusion 1 "soilbin_launch: required node \[pass_recorder-[0-9]*\] exited with status 1" \
  soilbin_twin record.launch bag_dir:="$WORK/bags" fusion_config:="$WORK/fusion_duplicate.yaml"
if [ -x "$BIN/twin_node" ]; then
  launch twin_no_bag 1 "soilbin_launch: required node \[twin-[0-9]*\] exited with status 1" \
    soilbin_twin twin.launch bag:="$WORK/no_such.bag" rviz:=false
else
  echo "note: twin_node is not built; twin.launch not tried"
fi

# A launch that starts well: running until Ctrl-C, then exit 0.
"$ENV_SH" "$SRC/scripts/soilbin_launch" soilbin_twin record.launch bag_dir:="$WORK/bags" > "$WORK/record_good.log" 2>&1 &
LP=$!
# (a deadline, not a count of tries: a loaded machine takes long to start roscore and the node)
DEADLINE=$((SECONDS + 120))
# One answer decides (a second query of the master could fail on its own).
started=0
while [ $SECONDS -lt $DEADLINE ]; do
  "$ENV_SH" rosnode list 2> /dev/null | grep -q /pass_recorder && { started=1; break; }
  sleep 0.5
done
[ $started -eq 1 ] || fail "record.launch did not start the recorder within 120 s"
kill -INT $LP
wait $LP
rc=$?
[ $rc -eq 0 ] && echo "ok: record_good: stopped with SIGINT, exit 0" || fail "record_good: exit status $rc after SIGINT"

[ $ok -eq 1 ] || exit 1
echo "PASS"
