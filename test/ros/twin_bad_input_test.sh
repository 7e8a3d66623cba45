#!/bin/bash
# SPDX-License-Identifier: MIT
# Bad input of the twin node, end to end: the real twin_node with a roscore, on bags without
# /run/events, /cart/state or the HP gauge, on a scenario whose box the pass does not cross,
# one whose tool is deeper than the bed, and a ledger that does not exist. Each run must end
# by itself with a non-zero exit status and a [FATAL] line naming what is missing.
#   twin_bad_input_test.sh DEVEL_ENV_SH MAKE_BAG_EXE TWIN_NODE_EXE BUILD_DIR
set -uo pipefail
ENV_SH="$1"; MAKE_BAG="$2"; NODE="$3"; BUILD="$4"
SRC="$(cd "$(dirname "$0")/../.." && pwd)"
WORK="$BUILD/test_twin_bad_input"
mkdir -p "$WORK" "$BUILD/twin_bed_cache"
command -v roscore > /dev/null || { echo "SKIP: roscore not installed"; exit 77; }
PIDS=()
cleanup() { for p in "${PIDS[@]}"; do kill -INT "$p" 2> /dev/null; done; wait 2> /dev/null; }
trap cleanup EXIT
fail() { echo "FAIL: $*"; exit 1; }

"$MAKE_BAG" "$WORK/good.bag" || fail "could not write the bag"
"$MAKE_BAG" "$WORK/no_events.bag" --without /run/events || fail "could not write the bag"
"$MAKE_BAG" "$WORK/no_cart.bag" --without /cart/state || fail "could not write the bag"
"$MAKE_BAG" "$WORK/no_gauge.bag" --without /hp/cone/resistance || fail "could not write the bag"
scenario() { # FILE BOX_START_BIN_X_M TOOL_DEPTH_M [PLACE_SENSOR]
  cat > "$1" << YAML
twin:
  scene_file: $SRC/config/twin/small_scene.yaml
  bed_cache_dir: $BUILD/twin_bed_cache
  tool: hp
  measured_meshes: [$SRC/config/tools/hp_cone.stl]
  other_meshes: [$SRC/config/tools/hp_body.stl]
  box_start_bin_x_m: $2
  tool_start_box_x_m: 0.02
  tool_end_margin_m: 0.08
  tool_depth_override_m: $3
  output_period_s: 0.01
  place_sensor: ${4:-true}
YAML
}
scenario "$WORK/good.yaml" 1.32 0.09
scenario "$WORK/far.yaml" 2.5 0.09
scenario "$WORK/deep.yaml" 1.32 0.2 false  # no trench-and-place: the cached bed is all it needs

PORT=$((12200 + RANDOM % 400))
export ROS_MASTER_URI="http://127.0.0.1:$PORT" ROS_IP=127.0.0.1
"$ENV_SH" roscore -p "$PORT" > "$WORK/roscore.log" 2>&1 &
PIDS+=($!)
sleep 4

ok=1
# expect NAME "EXPECTED TEXT" PARAMS...: the node exits non-zero by itself with the text on stderr.
expect() {
  local name="$1" text="$2"
  shift 2
  timeout -s INT 300 "$ENV_SH" "$NODE" __name:="twin_$name" "$@" > "$WORK/$name.out" 2> "$WORK/$name.err"
  local rc=$?
  if [ $rc -eq 124 ]; then echo "FAIL: $name: the node did not exit (silence)"; ok=0; return; fi
  if [ $rc -eq 0 ]; then echo "FAIL: $name: exit status 0"; ok=0; return; fi
  if [ $rc -gt 128 ]; then echo "FAIL: $name: crashed (exit status $rc)"; ok=0; return; fi
  if ! grep -q "\[FATAL\] twin: .*$text" "$WORK/$name.err"; then
    echo "FAIL: $name: no [FATAL] line naming '$text'; stderr:"; tail -5 "$WORK/$name.err"; ok=0; return
  fi
  echo "ok: $name: exit $rc: $(grep -m1 "\[FATAL\] twin:" "$WORK/$name.err")"
}
expect no_events "no /run/events topic" _bag:="$WORK/no_events.bag" _scenario:="$WORK/good.yaml"
expect no_cart "no /cart/state samples in pass 1" _bag:="$WORK/no_cart.bag" _scenario:="$WORK/good.yaml"
expect no_gauge "no /hp/cone/resistance samples in pass 1" _bag:="$WORK/no_gauge.bag" _scenario:="$WORK/good.yaml"
expect box_not_crossed "does not cross the DEM box" _bag:="$WORK/good.bag" _scenario:="$WORK/far.yaml"
expect no_ledger "ledger.*cannot read" _bag:="$WORK/good.bag" _scenario:="$WORK/good.yaml" _ledger:="$WORK/none.yaml"
expect tool_too_deep "tool depth 0.2.* does not fit the bed" _bag:="$WORK/good.bag" _scenario:="$WORK/deep.yaml"
[ $ok -eq 1 ] || exit 1
echo "PASS"
