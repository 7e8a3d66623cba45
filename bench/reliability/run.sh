#!/bin/bash
# SPDX-License-Identifier: MIT
# Reliability benchmark: the hostile-but-realistic cases of the chain's fault campaign
# (issue 17) replayed as a new user would run them, with the README's commands, and tallied:
# tried / refused with a named cause / survived / unclear (refused without naming the cause) /
# lost (bad input accepted, a crash, or something recorded that the tools cannot use).
#   bench/reliability/run.sh [BUILD_DIR]   (5 to 8 minutes, 2 of them the DEM twin of the partial pass;
#                                           runs itself in scripts/lcm_netns.sh)
# Classes: config (YAML files of every loader), cli (the programs' command lines), live (the
# LCM link, the drivers and the recorder while a pass runs: DAQ killed and restarted, cart
# driver restarted, garbage packets, e-stop, a killed recorder, bad node configs, a fatal
# start-up error under scripts/soilbin_launch), bags (what the recorder leaves, damaged or
# partial, through `soilbin summary/fuse/twin/compare`). It prints figures and asserts nothing
# (docs/STYLE.md §2); the exit status is 0 unless it could not run.
set -uo pipefail
cd "$(dirname "$0")/../.."
SRC="$PWD"
BUILD="$(realpath "${1:-build}")"
if [ "${SOILBIN_IN_NETNS:-}" != 1 ]; then
  exec env SOILBIN_IN_NETNS=1 scripts/lcm_netns.sh bash "$0" "$@"
fi
BIN="$BUILD/devel/lib/soilbin_twin"
for exe in virtual_bin run_pass soilbin make_tool_meshes cart_driver_node pass_recorder_node; do
  [ -x "$BIN/$exe" ] || { echo "reliability: $BIN/$exe is not built (make build)" >&2; exit 2; }
done
WORK="$(mktemp -d /tmp/soilbin_reliability_XXXXXX)"
set +u; source "$BUILD/devel/setup.bash"; set -u
export ROS_HOME="$WORK/ros_home" ROS_MASTER_URI=http://127.0.0.1:11711
PIDS=()
cleanup() {
  for p in "${PIDS[@]}"; do kill -INT "$p" 2> /dev/null; done
  wait 2> /dev/null
}
trap cleanup EXIT

RESULTS=()
record() {  # CLASS CASE VERDICT DETAIL
  RESULTS+=("$1|$3")
  printf '%-6s %-58s %-15s %s\n' "$1" "$2" "$3" "$(printf '%s' "$4" | tr '\n' ' ' | cut -c1-150)"
}
# refused CLASS CASE CAUSE_REGEX CMD...: bad input; it must stop non-zero with a message naming
# the cause (file, key, value or option).
refused() {
  local cls="$1" name="$2" cause="$3"
  shift 3
  local out rc
  out="$(timeout 300 "$@" 2>&1)"
  rc=$?
  if [ $rc -eq 0 ]; then record "$cls" "$name" lost "accepted: exit 0"
  elif [ $rc -eq 124 ] || [ $rc -gt 128 ]; then record "$cls" "$name" lost "no answer or a crash (exit $rc)"
  elif printf '%s' "$out" | grep -qE -- "$cause"; then
    record "$cls" "$name" refused "$(printf '%s\n' "$out" | grep -m1 -E -- "$cause")"
  else record "$cls" "$name" unclear "exit $rc: $(printf '%s\n' "$out" | grep -v '^\s*$' | tail -1)"
  fi
}
# survives CLASS CASE CMD...: what was recorded must stay usable: exit 0.
survives() {
  local cls="$1" name="$2"
  shift 2
  local out rc
  out="$(timeout 600 "$@" 2>&1)"
  rc=$?
  if [ $rc -eq 0 ]; then record "$cls" "$name" survived "$(printf '%s\n' "$out" | grep -v '^\s*$' | head -2 | tail -1)"
  else record "$cls" "$name" lost "exit $rc: $(printf '%s\n' "$out" | grep -v '^\s*$' | tail -1)"
  fi
}
now() { date +%s.%N; }
since() { awk -v a="$1" -v b="$(now)" 'BEGIN { printf "%.2f", b - a }'; }

