#!/bin/bash
# SPDX-License-Identifier: MIT
# Diagnosis power: generates its own cases with the project's chain (scripts/make_hidden_dataset.sh:
# the analytic pass through the virtual bin for the cart motion, the truth model in the DEM, its run
# played through the virtual bin, drivers and recorder into bags), diagnoses each with `soilbin
# diagnose`, and prints hit rate, false-positive rate, error reduction and how the printed
# probability matches the hits. The tiny bed of test/data/twin/tiny (about 650 spheres; the demo's
# small bed is 1 500) keeps a case at a few minutes. Resumable case by case: a finished case is
# not run again, an interrupted one continues from the DEM evaluations in its run directory.
#   bench/diagnosis/run.sh [BUILD_DIR] [WORK_DIR]   (default build, build/bench_diagnosis)
#   CASES="capillary control_a" bench/diagnosis/run.sh   (a subset)
#   BASE=1 bench/diagnosis/run.sh   (the catalog with the base candidates, issue 15 item 6: the three
#   soil-soil base parameters as candidates of their own; work folder build/bench_diagnosis_base)
set -euo pipefail
cd "$(dirname "$0")/../.."
REPO="$(pwd)"
BUILD="$(cd "${1:-build}" && pwd)"
BASE="${BASE:-0}"
WORK="${2:-$BUILD/bench_diagnosis$([ "$BASE" = 1 ] && echo _base)}"
mkdir -p "$WORK"; WORK="$(cd "$WORK" && pwd)"
BIN="$BUILD/devel/lib/soilbin_twin"
TINY="$REPO/test/data/twin/tiny"
[ -x "$BIN/soilbin" ] || { echo "bench/diagnosis: $BIN/soilbin not built (make build)" >&2; exit 2; }

# The tiny pass set with absolute paths (a copy can then change its materials).
tinyCopy() {  # DIR [BASE_PARAMETER=VALUE] (a base truth: the soil-soil pair's value, e.g. rolling_friction_soil_soil=0.55)
  local dir="$1" truth="${2:-}"
  mkdir -p "$dir"
  cp "$REPO/config/dem/paper_materials_spheres.yaml" "$dir/materials.yaml"
  if [ -n "$truth" ]; then
    /usr/bin/python3 - "$dir/materials.yaml" "$truth" <<'PY'
import re, sys
path, truth = sys.argv[1], sys.argv[2]
name, value = truth.split("=")
keys = {"static_friction_soil_soil": "static_friction", "rolling_friction_soil_soil": "rolling_friction",
        "cohesion_energy_density_soil_soil_j_per_m3": "cohesion_energy_density_j_per_m3"}
assert name in keys, f"bench/diagnosis: base truth {name} is not one of {', '.join(keys)}"
text = open(path).read()
pat = r"(- \{material_a: sandy_soil, material_b: sandy_soil,[^}]*?" + keys[name] + r": )([0-9.eE+-]+)"
text, n = re.subn(pat, lambda m: m.group(1) + value, text, count=1, flags=re.S)
assert n == 1, f"soil-soil {keys[name]} not found"
open(path, "w").write(text)
PY
  fi
  for f in pass_set_tiny.yaml tiny_hp.yaml tiny_sweep.yaml tiny_vp.yaml tiny_scene.yaml compare_tiny.yaml; do
    sed -e "s#\.\./\.\./\.\./\.\./config/#$REPO/config/#g" \
        -e "s#materials_file: .*#materials_file: $dir/materials.yaml#" "$TINY/$f" > "$dir/$f"
  done
  sed -e "s#compare_file: .*#compare_file: $dir/compare_tiny.yaml#" \
      -e "s#pass_set_file: .*#pass_set_file: $dir/pass_set_tiny.yaml#" "$TINY/diagnosis_tiny.yaml" > "$dir/diagnosis.yaml"
  if [ "$BASE" = 1 ]; then  # after the catalog's last entry: the base candidates (changes of the scene's 0.49, 0.39, 4e5)
    /usr/bin/python3 - "$dir/diagnosis.yaml" <<'PY'
import sys
path = sys.argv[1]
lines = open(path).read().splitlines(keepends=True)
last = max(k for k, l in enumerate(lines) if l.lstrip().startswith("- {effect:"))
while not lines[last].rstrip().endswith("}"):
    last += 1
base = ["    - {effect: base, parameter: static_friction_soil_soil, step: 0.1, lower: -0.3, upper: 0.6}\n",
        "    - {effect: base, parameter: rolling_friction_soil_soil, step: 0.1, lower: -0.3, upper: 0.6}\n",
        "    - {effect: base, parameter: cohesion_energy_density_soil_soil_j_per_m3, step: 2.0e+5, lower: -3.0e+5, upper: 1.2e+6}\n"]
open(path, "w").write("".join(lines[:last + 1] + base + lines[last + 1:]))
PY
  fi
}

tinyCopy "$WORK/config"
SELECTED=" ${CASES:-} "
while read -r name seed kind truth; do
  [[ -z "$name" || "$name" == \#* ]] && continue
  [[ "$SELECTED" == "  " || "$SELECTED" == *" $name "* ]] || continue
  case_dir="$WORK/$name"
  if [ -f "$case_dir/result.yaml" ]; then echo "== $name: done before ($case_dir/result.yaml)"; continue; fi
  mkdir -p "$case_dir/data"
  if [ ! -f "$case_dir/data/vp.bag" ]; then
    echo "== $name: the measured pass set (truth: $kind $truth, bed seed $seed) through the chain"
    set_file="$WORK/config/pass_set_tiny.yaml"
    { echo "truth_model:"; echo "  seed: $seed"; echo "  effects:"; } > "$case_dir/data/truth_model.yaml"
    if [ "$kind" = base ]; then
      tinyCopy "$case_dir/truth_config" "$truth"
      set_file="$case_dir/truth_config/pass_set_tiny.yaml"
    elif [ "$truth" != - ]; then
      IFS=';' read -ra effs <<< "$truth"
      for e in "${effs[@]}"; do echo "    - \"$e\"" >> "$case_dir/data/truth_model.yaml"; done
    fi
    grep -q -- '- "' "$case_dir/data/truth_model.yaml" || sed -i 's/  effects:/  effects: []/' "$case_dir/data/truth_model.yaml"
    PASS_SET="$set_file" scripts/make_hidden_dataset.sh "$BUILD" "$case_dir/data" > "$case_dir/data.log" 2>&1 \
      || { tail -20 "$case_dir/data.log"; echo "bench/diagnosis: $name: making the data failed" >&2; exit 1; }
  fi
  echo "== $name: diagnosis"
  start=$(date +%s)
  "$BIN/soilbin" diagnose --config "$WORK/config/diagnosis.yaml" --horizontal "$case_dir/data/hp_sweep.bag" \
    --vertical "$case_dir/data/vp.bag" --fusion "$case_dir/data/fusion.yaml" --out "$case_dir/run" > "$case_dir/diagnose.log" 2>&1 \
    || { tail -20 "$case_dir/diagnose.log"; echo "bench/diagnosis: $name: the diagnosis failed" >&2; exit 1; }
  grep -E "^verdict:" "$case_dir/diagnose.log" | cut -c1-240
  { echo "name: $name"; echo "seed: $seed"; echo "kind: $kind"; echo "truth: \"$truth\""; echo "wall_s: $(( $(date +%s) - start ))"; } \
    > "$case_dir/result.yaml"
done < bench/diagnosis/cases.txt
/usr/bin/python3 bench/diagnosis/summarize.py "$WORK"
