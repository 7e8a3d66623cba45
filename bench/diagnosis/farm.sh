#!/bin/bash
# SPDX-License-Identifier: MIT
# Speed-up of a farmed diagnosis (soilbin diagnose --processes N, twin/evaluation_farm.h): the
# same diagnosis serial and on N processes, in REPS alternating rounds, each in a fresh run
# directory (the beds are cached, so the rounds time the DEM evaluations and the loop). Prints
# each round's wall time, the medians and their ratio, and checks that every farmed run gave the
# serial run's ledger and selection.
#   [REPS=3] [PROCESSES=2] bench/diagnosis/farm.sh [BUILD_DIR] [CONFIG] [WORK_DIR]
# Defaults: build, test/data/twin/tiny/diagnosis_farm.yaml (14 evaluations on the tiny bed with
# the bundled hidden-effect bags), build/bench_diagnosis_farm.
set -euo pipefail
cd "$(dirname "$0")/../.."
REPO="$(pwd)"
BUILD="$(cd "${1:-build}" && pwd)"
CONFIG="$(realpath "${2:-$REPO/test/data/twin/tiny/diagnosis_farm.yaml}")"
WORK="${3:-$BUILD/bench_diagnosis_farm}"
REPS="${REPS:-3}"; PROCESSES="${PROCESSES:-2}"
SOILBIN="$BUILD/devel/lib/soilbin_twin/soilbin"
[ -x "$SOILBIN" ] || { echo "bench/diagnosis/farm.sh: $SOILBIN not built (make build)" >&2; exit 2; }
mkdir -p "$WORK"; WORK="$(cd "$WORK" && pwd)"
ARGS=(diagnose --config "$CONFIG" --horizontal "$REPO/data/hidden_effect/hp_sweep.bag"
      --vertical "$REPO/data/hidden_effect/vp.bag" --fusion "$REPO/data/hidden_effect/fusion.yaml")
timed() { # DIR [EXTRA...]: prints the wall time in seconds
  local dir="$1"; shift
  rm -rf "$dir"
  local t0; t0=$(date +%s.%N)
  "$SOILBIN" "${ARGS[@]}" --out "$dir" "$@" > "$dir.out" 2>&1 || { tail -20 "$dir.out" >&2; echo "FAILED: $dir" >&2; exit 1; }
  awk -v a="$(date +%s.%N)" -v b="$t0" 'BEGIN {print a - b}'
}
echo "bench/diagnosis/farm.sh: $CONFIG, serial against --processes $PROCESSES, $REPS rounds, $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
"$SOILBIN" "${ARGS[@]}" --out "$WORK/warm" > "$WORK/warm.out" 2>&1  # deposits the beds once
S=(); F=()
for r in $(seq "$REPS"); do
  s=$(timed "$WORK/serial_$r"); f=$(timed "$WORK/farm_$r" --processes "$PROCESSES")
  for file in ledger.yaml selection.yaml; do
    cmp -s "$WORK/serial_$r/$file" "$WORK/farm_$r/$file" || { echo "FAILED: round $r: $file differs" >&2; exit 1; }
  done
  printf "round %d: serial %.1f s, %d processes %.1f s, ratio %.2f\n" "$r" "$s" "$PROCESSES" "$f" "$(awk -v a="$s" -v b="$f" 'BEGIN {print a / b}')"
  S+=("$s"); F+=("$f")
done
median() { printf "%s\n" "$@" | sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }
ms=$(median "${S[@]}"); mf=$(median "${F[@]}")
printf "median: serial %.1f s, %d processes %.1f s: speed-up %.2f (same ledger and selection in every round); load %s\n" \
  "$ms" "$PROCESSES" "$mf" "$(awk -v a="$ms" -v b="$mf" 'BEGIN {print a / b}')" "$(cut -d' ' -f1-3 /proc/loadavg)"