# ---------------------------------------------------------------------------------- config
C="$WORK/config"
mkdir -p "$C"
TRUTH="$SRC/config/truth/analytic_pass.yaml"
derive() {  # FROM TO SED_EXPRESSION: a shipped file changed by one sed expression (which must change it)
  sed "$3" "$1" > "$2"
  cmp -s "$1" "$2" && echo "reliability: '$3' changed nothing in $1" >&2
}
derive "$SRC/config/daq.yaml" "$C/daq_duplicate.yaml" 's/^  gauge_rate_hz: 100.0 /  gauge_rate_hz: 100.0\n  gauge_rate_hz: 50.0 /'
derive "$SRC/config/daq.yaml" "$C/daq_inf.yaml" 's/^  max_speed_mps: 1.0/  max_speed_mps: .inf/'
derive "$SRC/config/daq.yaml" "$C/daq_nan.yaml" 's/^  accel_noise_density_mps2_per_sqrt_hz: 1.47e-3/  accel_noise_density_mps2_per_sqrt_hz: .nan/'
derive "$SRC/config/daq.yaml" "$C/daq_range.yaml" 's/^  gauge_rate_hz: 100.0 /  gauge_rate_hz: 0.0 /'
derive "$SRC/config/daq.yaml" "$C/daq_type.yaml" 's/^  gauge_rate_hz: 100.0 /  gauge_rate_hz: fast /'
derive "$SRC/config/daq.yaml" "$C/daq_unknown.yaml" 's/^  gauge_rate_hz: 100.0 /  gauge_rate_hz: 100.0\n  gauge_rate: 100.0 /'
derive "$SRC/config/daq.yaml" "$C/daq_list.yaml" 's/^  seed: 1/  seed: [1]/'
{ head -c 2000 "$TRUTH"; } > "$C/truth_cut.yaml"
derive "$SRC/config/fusion.yaml" "$C/fusion_inf.yaml" 's/^    accel_error_density_mps2_per_sqrt_hz: 0.02/    accel_error_density_mps2_per_sqrt_hz: .inf/'
derive "$SRC/config/fusion.yaml" "$C/fusion_nan.yaml" 's/^    window_s: 0.1 /    window_s: .nan /'
derive "$SRC/config/fusion.yaml" "$C/fusion_duplicate.yaml" 's/^    final_rest_s: 1.0 /    final_rest_s: 1.0\n    final_rest_s: 2.0 /'
# Twin scenarios: variants of config/twin/hp_small.yaml beside copies of the scene, the materials
# and the tools, so that their relative paths resolve.
mkdir -p "$C/twin"
cp -r "$SRC/config/dem" "$SRC/config/tools" "$C/"
cp "$SRC/config/twin/small_scene.yaml" "$SRC/config/twin/hp_small.yaml" "$C/twin/"
derive "$SRC/config/twin/small_scene.yaml" "$C/twin/inf_scene.yaml" 's/^  fill_height_m: 0.15 /  fill_height_m: .inf /'
variant() { derive "$C/twin/hp_small.yaml" "$1" "$2"; }
variant "$C/twin/fill_inf.yaml" 's/^  scene_file: small_scene.yaml/  scene_file: inf_scene.yaml/'
variant "$C/twin/meshes_map.yaml" 's|^  measured_meshes: .*|  measured_meshes: {cone: ../tools/hp_cone.stl}|'
variant "$C/twin/meshes_entry_map.yaml" 's|^  measured_meshes: .*|  measured_meshes: [{file: ../tools/hp_cone.stl}]|'
variant "$C/twin/meshes_missing.yaml" 's|^  measured_meshes: .*|  measured_meshes: [../tools/no_such_tool.stl]|'
printf 'cart_driver:\n  start_timeout_s: 1.0\n  start_timeout_s: 2.0\n' > "$C/cart_driver_duplicate.yaml"
derive "$SRC/config/gauge_driver.yaml" "$C/gauge_driver_inf.yaml" 's/^  stale_after_s: 0.5 /  stale_after_s: .inf /'

