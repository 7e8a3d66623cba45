#!/bin/bash
# SPDX-License-Identifier: MIT
# Benchmark of the soilbin DEM engine against Debian's LIGGGHTS on the same scene: the
# settled 20 000-sphere bed that LIGGGHTS deposits with the decks of bench/dem/liggghts/
# (in.deposit), with the tine of in.bench_tool pulled at 0.5 m/s, 0.15 m deep,
# dt = 9.2e-6 s (geometry and models: bench/dem/README.md). Our engine runs at 1 and 2
# OpenMP threads on the very bed LIGGGHTS deposited (bed_xyzr.txt), LIGGGHTS at 1 and 2
# MPI ranks, in REPS alternating rounds (medians reported). Prints particle-steps/s, bytes
# per particle, the ratios and the tool forces:
# ours with the paper's EDEM contact model, ours with the LIGGGHTS decks' model
# (config/dem/bench_scene_liggghts_model.yaml) and LIGGGHTS', side by side. Each round also
# runs ours at 2 threads with one catalog contact effect on (EFFECT, default
# rate_dependent_damping, which acts on every contact) and prints its rate next to the
# baseline's and their ratio (goal: >= 0.9).
# With BULK=1 it also deposits our own beds at 2900 and 2000 kg/m^3 and prints their bulk
# density (paper: 1402 and 1009 kg/m^3).
#
# Usage: [REPS=3] [EFFECT=TYPE:KEY=VALUE,...] bench/dem/run.sh [NSTEPS=2000] [BUILD_DIR=build of this checkout]
# The LIGGGHTS deposit (about 5 min) and our beds are cached between runs in a folder of
# $SOILBIN_BENCH_WORK (default /tmp/soilbin_dem_bench_run) named after the decks' checksum,
# so a changed deck deposits a new bed.
set -euo pipefail
NSTEPS=${1:-2000}
REPO=$(cd "$(dirname "$0")/../.." && pwd)
BUILD=$(cd "${2:-$REPO/build}" && pwd)
DECKS=$REPO/bench/dem/liggghts
DECKS_KEY=$(cat "$DECKS"/in.* "$DECKS"/make_tine_stl.sh | sha1sum | cut -c1-12)
WORK=${SOILBIN_BENCH_WORK:-/tmp/soilbin_dem_bench_run}/decks_$DECKS_KEY
BENCH=$BUILD/bench/dem/dem_bench
[ -x "$BENCH" ] || BENCH=$BUILD/devel/lib/soilbin_twin/dem_bench  # the catkin build (make bench)
[ -x "$BENCH" ] || BENCH=$BUILD/bench_dem/dem_bench  # a build driven from another top level
[ -x "$BENCH" ] || { echo "build dem_bench first: cmake --build $BUILD --target dem_bench" >&2; exit 1; }
command -v liggghts > /dev/null ||
  { echo "liggghts not found: install the Debian packages liggghts and openmpi-bin (scripts/install_deps.sh)" >&2; exit 1; }
mkdir -p "$WORK"
cp "$DECKS"/in.* "$WORK"/
cd "$WORK"
[ -f tine.stl ] || bash "$DECKS/make_tine_stl.sh" tine.stl
if [ ! -f bed.restart ]; then
  echo "LIGGGHTS deposit (once, about 5 min) ..."
  liggghts -in in.deposit -log log.deposit > out.deposit 2>&1
fi
[ -f bed_xyzr.txt ] || liggghts -in in.export_bed -log log.export > out.export 2>&1

loop_rate() {  # log file -> particle-steps/s from "Loop time of T on P procs for S steps with N atoms"
  grep -a "^Loop time of" "$1" | tail -1 | awk '{printf "%.4g", $12 * $9 / $4}'
}
force_stats() {  # file t_col fx_col fz_col t_from t_to -> "mean_fx mean_fz"
  awk -v tc="$2" -v xc="$3" -v zc="$4" -v a="$5" -v b="$6" \
    '!/^#/ && NF > 3 { t = $tc; if (t >= a && t <= b) { fx += $xc; fz += $zc; n++ } }
     END { if (n) printf "%.1f %.1f %d", fx / n, fz / n, n; else printf "nan nan 0" }' "$1"
}

