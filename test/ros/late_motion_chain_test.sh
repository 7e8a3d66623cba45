#!/bin/bash
# SPDX-License-Identifier: MIT
# A generated pass set whose buried sensor moves late, until the cart stops at the end of the
# pass, through the whole chain: make_truth_run → virtual bin → LCM → drivers → record.launch →
# bag → fusion. The recorder must keep the bag open for the sensor's final rest (fusion.pass_end)
# and the fused trajectory must end within 3 % of path of the truth run (chain_fusion_check).
#   late_motion_chain_test.sh BUILD_DIR CHECK_EXE
set -euo pipefail
BUILD="$(cd "$1" && pwd)"; CHECK="$2"
SRC="$(cd "$(dirname "$0")/../.." && pwd)"
WORK="$BUILD/test_late_motion_chain"
rm -rf "$WORK"; mkdir -p "$WORK"
for t in roscore roslaunch; do command -v "$t" > /dev/null || { echo "SKIP: $t not installed"; exit 77; }; done
"$BUILD/devel/lib/soilbin_twin/make_truth_run" "$WORK/truth.yaml" \
  --sensor-move-from-m 1.15 --sensor-move-to-m 1.45 --sensor-travel-m 0.12,0.02,0.03
"$SRC/scripts/record_passes.sh" "$BUILD" "$WORK/truth.yaml" "$WORK/bags" "$WORK/log" \
  "--tool hp_sweep --speed-mps 0.5 --distance-m 1.45 --depth-m 0.25 --timeout-s 60"
BAG=$(ls "$WORK"/bags/*_hp_sweep_pass*.bag | head -1)
"$CHECK" "$BAG" "$WORK/truth.yaml" "$SRC/config/fusion.yaml"
