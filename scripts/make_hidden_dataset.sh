#!/bin/bash
# SPDX-License-Identifier: MIT
# Regenerates the bundled measured pass set with a hidden effect (data/hidden_effect/):
#  1. the measurement chain records a horizontal (HP + sweep) and a vertical (VP) pass from
#     the analytic truth run: they give the cart motion to replay;
#  2. the DEM twin replays them on the small diagnosis bed (config/twin/pass_set_small.yaml) with
#     the truth model = the baseline + the hidden effect of data/hidden_effect/truth_model.yaml,
#     on its own bed seed (not one of the diagnosis' seeds);
#  3. that twin run record is played by the virtual bin through LCM, the drivers and
#     record.launch — the whole measurement chain — into hp_sweep.bag and vp.bag.
# The fusion config of the set (fusion.yaml) is config/fusion.yaml with the sensor's buried
# position of the truth model.
#   scripts/make_hidden_dataset.sh [BUILD_DIR] [OUT_DIR]   (default build, data/hidden_effect)
# Environment: PASS_SET (the truth model's pass set, default config/twin/pass_set_small.yaml;
# a copy with other base parameters makes an out-of-catalog truth, bench/diagnosis).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD="${1:-build}"
OUT="${2:-data/hidden_effect}"
MODEL="$OUT/truth_model.yaml"
WORK="$BUILD/hidden_dataset"
BIN="$BUILD/devel/lib/soilbin_twin"
[ -f "$MODEL" ] || { echo "make_hidden_dataset: $MODEL is missing" >&2; exit 2; }
rm -rf "$WORK"; mkdir -p "$WORK"
# truth_model.yaml: seed: N and effects: ["NAME:KEY=VALUE,...", ...] (soilbin twin --effect syntax)
SEED=$(/usr/bin/python3 -c "import yaml,sys; print(int(yaml.safe_load(open(sys.argv[1]))['truth_model']['seed']))" "$MODEL")
mapfile -t EFFECTS < <(/usr/bin/python3 -c "import yaml,sys; [print(e) for e in yaml.safe_load(open(sys.argv[1]))['truth_model']['effects']]" "$MODEL")
EFFECT_ARGS=()
for e in "${EFFECTS[@]}"; do EFFECT_ARGS+=(--effect "$e"); done
HORIZONTAL="--tool hp_sweep --speed-mps 0.5 --distance-m 1.45 --depth-m 0.25 --timeout-s 60"
VERTICAL="--tool vp --speed-mps 0.05 --depth-m 0.08 --timeout-s 120"

echo "== 1/3 cart motion: the chain on the analytic truth run"
scripts/record_passes.sh "$BUILD" config/truth/analytic_pass.yaml "$WORK/motion" "$WORK/log_motion" "$HORIZONTAL" "$VERTICAL"
H=$(ls "$WORK"/motion/*_hp_sweep_pass*.bag | head -1); V=$(ls "$WORK"/motion/*_vp_pass*.bag | head -1)
echo "== 2/3 truth model: DEM twin on bed seed $SEED with ${#EFFECTS[@]} hidden effect(s)"
"$BIN/soilbin" twin "$H" --set "${PASS_SET:-config/twin/pass_set_small.yaml}" --vertical "$V" --seed "$SEED" "${EFFECT_ARGS[@]}" \
  --out "$WORK/truth_run.yaml"
echo "== 3/3 the truth model played through the measurement chain"
scripts/record_passes.sh "$BUILD" "$WORK/truth_run.yaml" "$WORK/measured" "$WORK/log_measured" \
  "--tool hp_sweep --speed-mps 0.5 --distance-m 1.45 --depth-m 0.075 --timeout-s 60" "$VERTICAL"
mkdir -p "$OUT"
cp "$(ls "$WORK"/measured/*_hp_sweep_pass*.bag | head -1)" "$OUT/hp_sweep.bag"
cp "$(ls "$WORK"/measured/*_vp_pass*.bag | head -1)" "$OUT/vp.bag"
# bz2-compressed bags (rosbag reads them transparently): about 0.7 MB instead of 3.4 MB
set +u; source "$BUILD/devel/setup.bash"; set -u
rosbag compress -q "$OUT/hp_sweep.bag" "$OUT/vp.bag"
rm -f "$OUT/hp_sweep.orig.bag" "$OUT/vp.orig.bag"
# The sensor's buried position (the paper measured it when placing the sensor).
/usr/bin/python3 - "$WORK/truth_run.yaml" config/fusion.yaml "$OUT/fusion.yaml" <<'PY'
import re, sys, yaml
run = yaml.safe_load(open(sys.argv[1]))
cols = run["pass"]["columns"]
row = run["pass"]["rows"][0]
p = [row[cols.index(c)] for c in ("sensor_x_m", "sensor_y_m", "sensor_z_m")]
text = open(sys.argv[2]).read()
new = "initial_position_m: [%.4f, %.4f, %.4f]  # the sensor's buried position in this data set [m]" % tuple(p)
text, n = re.subn(r"initial_position_m: \[[^\]]*\][^\n]*", new, text)
assert n == 1, "config/fusion.yaml: initial_position_m not found"
open(sys.argv[3], "w").write("# Made by scripts/make_hidden_dataset.sh from config/fusion.yaml.\n" + text)
PY
ls -la "$OUT"
echo "data set: $OUT (hp_sweep.bag, vp.bag, fusion.yaml)"
