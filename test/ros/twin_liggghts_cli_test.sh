#!/bin/bash
# SPDX-License-Identifier: MIT
# `soilbin twin ... --engine liggghts` (docs/LIGGGHTS.md) on the recorded hidden-effect pass:
# the sweep scenario's job folder (--deck-only), the HP scenario refused for its buried sensor
# by file and key, option misuse named, and a short run at 2 MPI ranks on the LIGGGHTS test
# scene whose force table and run record read back (skipped, exit 77, without liggghts or mpirun).
# The cluster half (README.md "On a cluster"): the job folder's job.slurm with --ranks and
# --wall-time, a bad --wall-time refused, --collect on a folder that has not run named, and
# --collect on the run's folder giving the direct run's record.
#   twin_liggghts_cli_test.sh SOILBIN_EXE BUILD_DIR
set -uo pipefail
SOILBIN="$1"; BUILD="$2"
SRC="$(cd "$(dirname "$0")/../.." && pwd)"
WORK="$BUILD/test_twin_liggghts_cli"
BAG="$SRC/data/hidden_effect/hp_sweep.bag"
rm -rf "$WORK"; mkdir -p "$WORK"
fail() { echo "FAIL: $*"; exit 1; }
expect_error() { # NAME PATTERN ARGS...
  local name="$1" pattern="$2"; shift 2
  "$SOILBIN" twin "$@" > "$WORK/$name.out" 2>&1 && fail "$name: exit status 0"
  grep -qF -- "$pattern" "$WORK/$name.out" || { cat "$WORK/$name.out"; fail "$name: no '$pattern'"; }
  echo "ok: $name"
}

"$SOILBIN" twin "$BAG" --scenario "$SRC/config/twin/set_small_sweep.yaml" --engine liggghts --job-dir "$WORK/sweep" \
  --deck-only > "$WORK/sweep.out" 2>&1 || { cat "$WORK/sweep.out"; fail "sweep --deck-only"; }
for f in in.scene sweep_small_0.stl mapping.txt job.slurm README.txt job_inputs.yaml; do [ -s "$WORK/sweep/$f" ] || fail "sweep: no $f"; done
grep -q "linear" "$WORK/sweep/in.scene" || fail "sweep: no tool motion"
echo "ok: sweep deck"

"$SOILBIN" twin "$BAG" --scenario "$SRC/config/twin/set_small_sweep.yaml" --engine liggghts --job-dir "$WORK/sweep" \
  --deck-only --ranks 8 --wall-time 02:30:00 > "$WORK/sweep8.out" 2>&1 || { cat "$WORK/sweep8.out"; fail "sweep --ranks 8 --wall-time"; }
for want in "#SBATCH --job-name=set_small_sweep" "#SBATCH --ntasks=8" "#SBATCH --time=02:30:00" 'MPI_LAUNCH="${MPI_LAUNCH-srun --ntasks=8}"'; do
  grep -qxF -- "$want" "$WORK/sweep/job.slurm" || { cat "$WORK/sweep/job.slurm"; fail "job.slurm: no line '$want'"; }
done
grep -qF -- "--scenario $SRC/config/twin/set_small_sweep.yaml --engine liggghts" "$WORK/sweep/README.txt" || fail "README.txt: no collect command"
echo "ok: sweep job.slurm"
expect_error wall_time "--wall-time: wall time '2:30' is not of the form HH:MM:SS" \
  "$BAG" --scenario "$SRC/config/twin/set_small_sweep.yaml" --engine liggghts --job-dir "$WORK/wt" --deck-only --wall-time 2:30
[ ! -e "$WORK/wt" ] || fail "wall_time: a job folder was written"
expect_error collect_ranks "--collect reads a finished job folder: --deck-only, --ranks and --wall-time go with writing one" \
  "$BAG" --scenario "$SRC/config/twin/set_small_sweep.yaml" --engine liggghts --job-dir "$WORK/sweep" --collect --ranks 2 --out "$WORK/x.yaml"
