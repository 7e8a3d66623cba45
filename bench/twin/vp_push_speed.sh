#!/bin/bash
# SPDX-License-Identifier: MIT
# Quasi-static check of the twin's vertical push (README "VP push speed"): the VP scenario
# of the small diagnosis bed (config/twin/set_small_vp.yaml) replayed at the paper's
# 0.02 m/s and at faster pushes, same bed; prints the mean CPR per depth band and its ratio
# to the 0.02 m/s push. The twin may push faster where the ratios stay within the
# seed-to-seed scatter of the same bands (printed from two other beds at the fast speed).
#   bench/twin/vp_push_speed.sh [BUILD_DIR] [SPEEDS...]   (default build, 0.02 0.05 0.1 0.2)
set -euo pipefail
cd "$(dirname "$0")/../.."
BUILD="${1:-build}"; shift || true
SPEEDS=("${@:-0.02 0.05 0.1 0.2}")
read -r -a SPEEDS <<< "${SPEEDS[*]}"
BIN="$BUILD/devel/lib/soilbin_twin"
mkdir -p "$BUILD/bench_vp_push_speed"; OUT="$(cd "$BUILD/bench_vp_push_speed" && pwd)"
# The cart motion of a VP pass: recorded once from the analytic truth through the chain.
if ! ls "$OUT"/motion/*_vp_pass*.bag > /dev/null 2>&1; then
  scripts/record_passes.sh "$BUILD" config/truth/analytic_pass.yaml "$OUT/motion" "$OUT/log" \
    "--tool vp --speed-mps 0.05 --depth-m 0.08 --timeout-s 120"
fi
V=$(ls "$OUT"/motion/*_vp_pass*.bag | head -1)
run() {  # speed seed
  local cfg="$OUT/vp_$1.yaml" set="$OUT/set_vp_$1.yaml"
  sed "s|^  vp_push_speed_mps: .*|  vp_push_speed_mps: $1|; s|scene_file: |scene_file: $PWD/config/twin/|; s|\.\./tools/|$PWD/config/tools/|g" \
    config/twin/set_small_vp.yaml > "$cfg"
  printf "pass_set:\n  vp: %s\n" "$cfg" > "$set"
  /usr/bin/time -f "    speed $1 m/s, seed $2: %e s wall" "$BIN/soilbin" twin "$V" --set "$set" --vertical "$V" --seed "$2" \
    --out "$OUT/run_$1_$2.yaml" 2>&1 | grep -v simulated
}
for s in "${SPEEDS[@]}"; do run "$s" 101; done
FAST="${SPEEDS[-1]}"
run "$FAST" 102; run "$FAST" 103
/usr/bin/python3 - "$OUT" "$FAST" "${SPEEDS[@]}" <<'PY'
import sys, yaml, numpy as np
out, fast, speeds = sys.argv[1], sys.argv[2], sys.argv[3:]
bands = [(0.01, 0.03), (0.03, 0.055), (0.055, 0.08)]
def band_means(path):
    p = yaml.safe_load(open(path))["vertical_penetrometer"]["points"][0]
    r = np.array(p["rows"]); d, f = r[:, 0], r[:, 1] / 1e-4  # record force on 1 cm^2 -> CPR [Pa]
    return [f[(d >= a) & (d < b)].mean() for a, b in bands]
ref = band_means(f"{out}/run_{speeds[0]}_101.yaml")
print("\nmean CPR [kPa] per depth band, bed seed 101, and ratio to %s m/s" % speeds[0])
print("%-10s" % "speed" + "".join("  %5.3f-%5.3f m      " % b for b in bands))
for s in speeds:
    m = band_means(f"{out}/run_{s}_101.yaml")
    print("%-10s" % (s + " m/s") + "".join("  %8.1f (x%5.2f)  " % (v / 1e3, v / r) for v, r in zip(m, ref)))
seeds = np.array([band_means(f"{out}/run_{fast}_{k}.yaml") for k in (101, 102, 103)])
cv = seeds.std(axis=0, ddof=1) / seeds.mean(axis=0)
print("seed-to-seed scatter at %s m/s (beds 101-103), relative std:" % fast + "".join("  %17.2f  " % c for c in cv))
PY
