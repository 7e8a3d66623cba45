#!/bin/bash
# SPDX-License-Identifier: MIT
# rviz test of the DEM twin: replays a synthetic HP pass (twin_rviz_test.cpp) in the twin
# node on the small bed under Xvfb with rviz/twin.rviz, takes a screenshot and counts pixels
# by colour: speed-coloured particles, the steel-blue tool mesh, the magenta twin sensor
# path and the violet measured (/fusion/path) path. A control screenshot taken before the
# twin publishes must show none of them, so that the counts cannot come from the grid,
# the background or the panels. The image is kept in BUILD_DIR/test_artefacts/.
#   twin_rviz_test.sh DEVEL_ENV_SH MAKE_BAG_EXE BUILD_DIR
set -uo pipefail
ENV_SH="$1"; MAKE_BAG="$2"; BUILD="$3"
SRC="$(cd "$(dirname "$0")/../.." && pwd)"
WORK="$BUILD/test_twin_rviz"; ART="$BUILD/test_artefacts"
mkdir -p "$WORK" "$ART" "$BUILD/twin_bed_cache"
rm -f "$WORK"/*.png "$WORK/run.yaml"
/usr/bin/python3 -c 'import numpy' 2> /dev/null || { echo "SKIP: /usr/bin/python3 has no numpy (python3-numpy)"; exit 77; }
for t in Xvfb xwd /usr/bin/convert rviz roslaunch roscore; do
  command -v "$t" > /dev/null || { echo "SKIP: $t not installed"; exit 77; }
done
PIDS=()
cleanup() {
  for ((i = ${#PIDS[@]} - 1; i >= 0; i--)); do kill -INT "${PIDS[i]}" 2> /dev/null; done
  sleep 2
  for ((i = ${#PIDS[@]} - 1; i >= 0; i--)); do kill -TERM "${PIDS[i]}" 2> /dev/null; done
  wait 2> /dev/null
}
trap cleanup EXIT
fail() { echo "FAIL: $*"; exit 1; }

"$MAKE_BAG" "$WORK/pass.bag" || fail "could not write the synthetic bag"
cat > "$WORK/scenario.yaml" << YAML
twin:
  scene_file: $SRC/config/twin/small_scene.yaml
  bed_cache_dir: $BUILD/twin_bed_cache
  tool: hp
  measured_meshes: [$SRC/config/tools/hp_cone.stl]
  other_meshes: [$SRC/config/tools/hp_body.stl]
  box_start_bin_x_m: 1.32
  tool_start_box_x_m: 0.02
  tool_end_margin_m: 0.08
  tool_depth_override_m: 0.09
  output_period_s: 0.01
  place_sensor: true
YAML

# A model ledger of two versions (format soilbin_model_ledger) for the error history panel.
cat > "$WORK/ledger.yaml" << YAML
format: soilbin_model_ledger
version: 1
versions:
  - {id: v0, parent: "", description: baseline, dem_evaluations: 1, effects: [], base_params: {},
     metrics: [{name: horizontal_cpr_rel_error, measured: 7.5e+4, simulated: 5.0e+4, error: 33.3, unit: Pa, window: steady},
               {name: average_deviation, measured: 0, simulated: 0, error: 33.3, unit: "%", window: whole}]}
  - {id: v1, parent: v0, description: "+depth_compaction calibrated", dem_evaluations: 12,
     effects: [{name: depth_compaction, params: {density_gradient_per_m: 0.8}}], base_params: {},
     metrics: [{name: horizontal_cpr_rel_error, measured: 7.5e+4, simulated: 7.2e+4, error: 4.0, unit: Pa, window: steady},
               {name: average_deviation, measured: 0, simulated: 0, error: 4.0, unit: "%", window: whole}]}
YAML

Xvfb -displayfd 1 -screen 0 1280x900x24 -nolisten tcp > "$WORK/display" 2> "$WORK/xvfb.log" &
PIDS+=($!)
for _ in $(seq 50); do [ -s "$WORK/display" ] && break; sleep 0.2; done
[ -s "$WORK/display" ] || fail "Xvfb did not start"
export DISPLAY=":$(head -1 "$WORK/display")"
PORT=$((11800 + RANDOM % 400))
export ROS_MASTER_URI="http://127.0.0.1:$PORT" ROS_IP=127.0.0.1
"$ENV_SH" roscore -p "$PORT" > "$WORK/roscore.log" 2>&1 &
PIDS+=($!)
sleep 4
"$ENV_SH" rviz -d "$SRC/rviz/twin.rviz" > "$WORK/rviz.log" 2>&1 &
PIDS+=($!)
sleep 15

shot() { xwd -root -silent -display "$DISPLAY" | /usr/bin/convert xwd:- "$1"; }
# Prints "particles tool twin_path measured_path" pixel counts of a PNG.
count() {
  /usr/bin/convert "$1" -alpha off -depth 8 rgb:- | /usr/bin/python3 -c '
import sys, numpy as np
a = np.frombuffer(sys.stdin.buffer.read(), np.uint8).reshape(-1, 3).astype(float)
r, g, b = a[:, 0], a[:, 1], a[:, 2]
mx, mn = a.max(axis=1), a.min(axis=1)
twin = (r > 200) & (g < 70) & (b > 200)
meas = (r > 80) & (r < 170) & (g < 70) & (b > 200)
tool = (b > 80) & (r > 0.45 * b) & (r < 0.8 * b) & (g > 0.55 * b) & (g < 0.9 * b)
jet = (mx > 120) & (mn < 0.2 * mx) & ~((r > 0.3 * mx) & (b > 0.3 * mx))
print(int(jet.sum()), int(tool.sum()), int(twin.sum()), int(meas.sum()))'
}
shot "$WORK/control.png" || fail "no control screenshot"
read -r c_part c_tool c_twin c_meas < <(count "$WORK/control.png")
echo "control (before the twin publishes): particles $c_part, tool $c_tool, twin path $c_twin, measured path $c_meas"
grep -q "soilbin_twin/MetricsPanel" "$WORK/rviz.log" && grep -i "fail\|error" "$WORK/rviz.log" | grep -i metricspanel \
  && fail "rviz could not load the MetricsPanel plugin"

"$ENV_SH" roslaunch -p "$PORT" "$SRC/launch/twin.launch" rviz:=false bag:="$WORK/pass.bag" \
  scenario:="$WORK/scenario.yaml" out:="$WORK/run.yaml" snapshot_period_s:=0.5 ledger:="$WORK/ledger.yaml" \
  > "$WORK/twin.log" 2>&1 &
PIDS+=($!)
# On a fresh build the small bed is deposited and trenched first (minutes on two busy cores).
for _ in $(seq 900); do
  [ -s "$WORK/run.yaml" ] && break
  kill -0 "${PIDS[-1]}" 2> /dev/null || { tail -20 "$WORK/twin.log"; fail "twin launch ended without a run record"; }
  sleep 1
done
[ -s "$WORK/run.yaml" ] || { tail -20 "$WORK/twin.log"; fail "no run record after 900 s"; }
grep "twin:" "$WORK/twin.log" | tail -4
sleep 6
shot "$WORK/twin_rviz.png" || fail "no screenshot"
cp "$WORK/twin_rviz.png" "$WORK/control.png" "$ART/"
read -r part tool twin meas < <(count "$WORK/twin_rviz.png")
echo "twin: particles $part, tool $tool, twin path $twin, measured path $meas (image $ART/twin_rviz.png)"
ok=1
check() { # name value min control
  [[ "$2" =~ ^[0-9]+$ && "$4" =~ ^[0-9]+$ ]] || { echo "FAIL: $1: no pixel count ('$2', '$4')"; ok=0; return; }
  if [ "$2" -lt "$3" ]; then echo "FAIL: $1: $2 px < $3"; ok=0; fi
  if [ "$4" -ge "$3" ]; then echo "FAIL: $1 already $4 px in the control image"; ok=0; fi
}
check particles "$part" 20000 "$c_part"
check tool "$tool" 5000 "$c_tool"
check "twin sensor path" "$twin" 200 "$c_twin"
check "measured sensor path" "$meas" 200 "$c_meas"
grep -q "rows:\|^x:" "$WORK/run.yaml" || { echo "FAIL: run record without rows"; ok=0; }
# The paper's comparison metrics on /twin/metrics, the ledger's history on /twin/error_history.
"$ENV_SH" rostopic echo -n 1 /twin/metrics > "$WORK/metrics.txt" 2>&1
"$ENV_SH" rostopic echo -n 1 /twin/error_history > "$WORK/history.txt" 2>&1
for m in horizontal_cpr_rel_error trajectory_mean_deviation average_deviation hp_cpr/steady; do
  grep -q "name: \"$m\"" "$WORK/metrics.txt" || { echo "FAIL: /twin/metrics has no $m"; grep name "$WORK/metrics.txt" | head; ok=0; }
done
[ "$(grep -c 'name: "horizontal_cpr_rel_error"' "$WORK/history.txt")" -eq 2 ] \
  || { echo "FAIL: /twin/error_history lacks the two versions"; head "$WORK/history.txt"; ok=0; }
grep "twin: comparison" "$WORK/twin.log" | tail -2
[ $ok -eq 1 ] || exit 1
echo "PASS"