echo "== config: every loader refuses bad YAML naming the file, the key and the value"
VB=("$BIN/virtual_bin" --duration-s 0.01 --truth "$TRUTH" --config)
refused config "daq.yaml: a key twice" "daq_duplicate.yaml: key 'daq.gauge_rate_hz' appears twice" "${VB[@]}" "$C/daq_duplicate.yaml"
refused config "daq.yaml: max_speed_mps: .inf" "daq_inf.yaml: key 'cart.max_speed_mps' = '.inf' is not a finite" "${VB[@]}" "$C/daq_inf.yaml"
refused config "daq.yaml: a noise density .nan" "daq_nan.yaml: key 'imu.accel_noise_density_mps2_per_sqrt_hz' = '.nan'" "${VB[@]}" "$C/daq_nan.yaml"
refused config "daq.yaml: gauge_rate_hz: 0 (out of range)" "daq_range.yaml: key 'daq.gauge_rate_hz' = 0 is out of the allowed range" "${VB[@]}" "$C/daq_range.yaml"
refused config "daq.yaml: gauge_rate_hz: fast (a word)" "daq_type.yaml: key 'daq.gauge_rate_hz' = 'fast' is not a number" "${VB[@]}" "$C/daq_type.yaml"
refused config "daq.yaml: a misspelt key" "daq_unknown.yaml: unknown key 'daq.gauge_rate'" "${VB[@]}" "$C/daq_unknown.yaml"
refused config "daq.yaml: seed: [1] (a list for a number)" "daq_list.yaml: key 'emulation.seed' = a list" "${VB[@]}" "$C/daq_list.yaml"
refused config "truth run cut short" "truth_cut.yaml" "$BIN/virtual_bin" --duration-s 0.01 --config "$SRC/config/daq.yaml" --truth "$C/truth_cut.yaml"
refused config "twin scene: fill_height_m: .inf" "inf_scene.yaml: key 'bed.fill_height_m' = '.inf' is not a finite" \
  "$BIN/soilbin" twin "$SRC/data/hidden_effect/hp_sweep.bag" --scenario "$C/twin/fill_inf.yaml" --out "$WORK/run.yaml"
refused config "twin scenario: measured_meshes is a map" "meshes_map.yaml: key 'twin.measured_meshes'" \
  "$BIN/soilbin" twin "$SRC/data/hidden_effect/hp_sweep.bag" --scenario "$C/twin/meshes_map.yaml" --out "$WORK/run.yaml"
refused config "twin scenario: a map in measured_meshes" "meshes_entry_map.yaml: key 'twin.measured_meshes'" \
  "$BIN/soilbin" twin "$SRC/data/hidden_effect/hp_sweep.bag" --scenario "$C/twin/meshes_entry_map.yaml" --out "$WORK/run.yaml"
refused config "twin scenario: a mesh that does not exist" "meshes_missing.yaml: key 'twin.measured_meshes'.*no_such_tool.stl" \
  "$BIN/soilbin" twin "$SRC/data/hidden_effect/hp_sweep.bag" --scenario "$C/twin/meshes_missing.yaml" --out "$WORK/run.yaml"
refused config "fusion.yaml: a noise density .inf" "fusion_inf.yaml: key '.*accel_error_density_mps2_per_sqrt_hz' = '.inf'" \
  "$BIN/soilbin" fuse "$SRC/data/hidden_effect/hp_sweep.bag" --config "$C/fusion_inf.yaml"
refused config "fusion.yaml: window_s: .nan" "fusion_nan.yaml: key '.*window_s' = '.nan'" \
  "$BIN/soilbin" fuse "$SRC/data/hidden_effect/hp_sweep.bag" --config "$C/fusion_nan.yaml"
refused config "fusion.yaml: a key twice" "fusion_duplicate.yaml: key '.*final_rest_s' appears twice" \
  "$BIN/soilbin" fuse "$SRC/data/hidden_effect/hp_sweep.bag" --config "$C/fusion_duplicate.yaml"