T_END=$(awk -v n="$NSTEPS" 'BEGIN { printf "%.6f", n * 9.2e-6 }')
if [ "$NSTEPS" -ge 19600 ]; then TA=0.09; TB=0.18; else TA=$(awk -v t="$T_END" 'BEGIN { printf "%.6f", t / 2 }'); TB=$T_END; fi

# Both engines run REPS alternating rounds (1 thread, 1 rank, 2 threads, 2 ranks each):
# this machine's speed drifts by +-20 % over minutes, so each ratio compares runs made
# back to back, and the figures are medians over the rounds.
REPS=${REPS:-3}
EFFECT=${EFFECT:-rate_dependent_damping:viscosity_pa_s=1}
# OpenMP wait policy: the library's default unless OMP_WAIT_POLICY is set, as a user runs
# the engine (idle threads spin a while before they sleep, as MPI ranks busy-poll). On a
# machine shared with other jobs, OMP_WAIT_POLICY=PASSIVE keeps a spinning thread from
# taking the core its partner needs.
median() { tr ' ' '\n' | grep . | sort -g | awk '{a[NR] = $1} END { printf "%.4g", NR % 2 ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2 }'; }
field() { grep '^RESULT' "$1" | sed "s/.* $2=\([^ ]*\).*/\1/"; }
soilbin() {  # threads scene out force_file [dem_bench options]
  "$BENCH" --scene "$REPO/config/dem/$2" --bed-xyzr bed_xyzr.txt --zsurf 0.32 --dt 9.2e-6 --threads "$1" \
    --steps "$NSTEPS" --case tool --force-out "$4" "${@:5}" > "$3" 2>&1 || { cat "$3"; exit 1; }
}
declare -A ALL
echo "1-min load before: $(cut -d' ' -f1 /proc/loadavg) (other jobs on the machine slow both engines)"
echo "OpenMP wait policy: ${OMP_WAIT_POLICY:-the library default}; $REPS alternating rounds"
for r in $(seq "$REPS"); do
  soilbin 1 bench_scene.yaml out.soilbin_t1 force_soilbin_t1.txt
  liggghts -in in.bench_tool -var nsteps "$NSTEPS" -var ffile force_liggghts_np1.txt -log log.lig_np1 > out.lig_np1 2>&1
  soilbin 2 bench_scene.yaml out.soilbin_t2 force_soilbin_t2.txt
  soilbin 2 bench_scene.yaml out.soilbin_effect_t2 force_soilbin_effect_t2.txt --effect "$EFFECT"
  mpirun --allow-run-as-root -np 2 liggghts -in in.bench_tool -var nsteps "$NSTEPS" -var ffile force_liggghts_np2.txt \
    -log log.lig_np2 > out.lig_np2 2>&1
  s1=$(field out.soilbin_t1 psteps_per_s); s2=$(field out.soilbin_t2 psteps_per_s); e2=$(field out.soilbin_effect_t2 psteps_per_s)
  l1=$(loop_rate log.lig_np1); l2=$(loop_rate log.lig_np2)
  ALL[s1]+="$s1 "; ALL[s2]+="$s2 "; ALL[l1]+="$l1 "; ALL[l2]+="$l2 "; ALL[e2]+="$e2 "
  ALL[qe]+="$(awk -v a="$e2" -v b="$s2" 'BEGIN { printf "%.3f", a / b }') "
  ALL[c1]+="$(field out.soilbin_t1 psteps_per_cpu_s) "; ALL[c2]+="$(field out.soilbin_t2 psteps_per_cpu_s) "
  ALL[q1]+="$(awk -v a="$s1" -v b="$l1" 'BEGIN { printf "%.3f", a / b }') "
  ALL[q2]+="$(awk -v a="$s2" -v b="$l2" 'BEGIN { printf "%.3f", a / b }') "
  echo "round $r: soilbin $s1 / $s2, LIGGGHTS $l1 / $l2 p-steps/s (1 / 2 threads or ranks); soilbin with the effect $e2 (2 threads)"