expect_error collect_not_run "$WORK/sweep: no force_tool.txt (LIGGGHTS has not run in this folder, or the file was not copied back)" \
  "$BAG" --scenario "$SRC/config/twin/set_small_sweep.yaml" --engine liggghts --job-dir "$WORK/sweep" --collect --out "$WORK/x.yaml"
expect_error collect_other "$WORK/sweep/job_inputs.yaml: the job folder was written for other inputs" \
  "$BAG" --scenario "$SRC/config/twin/set_small_hp.yaml" --engine liggghts --job-dir "$WORK/sweep" --collect --out "$WORK/x.yaml"

expect_error hp_sensor "set_small_hp.yaml: key 'twin.place_sensor' = 'true' is refused by the LIGGGHTS deck" \
  "$BAG" --scenario "$SRC/config/twin/set_small_hp.yaml" --engine liggghts --job-dir "$WORK/hp" --deck-only
expect_error set "give --scenario TWIN.yaml" "$BAG" --set "$SRC/config/twin/pass_set_small.yaml" --engine liggghts --job-dir "$WORK/set" --out "$WORK/x.yaml"
expect_error no_job_dir "give --job-dir DIR" "$BAG" --scenario "$SRC/config/twin/set_small_sweep.yaml" --engine liggghts --out "$WORK/x.yaml"
expect_error job_dir_dem "--job-dir, --deck-only, --collect, --wall-time and --bed go with --engine liggghts" \
  "$BAG" --scenario "$SRC/config/twin/set_small_sweep.yaml" --job-dir "$WORK/x" --out "$WORK/x.yaml"

command -v liggghts > /dev/null && command -v mpirun > /dev/null || { echo "SKIP: liggghts or mpirun not installed"; exit 77; }
# the HP cone and body, 15 mm deep (the body reaches 30 mm below the axis), moved by the recorded sweep pass (tool: sweep matches the
# pass) through the 200-sphere test scene placed where the pass crosses; the sweep blade itself
# is as wide as this 0.08 m box and jams against its side walls
cat > "$WORK/tiny_sweep.yaml" << YAML
twin:
  scene_file: $SRC/test/data/twin/liggghts/deck_scene.yaml
  tool: sweep
  measured_meshes: [$SRC/config/tools/hp_cone.stl]
  other_meshes: [$SRC/config/tools/hp_body.stl]
  box_start_bin_x_m: 1.14
  tool_start_box_x_m: 0.02
  tool_end_margin_m: 0.05
  tool_depth_override_m: 0.015
  output_period_s: 0.01
  place_sensor: false
YAML
"$SOILBIN" twin "$BAG" --scenario "$WORK/tiny_sweep.yaml" --engine liggghts --job-dir "$WORK/run" --ranks 2 \
  --out "$WORK/run.yaml" > "$WORK/run.out" 2>&1 || { cat "$WORK/run.out"; fail "run at 2 ranks"; }
cat "$WORK/run.out"
head -1 "$WORK/run/force_tool.csv" | grep -qx "t_s,x_ref_m,fx_n,fy_n,fz_n" || fail "force table header"
[ "$(wc -l < "$WORK/run/force_tool.csv")" -ge 5 ] || fail "force table has fewer than 4 rows"
grep -q "source: liggghts_twin" "$WORK/run.yaml" || fail "run record: no source"
grep -q "columns: \[x_m, sweep_force_n\]" "$WORK/run.yaml" || fail "run record: no sweep force column"
echo "ok: run at 2 ranks"

"$SOILBIN" twin "$BAG" --scenario "$WORK/tiny_sweep.yaml" --engine liggghts --job-dir "$WORK/run" --collect \
  --out "$WORK/collected.yaml" > "$WORK/collect.out" 2>&1 || { cat "$WORK/collect.out"; fail "--collect of the run's folder"; }
grep -qF "collected from $WORK/run" "$WORK/collect.out" || { cat "$WORK/collect.out"; fail "--collect: no 'collected from'"; }
cmp "$WORK/run.yaml" "$WORK/collected.yaml" || fail "--collect gives another run record than the direct run"
echo "ok: --collect of the run's folder"