echo
echo "== cli: typed, range-checked options; the option and the value named"
refused cli "run_pass --speed-mps abc" "speed-mps: 'abc' is not a number" "$BIN/run_pass" --speed-mps abc
refused cli "run_pass --speed-mps nan" "speed-mps: 'nan' is not a finite number" "$BIN/run_pass" --speed-mps nan
refused cli "run_pass --distance-m -1" "distance-m: '-1' is outside \[0, 100\] m" "$BIN/run_pass" --distance-m -1
refused cli "run_pass --tool plough" "tool: plough not in" "$BIN/run_pass" --tool plough
refused cli "run_pass --speed 0.5 (unknown option)" "speed" "$BIN/run_pass" --speed 0.5
refused cli "virtual_bin without --truth" "truth is required" "$BIN/virtual_bin" --config "$SRC/config/daq.yaml"
refused cli "virtual_bin --duration-s -5" "duration-s: '-5' is outside" "$BIN/virtual_bin" --config "$SRC/config/daq.yaml" --truth "$TRUTH" --duration-s -5
refused cli "virtual_bin --config missing.yaml" "config: File does not exist: missing.yaml" "$BIN/virtual_bin" --config missing.yaml --truth "$TRUTH"
refused cli "make_tool_meshes /nonexistent" "out_dir: Directory does not exist: /nonexistent" "$BIN/make_tool_meshes" /nonexistent
refused cli "make_tool_meshes (no folder)" "out_dir is required" "$BIN/make_tool_meshes"
refused cli "soilbin twin --seed abc" "seed" "$BIN/soilbin" twin "$SRC/data/hidden_effect/hp_sweep.bag" \
  --set "$SRC/config/twin/pass_set_small.yaml" --out "$WORK/run.yaml" --seed abc
refused cli "soilbin twin --seed -5" "seed" "$BIN/soilbin" twin "$SRC/data/hidden_effect/hp_sweep.bag" \
  --set "$SRC/config/twin/pass_set_small.yaml" --out "$WORK/run.yaml" --seed -5
refused cli "soilbin twin --out /nonexistent_dir/run.yaml" "nonexistent_dir" "$BIN/soilbin" twin \
  "$SRC/data/hidden_effect/hp_sweep.bag" --scenario "$SRC/config/twin/hp_small.yaml" --out /nonexistent_dir/run.yaml
refused cli "soilbin fuse missing.bag" "missing.bag" "$BIN/soilbin" fuse missing.bag

echo
echo "== live: the LCM link, the drivers and the recorder while passes run"
L="$WORK/live"
BAGS="$WORK/bags"
mkdir -p "$L" "$BAGS"
roscore -p 11711 > "$L/roscore.log" 2>&1 &
PIDS+=($!)
for i in $(seq 1 60); do rostopic list > /dev/null 2>&1 && break; sleep 0.5; done
start_daq() { "$BIN/virtual_bin" --config "$SRC/config/daq.yaml" --truth "$TRUTH" > "$L/$1.log" 2>&1 & DAQ=$!; PIDS+=($DAQ); }
start_cart() { roslaunch soilbin_twin cart.launch > "$L/$1.log" 2>&1 & CART=$!; PIDS+=($CART); }
wait_service() { for i in $(seq 1 120); do rosservice list 2> /dev/null | grep -q /cart/run_pass && return 0; sleep 0.25; done; return 1; }
# x of the cart [m]: the newest /cart/state of one rostopic echo that runs all along (a rostopic
# started per look takes seconds on a loaded machine).
follow_x() {
  PYTHONUNBUFFERED=1 rostopic echo /cart/state/position_m > "$L/x.txt" 2> /dev/null &
  PIDS+=($!)
}
cart_x() { grep -v -e '---' "$L/x.txt" 2> /dev/null | tail -1; }
wait_x() {  # X: until the cart of a new pass is beyond X [m] (x falls to 0 at its start)
  local seen_start=0
  for i in $(seq 1 1200); do
    local x
    x="$(cart_x)"
    awk -v x="$x" 'BEGIN { exit !(x + 0 < 0.2) }' && seen_start=1
    [ $seen_start -eq 1 ] && awk -v x="$x" -v t="$1" 'BEGIN { exit !(x + 0 > t) }' && return 0
    sleep 0.02
  done
  return 1
}
no_active() { for i in $(seq 1 300); do compgen -G "$BAGS/*.bag.active" > /dev/null || return 0; sleep 0.1; done; return 1; }
start_daq daq1
start_cart cart1
roslaunch soilbin_twin record.launch bag_dir:="$BAGS" > "$L/record1.log" 2>&1 &
REC=$!
PIDS+=($REC)
wait_service
follow_x
for i in $(seq 1 120); do rosnode list 2> /dev/null | grep -q pass_recorder && break; sleep 0.25; done
timeout 20 rostopic echo -n 1 /cart/state/pass_id > /dev/null 2>&1

