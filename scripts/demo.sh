#!/bin/bash
# SPDX-License-Identifier: MIT
# The main job (make demo): the measurement chain (virtual bin -> LCM -> drivers -> one
# rosbag per pass with record.launch) for an HP + sweep pass and a vertical-penetrometer
# pass; what was recorded and how it compares with the truth run the virtual bin played;
# the buried sensor's trajectory fused from the IMU; the DEM twin replaying the HP pass on
# a small bed; the paper's metrics, measurement vs twin. The diagnosis loop (which effect
# is missing, calibrate, the error falls) is the next step of the project.
#   scripts/demo.sh [BUILD_DIR]     (output in BUILD_DIR/demo)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD="${1:-build}"
OUT="$BUILD/demo"
TRUTH="config/truth/analytic_pass.yaml"
rm -rf "$OUT"; mkdir -p "$OUT/bags"
OUT_ABS="$(cd "$OUT" && pwd)"

if [ "${SOILBIN_IN_NETNS:-}" != 1 ]; then
  # LCM multicast stays inside a private network namespace (README "LCM and the network").
  exec env SOILBIN_IN_NETNS=1 scripts/lcm_netns.sh bash "$0" "$BUILD"
fi

set +u; source "$BUILD/devel/setup.bash"; set -u
export ROS_HOME="$OUT_ABS/ros_home" ROS_MASTER_URI=http://127.0.0.1:11611
BIN="$BUILD/devel/lib/soilbin_twin"
step() { echo; echo "== $*"; }

step "starting the virtual bin, the drivers and the pass recorder"
roscore -p 11611 > "$OUT/roscore.log" 2>&1 &
CORE=$!
for i in $(seq 1 60); do rostopic list > /dev/null 2>&1 && break; sleep 0.5; done
roslaunch soilbin_twin virtual_bin.launch > "$OUT/virtual_bin.log" 2>&1 &
VB=$!
roslaunch soilbin_twin record.launch bag_dir:="$OUT_ABS/bags" > "$OUT/record.log" 2>&1 &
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

step "pass 1: horizontal penetrometer + sweep, 0.5 m/s over 3 m at 0.25 m depth"
"$BIN/run_pass" --tool hp_sweep --speed-mps 0.5 --distance-m 3.0 --depth-m 0.25 --timeout-s 60
sleep 2
step "pass 2: vertical penetrometer at five points, 0.05 m/s to 0.3 m (faster than the paper's 0.02 m/s to keep the demo short)"
"$BIN/run_pass" --tool vp --speed-mps 0.05 --depth-m 0.3 --timeout-s 180
step "a refused command: 1.5 m/s is above the configured limit"
"$BIN/run_pass" --tool hp --speed-mps 1.5 || true
sleep 1.5
cleanup
trap - EXIT

step "recorded passes (rosbag info)"
for b in "$OUT"/bags/*.bag; do rosbag info "$b" | sed -n '1,8p'; echo; done
step "what the bags hold, compared with the truth run ($TRUTH)"
"$BIN/soilbin" summary "$OUT"/bags/*.bag --truth "$TRUTH"
HP_BAG=$(ls "$OUT"/bags/*_hp_sweep_pass*.bag | head -1)
step "trajectory of the buried sensor, fused from the IMU of $HP_BAG"
"$BIN/soilbin" fuse "$HP_BAG" --truth "$TRUTH"
step "DEM twin: the HP pass replayed on a small bed (config/twin/hp_small.yaml; the first run deposits the bed, about 2 min)"
"$BIN/soilbin" twin "$HP_BAG" --scenario config/twin/hp_small.yaml --out "$OUT/twin_hp_small.yaml"
step "the paper's metrics, measurement vs twin (the measurement is the analytic truth run at 0.25 m depth, the twin an uncalibrated 0.15 m deep bed: large errors are expected)"
"$BIN/soilbin" compare "$HP_BAG" --twin "$OUT/twin_hp_small.yaml" --config config/twin/compare_small.yaml
echo
echo "bags: $OUT_ABS/bags   (replay: roslaunch soilbin_twin replay.launch bag:=<bag>)"
echo "twin run record: $OUT_ABS/twin_hp_small.yaml"
