#!/bin/bash
# SPDX-License-Identifier: MIT
# Live replay of the twin node: the real twin_node with live:=true waits for a pass on the
# live topics; `rosbag play` of the synthetic HP pass (twin_rviz_test.cpp) publishes its run
# events, cart state and cone gauge in real time; after the END event the node must replay
# that pass in DEM (tiny bed of test/data/twin/tiny/, about 650 spheres) and write its run
# record, and publish the comparison on /twin/metrics.
#   twin_live_test.sh DEVEL_ENV_SH MAKE_BAG_EXE TWIN_NODE_EXE BUILD_DIR
set -uo pipefail
ENV_SH="$1"; MAKE_BAG="$2"; NODE="$3"; BUILD="$4"
SRC="$(cd "$(dirname "$0")/../.." && pwd)"
WORK="$BUILD/test_twin_live"
mkdir -p "$WORK" "$BUILD/twin_bed_cache"
rm -f "$WORK/run.yaml"
for t in roscore rosbag rostopic; do command -v "$t" > /dev/null || { echo "SKIP: $t not installed"; exit 77; }; done
PIDS=()
cleanup() { for p in "${PIDS[@]}"; do kill -INT "$p" 2> /dev/null; done; sleep 1; wait 2> /dev/null; }
trap cleanup EXIT
fail() { echo "FAIL: $*"; exit 1; }

"$MAKE_BAG" "$WORK/pass.bag" || fail "could not write the bag"
TINY="$SRC/test/data/twin/tiny"
cat > "$WORK/scenario.yaml" << YAML
twin:
  scene_file: $TINY/tiny_scene.yaml
  bed_cache_dir: $BUILD/twin_bed_cache
  tool: hp
  measured_meshes: [$SRC/config/tools/hp_cone.stl]
  other_meshes: [$SRC/config/tools/hp_body.stl]
  box_start_bin_x_m: 1.16
  tool_start_box_x_m: 0.02
  tool_end_margin_m: 0.05
  tool_depth_override_m: 0.065
  output_period_s: 0.01
  place_sensor: true
YAML

PORT=$((12600 + RANDOM % 300))
export ROS_MASTER_URI="http://127.0.0.1:$PORT" ROS_IP=127.0.0.1
"$ENV_SH" roscore -p "$PORT" > "$WORK/roscore.log" 2>&1 &
PIDS+=($!)
sleep 4
"$ENV_SH" stdbuf -oL -eL "$NODE" __name:=twin_live _live:=true _scenario:="$WORK/scenario.yaml" _out:="$WORK/run.yaml" \
  _compare_config:="$SRC/config/compare.yaml" > "$WORK/node.log" 2>&1 &
PIDS+=($!)
NODE_PID=$!
for _ in $(seq 360); do grep -q "live, waiting for a pass" "$WORK/node.log" && break; sleep 0.5; done  # roscore is slow on busy cores
grep -q "live, waiting for a pass" "$WORK/node.log" || { cat "$WORK/node.log"; fail "the node did not start in live mode"; }
# rosbag publishes once the node's subscriptions have connected to it (the pass's START is its
# first message: a fixed sleep lost it on a slow machine)
"$ENV_SH" rosbag play -q --wait-for-subscribers --topics /run/events /cart/state /hp/cone/resistance \
  --bags="$WORK/pass.bag" > "$WORK/play.log" 2>&1 || fail "rosbag play failed"
# The pass is replayed after its END event (the tiny bed is deposited first on a fresh build).
for _ in $(seq 600); do
  [ -s "$WORK/run.yaml" ] && break
  kill -0 "$NODE_PID" 2> /dev/null || { tail -20 "$WORK/node.log"; fail "the node ended without a run record"; }
  sleep 1
done
[ -s "$WORK/run.yaml" ] || { tail -20 "$WORK/node.log"; fail "no run record 600 s after the pass"; }
sleep 1
ok=1
grep -q "not replayed" "$WORK/node.log" && { echo "FAIL: the node did not replay the pass:"; grep "not replayed" "$WORK/node.log"; ok=0; }
grep "twin: " "$WORK/node.log" | grep -E "bed of|run record|simulated .*100.0 %" | tail -3
rows=$(/usr/bin/python3 -c "import yaml,sys; r=yaml.safe_load(open(sys.argv[1]))['pass']; print(len(r['rows']))" "$WORK/run.yaml" 2>&1)
[[ "$rows" =~ ^[0-9]+$ && "$rows" -ge 10 ]] || { echo "FAIL: run record rows: $rows"; ok=0; }
"$ENV_SH" rostopic echo -n 1 /twin/metrics > "$WORK/metrics.txt" 2>&1
grep -q 'name: "horizontal_cpr_rel_error"' "$WORK/metrics.txt" || { echo "FAIL: /twin/metrics has no horizontal_cpr_rel_error"; head "$WORK/metrics.txt"; ok=0; }
echo "live pass replayed: run record with $rows rows, /twin/metrics published"
[ $ok -eq 1 ] || exit 1
echo "PASS"