survives live "a pass (run_pass, 0.5 m)" "$BIN/run_pass" --tool hp --distance-m 0.5
no_active
# Garbage on every channel, with LCM's own framing (magic LC02, sequence, channel, payload).
/usr/bin/python3 - << 'PY'
import os, random, socket, struct, time
random.seed(5)
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
s.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_TTL, 0)
for k in range(400):
    for ch in (b"SOILBIN_GAUGE", b"SOILBIN_IMU", b"SOILBIN_CART_STATE", b"SOILBIN_CART_COMMAND", b"SOILBIN_HEARTBEAT_HOST"):
        payload = os.urandom(random.randint(0, 60))
        s.sendto(struct.pack(">II", 0x4C433032, k) + ch + b"\0" + payload, ("239.255.76.67", 7667))
    time.sleep(0.001)
PY
timeout 5 rostopic echo -n 8 /diagnostics > "$L/diag_garbage.txt" 2>&1
N_UNDEC=$(grep -A1 'key: "undecodable_packets"' "$L/diag_garbage.txt" | grep -o '"[0-9]*"' | tr -d '"' | sort -n | tail -1)
N_LINES=$(cat "$L"/cart1.log "$L"/daq1.log | grep -c "did not decode")
N_LCM=$(cat "$L"/cart1.log "$L"/daq1.log | grep -c "decoding")
survives live "2000 garbage packets on 5 channels, then a pass" "$BIN/run_pass" --tool hp --distance-m 0.5
echo "        (undecodable_packets per stream in /diagnostics: ${N_UNDEC:-none}; log lines about them: $N_LINES; LCM's own 'error decoding' lines: $N_LCM)"
no_active

# The DAQ killed 1.2 m into a 3 m pass.
"$BIN/run_pass" --tool hp_sweep --distance-m 3.0 > "$L/run_pass_killed.log" 2>&1 &
RP=$!
wait_x 1.9
T_KILL=$(now)
kill -KILL $DAQ
wait $RP
RC=$?
T_EXIT=$(since "$T_KILL")
if [ $RC -ne 0 ] && grep -q "ended: daq_lost" "$L/run_pass_killed.log"; then
  record live "DAQ killed mid-pass: run_pass ends" survived "exit $RC after $T_EXIT s: $(grep -m1 'ended' "$L/run_pass_killed.log")"
else
  record live "DAQ killed mid-pass: run_pass ends" lost "exit $RC after $T_EXIT s: $(tail -1 "$L/run_pass_killed.log")"
fi
timeout 5 rostopic echo -n 6 /diagnostics > "$L/diag_lost.txt" 2>&1
if grep -q "stale: no sample" "$L/diag_lost.txt"; then
  record live "DAQ killed mid-pass: /diagnostics" survived "$(grep -m1 -o 'stale: no sample[^"]*' "$L/diag_lost.txt")"
