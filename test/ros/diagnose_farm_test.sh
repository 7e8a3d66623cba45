#!/bin/bash
# SPDX-License-Identifier: MIT
# `soilbin diagnose` farmed out (twin/evaluation_farm.h, issue 16 item 4) on the tiny bed with
# the bundled hidden-effect bags (test/data/twin/tiny/diagnosis_farm.yaml, 14 DEM evaluations):
#  1. serial, `--processes 2` and `mpirun -np 2` give the same evaluations (file by file, byte
#     by byte), the same ledger, selection and calibration logs, in rank 0's run directory and
#     in rank 1's; every evaluation is computed once, and each process computes some;
#  2. a farm rank killed mid-run stops the run with an error naming the rank, the signal and its
#     log; the evaluations finished before are kept, and the rerun reuses them and ends with the
#     serial run's results;
#  3. bad farm settings are named before any DEM step.
#   diagnose_farm_test.sh SOILBIN_EXE BUILD_DIR
set -uo pipefail
SOILBIN="$1"; BUILD="$2"
SRC="$(cd "$(dirname "$0")/../.." && pwd)"
WORK="$BUILD/test_diagnose_farm"
rm -rf "$WORK"; mkdir -p "$WORK"
fail() { echo "FAIL: $*"; exit 1; }
command -v mpirun > /dev/null || fail "mpirun not found: install openmpi-bin (scripts/install_deps.sh)"
ARGS=(diagnose --config "$SRC/test/data/twin/tiny/diagnosis_farm.yaml" --horizontal "$SRC/data/hidden_effect/hp_sweep.bag"
      --vertical "$SRC/data/hidden_effect/vp.bag" --fusion "$SRC/data/hidden_effect/fusion.yaml")

expect_error() { # NAME PATTERN ENV... -- ARGS...
  local name="$1" pattern="$2"; shift 2
  local envs=(); while [ "$1" != "--" ]; do envs+=("$1"); shift; done; shift
  env "${envs[@]}" "$SOILBIN" "$@" > "$WORK/$name.out" 2>&1 && fail "$name: exit status 0"
  grep -qF -- "$pattern" "$WORK/$name.out" || { cat "$WORK/$name.out"; fail "$name: no '$pattern'"; }
  [ -e "$WORK/$name/evaluations" ] && fail "$name: a DEM evaluation ran"
  echo "ok: $name"
}
expect_error processes_zero "--processes: Value 0 not in range 1 to 256" -- "${ARGS[@]}" --out "$WORK/processes_zero" --processes 0
expect_error rank_outside "farm: SOILBIN_FARM_RANK = 2 must lie in 0 .. SOILBIN_FARM_SIZE - 1 = 1" \
  SOILBIN_FARM_RANK=2 SOILBIN_FARM_SIZE=2 SOILBIN_FARM_RUN=x -- "${ARGS[@]}" --out "$WORK/rank_outside"
expect_error rank_text "farm: OMPI_COMM_WORLD_SIZE = 'two' is not an integer" \
  OMPI_COMM_WORLD_RANK=0 OMPI_COMM_WORLD_SIZE=two -- "${ARGS[@]}" --out "$WORK/rank_text"
expect_error no_run_id "farm: 2 processes (PMI_RANK/PMI_SIZE) but no run id: set SOILBIN_FARM_RUN" \
  -u PMIX_NAMESPACE -u OMPI_MCA_ess_base_jobid -u SLURM_JOB_ID PMI_RANK=0 PMI_SIZE=2 -- "${ARGS[@]}" --out "$WORK/no_run_id"
expect_error processes_under_mpi "--processes 2 under a launcher that runs 2 processes already (OMPI_COMM_WORLD_RANK/OMPI_COMM_WORLD_SIZE)" \
  OMPI_COMM_WORLD_RANK=0 OMPI_COMM_WORLD_SIZE=2 PMIX_NAMESPACE=x -- "${ARGS[@]}" --out "$WORK/processes_under_mpi" --processes 2

