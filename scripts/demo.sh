#!/bin/bash
# SPDX-License-Identifier: MIT
# The main job (make demo):
#  1. the measurement chain (virtual bin -> LCM -> drivers -> one rosbag per pass with
#     record.launch) for an HP + sweep pass and a vertical-penetrometer pass, what was
#     recorded against the truth run the virtual bin played, the buried sensor's trajectory
#     fused from the IMU;
#  2. the diagnosis loop on the bundled measured pass set with a hidden effect
#     (data/hidden_effect/, made by scripts/make_hidden_dataset.sh): baseline DEM twin ->
#     the paper's metrics -> where it fails -> which effect is missing -> add it ->
#     calibrate -> the error table falls -> the report (HTML + PNG).
#   scripts/demo.sh [BUILD_DIR]     (output in BUILD_DIR/demo)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD="${1:-build}"
OUT="$BUILD/demo"
TRUTH="config/truth/analytic_pass.yaml"
DATA="data/hidden_effect"
BIN="$BUILD/devel/lib/soilbin_twin"
rm -rf "$OUT"; mkdir -p "$OUT"
OUT_ABS="$(cd "$OUT" && pwd)"
START=$(date +%s)
step() { echo; echo "== [$(( $(date +%s) - START )) s] $*"; }
set +u; source "$BUILD/devel/setup.bash"; set -u

step "measurement chain: virtual bin, drivers and pass recorder; pass 1 HP + sweep at 0.5 m/s over 3 m,"\
     "pass 2 VP at five points (0.05 m/s to 0.15 m), a refused 1.5 m/s command"
scripts/record_passes.sh "$BUILD" "$TRUTH" "$OUT/bags" "$OUT/logs" \
  "--tool hp_sweep --speed-mps 0.5 --distance-m 3.0 --depth-m 0.25 --timeout-s 60" \
  "--tool vp --speed-mps 0.05 --depth-m 0.15 --timeout-s 180" \
  "!--tool hp --speed-mps 1.5"
step "recorded passes (rosbag info)"
for b in "$OUT"/bags/*.bag; do rosbag info "$b" | sed -n '1,8p'; echo; done
step "what the bags hold, compared with the truth run ($TRUTH)"
"$BIN/soilbin" summary "$OUT"/bags/*.bag --truth "$TRUTH"
HP_BAG=$(ls "$OUT"/bags/*_hp_sweep_pass*.bag | head -1)
step "trajectory of the buried sensor, fused from the IMU of $HP_BAG"
"$BIN/soilbin" fuse "$HP_BAG" --truth "$TRUTH"

step "diagnosis of the bundled measured pass set $DATA (HP with the buried sensor, sweep, VP; recorded"\
     "through the chain from a truth model with a hidden effect): baseline twin, noise floor from other beds,"\
     "fingerprints of every catalog effect, attribution, the top effect added and calibrated"\
     "(the first run deposits the beds, about 1 min each)"
"$BIN/soilbin" diagnose --config config/diagnosis/demo.yaml --horizontal "$DATA/hp_sweep.bag" \
  --vertical "$DATA/vp.bag" --fusion "$DATA/fusion.yaml" --out "$OUT/diagnosis" | tee "$OUT/diagnosis.log"
step "report"
"$BIN/soilbin" report "$OUT/diagnosis" > "$OUT/report.log"
grep -v "^/" "$OUT/report.log" | sed -n '1,40p' || true
echo
echo "bags: $OUT_ABS/bags   (replay: roslaunch soilbin_twin replay.launch bag:=<bag>)"
echo "diagnosis run: $OUT_ABS/diagnosis (ledger.yaml, signals/, comparison/, calibration_log.yaml)"
echo "demo took $(( $(date +%s) - START )) s"
echo "report: $(tail -1 "$OUT/report.log")"