else record live "DAQ killed mid-pass: /diagnostics" lost "no stale stream in /diagnostics"
fi
if no_active; then
  PARTIAL=$(ls -t "$BAGS"/*.bag | head -1)
  record live "DAQ killed mid-pass: the recorder closes the bag" survived "$(basename "$PARTIAL")"
else
  PARTIAL=""
  record live "DAQ killed mid-pass: the recorder closes the bag" lost "the bag is still .active"
fi
refused live "run_pass while the DAQ is lost" "the DAQ is lost" "$BIN/run_pass" --tool hp --distance-m 0.5
start_daq daq2
for i in $(seq 1 100); do timeout 2 rostopic echo -n 1 /cart/state > /dev/null 2>&1 && break; done
survives live "DAQ restarted: the next pass" "$BIN/run_pass" --tool hp --distance-m 0.5
no_active
kill -INT $CART
wait $CART
start_cart cart2
wait_service
survives live "cart.launch restarted: its first pass" "$BIN/run_pass" --tool hp --distance-m 0.5
no_active
refused live "a pass beyond the cart's limits (5 m/s)" "speed 5 m/s is outside \[0.05, 1\] m/s" "$BIN/run_pass" --speed-mps 5

# e-stop through the README's service call, during a pass.
"$BIN/run_pass" --tool hp --distance-m 3.0 > "$L/run_pass_estop.log" 2>&1 &
RP=$!
wait_x 0.3
rosservice call /cart/estop > "$L/estop.log" 2>&1
wait $RP
RC=$?
if [ $RC -ne 0 ] && grep -q "ended: estop" "$L/run_pass_estop.log" && grep -q "success: True" "$L/estop.log"; then
  record live "rosservice call /cart/estop mid-pass" survived "$(grep -m1 'ended' "$L/run_pass_estop.log")"
else record live "rosservice call /cart/estop mid-pass" lost "exit $RC: $(tail -1 "$L/run_pass_estop.log") $(cat "$L/estop.log")"
fi
no_active
refused live "run_pass while the e-stop is latched" "e-stop is latched" "$BIN/run_pass" --tool hp --distance-m 0.5
rosservice call /cart/reset > /dev/null 2>&1
survives live "rosservice call /cart/reset, then a pass" "$BIN/run_pass" --tool hp --distance-m 0.5
no_active

# The recorder killed mid-pass; the README's repair.
"$BIN/run_pass" --tool hp --distance-m 2.0 > "$L/run_pass_rec_killed.log" 2>&1 &
RP=$!
wait_x 1.0
RECORDER=$(pgrep -P "$REC" -f pass_recorder_node)  # the node roslaunch started (by its parent's id)
[ -n "$RECORDER" ] && kill -KILL "$RECORDER"
wait $RP
wait $REC 2> /dev/null
ACTIVE=$(ls -t "$BAGS"/*.bag.active 2> /dev/null | head -1)
if [ -n "$ACTIVE" ] && rosbag reindex "$ACTIVE" > "$L/reindex.log" 2>&1 && mv "$ACTIVE" "${ACTIVE%.active}"; then
  KILLED_BAG="${ACTIVE%.active}"
  survives live "recorder killed mid-pass: reindex, then rosbag info" rosbag info "$KILLED_BAG"
else
  KILLED_BAG=""
  record live "recorder killed mid-pass: reindex" lost "no .active bag, or reindex failed: $(tail -1 "$L/reindex.log" 2> /dev/null)"
fi
# Fatal start-up errors: the node exits 1 naming the file and key; soilbin_launch passes it on.
refused live "cart_driver_node with a key twice in its config" "cart_driver_duplicate.yaml: key 'cart_driver.start_timeout_s' appears twice" \
  "$BIN/cart_driver_node" __name:=bad_cart _daq_config:="$SRC/config/daq.yaml" _node_config:="$C/cart_driver_duplicate.yaml"
refused live "gauge_driver_node with stale_after_s: .inf" "gauge_driver_inf.yaml: key 'gauge_driver.stale_after_s' = '.inf'" \
  "$BIN/gauge_driver_node" __name:=bad_gauge _gauge:=hp_cone _daq_config:="$SRC/config/daq.yaml" _node_config:="$C/gauge_driver_inf.yaml"
refused live "soilbin_launch record.launch, bad fusion_config" "required node \[pass_recorder-.*\] exited with status 1" \
  scripts/soilbin_launch soilbin_twin record.launch bag_dir:="$WORK/unused" fusion_config:="$C/fusion_duplicate.yaml"
if [ -x "$BIN/twin_node" ]; then
  refused live "soilbin_launch twin.launch, a bag that does not exist" "required node \[twin-.*\] exited with status 1" \
    scripts/soilbin_launch soilbin_twin twin.launch bag:=/nonexistent.bag rviz:=false
fi
roslaunch soilbin_twin record.launch bag_dir:="$WORK/unused" fusion_config:="$C/fusion_duplicate.yaml" > "$L/plain_roslaunch.log" 2>&1
echo "        (plain roslaunch of the same: exit $? — roslaunch does not pass a required node's status on, ros/ros_comm#919)"
kill -INT $CART $DAQ 2> /dev/null
wait $CART $DAQ 2> /dev/null

echo
echo "== bags: what the recorder leaves, damaged or partial"
B="$WORK/badbags"
mkdir -p "$B"
GOOD=$(ls -tr "$BAGS"/*.bag | head -1)
SIZE=$(stat -c %s "$GOOD")
head -c $((SIZE / 2)) "$GOOD" > "$B/cut.bag"
cp "$GOOD" "$B/corrupt.bag"
printf '%*s' 4000 '' | tr ' ' 'x' | dd of="$B/corrupt.bag" bs=1 seek=$((SIZE / 2)) conv=notrunc status=none
: > "$B/empty.bag"
cp "$TRUTH" "$B/not_a_bag.bag"
rosbag filter "$GOOD" "$B/no_events.bag" "topic != '/run/events'" > /dev/null 2>&1
survives bags "a complete pass: soilbin summary" "$BIN/soilbin" summary "$GOOD"
refused bags "the bag cut in half" "cut.bag" "$BIN/soilbin" summary "$B/cut.bag"
refused bags "4 KB overwritten in the middle" "corrupt.bag" "$BIN/soilbin" summary "$B/corrupt.bag"
refused bags "an empty file" "empty.bag" "$BIN/soilbin" summary "$B/empty.bag"
refused bags "a YAML file named .bag" "not_a_bag.bag" "$BIN/soilbin" summary "$B/not_a_bag.bag"
refused bags "a bag without /run/events" "no_events.bag: bag has no /run/events" "$BIN/soilbin" fuse "$B/no_events.bag"
if [ -n "$KILLED_BAG" ]; then
  refused bags "killed recorder, reindexed: soilbin fuse" "$(basename "$KILLED_BAG").*no complete pass" "$BIN/soilbin" fuse "$KILLED_BAG"
  scripts/close_pass_bag.py "$KILLED_BAG" > "$L/close_pass_bag.log" 2>&1
  survives bags "killed recorder, close_pass_bag.py: soilbin fuse" bash -c "'$BIN/soilbin' fuse '$KILLED_BAG' | grep 'reason: end_missing'"
fi
if [ -n "$PARTIAL" ]; then
  survives bags "DAQ lost mid-pass: soilbin summary" bash -c "'$BIN/soilbin' summary '$PARTIAL' | grep 'end: daq_lost'"
  survives bags "DAQ lost mid-pass: soilbin fuse" bash -c "'$BIN/soilbin' fuse '$PARTIAL' | grep 'reason: daq_lost'"
  survives bags "DAQ lost mid-pass: soilbin twin (hp_small)" "$BIN/soilbin" twin "$PARTIAL" \
    --scenario "$SRC/config/twin/hp_small.yaml" --out "$WORK/partial_twin.yaml"
  if [ -f "$WORK/partial_twin.yaml" ]; then
    survives bags "DAQ lost mid-pass: soilbin compare" "$BIN/soilbin" compare "$PARTIAL" --twin "$WORK/partial_twin.yaml"
  fi
fi

echo
printf '%-6s %6s %9s %9s %8s %5s\n' class tried refused survived unclear lost
for cls in config cli live bags all; do
  t=0 r=0 s=0 u=0 l=0
  for x in "${RESULTS[@]}"; do
    c="${x%%|*}" v="${x##*|}"
    [ "$cls" = all ] || [ "$c" = "$cls" ] || continue
    t=$((t + 1))
    case "$v" in refused) r=$((r + 1)) ;; survived) s=$((s + 1)) ;; unclear) u=$((u + 1)) ;; lost) l=$((l + 1)) ;; esac
  done
  printf '%-6s %6d %9d %9d %8d %5d\n' "$cls" $t $r $s $u $l
done
echo "(refused: stopped with the cause named; unclear: stopped without naming it; lost: bad input accepted, a"
echo " crash, or a recording the tools cannot use.) Files: $WORK"