run() { # NAME [LAUNCHER...] -- [EXTRA ARGS...]
  local name="$1"; shift
  local launch=(); while [ "$1" != "--" ]; do launch+=("$1"); shift; done; shift
  "${launch[@]}" "$SOILBIN" "${ARGS[@]}" --out "$WORK/$name" "$@" > "$WORK/$name.out" 2>&1 ||
    { tail -30 "$WORK/$name.out"; fail "$name: exit status $?"; }
  grep -q "^verdict:" "$WORK/$name.out" || { tail -30 "$WORK/$name.out"; fail "$name: no verdict"; }
  echo "ok: $name ran"
}
same_results() { # NAME DIR (against the serial run)
  local name="$1" dir="$2"
  for f in ledger.yaml selection.yaml calibration_log_capillary_cohesion.yaml calibration_log_soil_tool_friction.yaml; do
    cmp -s "$WORK/serial/$f" "$dir/$f" || fail "$name: $dir/$f differs from the serial run's"
  done
  echo "ok: $name: ledger, selection and calibration logs are the serial run's"
}
same_evaluations() { # NAME
  local name="$1"
  diff <(cd "$WORK/serial/evaluations" && ls) <(cd "$WORK/$name/evaluations" && ls) > /dev/null ||
    fail "$name: other evaluations than the serial run's"
  for f in "$WORK/serial/evaluations/"*.yaml; do
    cmp -s "$f" "$WORK/$name/evaluations/$(basename "$f")" || fail "$name: evaluation $(basename "$f") differs"
  done
  echo "ok: $name: the serial run's $(ls "$WORK/serial/evaluations" | wc -l) evaluations, byte by byte"
}
computed_once() { # NAME: each rank computed some, together each evaluation once
  local name="$1" total=0 n
  for r in 0 1; do
    n=$(sed -n 's/^computed: //p' "$WORK/$name/farm/rank_$r.done.yaml")
    [ "${n:-0}" -gt 0 ] || fail "$name: rank $r computed no evaluation"
    total=$((total + n))
  done
  [ "$total" -eq "$(ls "$WORK/serial/evaluations" | wc -l)" ] || fail "$name: $total evaluations computed, not each once"
  echo "ok: $name: each evaluation computed once ($total), by both ranks"
}

run serial --
[ "$(ls "$WORK/serial/evaluations" | wc -l)" -eq 14 ] || fail "serial: $(ls "$WORK/serial/evaluations" | wc -l) evaluations, 14 planned"
run processes -- --processes 2
same_evaluations processes; same_results processes "$WORK/processes"; same_results "processes rank 1" "$WORK/processes/farm/rank_1"
computed_once processes
grep -q "farm rank 1: " "$WORK/processes.out" || fail "processes: no tally of rank 1"
run mpirun mpirun --allow-run-as-root --oversubscribe -np 2 --
same_evaluations mpirun; same_results mpirun "$WORK/mpirun"; same_results "mpirun rank 1" "$WORK/mpirun/farm/rank_1"
computed_once mpirun
grep -q "rank 0 of 2 (OMPI_COMM_WORLD_RANK/OMPI_COMM_WORLD_SIZE)" "$WORK/mpirun.out" || fail "mpirun: not a farm of 2"

# 2. A rank killed once it has stored an evaluation.
"$SOILBIN" "${ARGS[@]}" --out "$WORK/killed" --processes 2 > "$WORK/killed.out" 2>&1 &
parent=$!
for _ in $(seq 600); do
  [ "$(ls "$WORK/killed/evaluations" 2> /dev/null | grep -c '\.yaml$')" -ge 2 ] && break
  sleep 0.5
done
child=$(pgrep -P "$parent" | head -1)
[ -n "$child" ] || fail "killed: no child process of $parent"
kill -KILL "$child"
wait "$parent" && fail "killed: exit status 0 with a killed rank"
grep -qE "farm rank 1 \(process $child\) was killed by signal 9; its log .*/killed/farm/rank_1.log" "$WORK/killed.out" ||
  { tail -5 "$WORK/killed.out"; fail "killed: the error does not name rank 1, the signal and its log"; }
kept=$(ls "$WORK/killed/evaluations" | grep -c '\.yaml$')
[ "$kept" -ge 2 ] || fail "killed: only $kept evaluations kept"
echo "ok: killed: the killed rank named, $kept evaluations kept"
run killed -- --processes 2
grep -q "resuming in $WORK/killed" "$WORK/killed.out" || fail "killed: the rerun did not resume"
same_evaluations killed; same_results "killed, rerun" "$WORK/killed"
reused=$(sed -n 's/^read: //p' "$WORK/killed/farm/rank_0.done.yaml")
computed=$(( $(sed -n 's/^computed: //p' "$WORK/killed/farm/rank_0.done.yaml") + $(sed -n 's/^computed: //p' "$WORK/killed/farm/rank_1.done.yaml") ))
[ "$computed" -le $((14 - kept)) ] || fail "killed: the rerun computed $computed evaluations, $kept were kept"
echo "ok: killed: the rerun computed $computed and reused the $kept kept"
echo "all diagnose farm checks passed"