done
BYTES=$(field out.soilbin_t2 bytes_per_particle)
# the same scene with the LIGGGHTS decks' contact model (bench_scene_liggghts_model.yaml):
# tells the engines' tool-force difference apart from the models'
soilbin 2 bench_scene_liggghts_model.yaml out.soilbin_ligmodel_t2 force_soilbin_ligmodel_t2.txt
declare -A RATE
for k in s1 s2 l1 l2 c1 c2 q1 q2 e2 qe; do RATE[$k]=$(echo "${ALL[$k]}" | median); done
RATE[m2]=$(field out.soilbin_ligmodel_t2 psteps_per_s)
LIG_BYTES=$(grep -a "Memory usage per processor" log.lig_np1 | tail -1 | awk '{printf "%.0f", $(NF-1) * 1048576 / 19910}')

echo "== soilbin DEM vs LIGGGHTS 3.8 (Debian), same bed, tine at 0.5 m/s, $NSTEPS steps, dt 9.2e-6 s =="
printf "%-32s %14s   %s\n" "engine (median of $REPS)" "p-steps/s" "rounds"
printf "%-32s %14s   %s\n" "soilbin, 1 thread" "${RATE[s1]}" "${ALL[s1]}" "soilbin, 2 threads" "${RATE[s2]}" "${ALL[s2]}" \
  "LIGGGHTS, 1 rank" "${RATE[l1]}" "${ALL[l1]}" "LIGGGHTS, 2 MPI ranks" "${RATE[l2]}" "${ALL[l2]}" \
  "soilbin, LIGGGHTS' model, 2 thr" "${RATE[m2]}" "(once)" \
  "soilbin, 2 thr, one effect" "${RATE[e2]}" "${ALL[e2]}"
echo "soilbin per CPU-second: 1 thread ${RATE[c1]}, 2 threads ${RATE[c2]} (N x steps / process CPU time)"
echo "1-min load after: $(cut -d' ' -f1 /proc/loadavg)"
echo "RATIO 1 thread / 1 rank = ${RATE[q1]} ; 2 threads / 2 ranks = ${RATE[q2]} (goal >= 3; medians of the rounds' ratios: ${ALL[q1]}/ ${ALL[q2]})"
echo "EFFECT $EFFECT at 2 threads: ${RATE[e2]} p-steps/s against the baseline's ${RATE[s2]}, ratio ${RATE[qe]} (goal >= 0.9; median of the rounds' ratios: ${ALL[qe]})"
echo "bytes per particle: soilbin ${BYTES} (all per-sphere and per-contact arrays, 2 threads); LIGGGHTS ~${LIG_BYTES} ('Memory usage per processor' / atoms, 1 rank)"
grep -a '^MEMORY' out.soilbin_t2 | sed 's/^MEMORY bytes_per_particle=[^ ]* /  soilbin by part (bytes per particle): /' || true
echo "tool force, mean over t = ${TA}-${TB} s (force on the tine, N; draft = -Fx):"
read -r a b n <<< "$(force_stats force_soilbin_t2.txt 1 3 5 "$TA" "$TB")"
printf "  %-24s Fx %8s  Fz %8s  (%s samples)\n" "soilbin (2 threads)" "$a" "$b" "$n"
read -r a b n <<< "$(force_stats force_soilbin_ligmodel_t2.txt 1 3 5 "$TA" "$TB")"
printf "  %-24s Fx %8s  Fz %8s  (%s samples)\n" "soilbin, LIGGGHTS' model" "$a" "$b" "$n"
read -r a b n <<< "$(force_stats force_liggghts_np2.txt 2 4 6 "$TA" "$TB")"
printf "  %-24s Fx %8s  Fz %8s  (%s samples)\n" "LIGGGHTS (2 ranks)" "$a" "$b" "$n"
echo "  (the paper's EDEM model: constant-torque rolling mu_r F_n R_i, EDEM cohesion area, soil-wall cohesion;"
echo "   LIGGGHTS' model: epsd rolling capped at mu_r F_n R*, lens area, no soil-wall cohesion: see bench_scene_liggghts_model.yaml)"

if [ "${BULK:-0}" = 1 ]; then
  echo "== bulk density of our own deposited beds (paper: 1402 at 2900 kg/m^3, 1009 at 2000 kg/m^3) =="
  for s in bench_scene bench_scene_2000; do
    "$BENCH" --scene "$REPO/config/dem/$s.yaml" --cache "$WORK/cache" --threads 2 --steps 0 --case bed | grep '^bed:'
  done
fi
