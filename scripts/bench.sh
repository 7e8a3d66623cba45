#!/bin/bash
# SPDX-License-Identifier: MIT
# make bench: the benchmarks (figures and ratios are printed; nothing here is a test).
#   scripts/bench.sh [BUILD_DIR] [DEM_STEPS]
#   - fusion: IMU samples processed per second and the ratio to real time
#   - dem: particle-steps/s at 1 and 2 threads, bytes per particle, and Debian's LIGGGHTS
#     on the same 20 000-sphere scene at 1 and 2 MPI ranks, with the ratio and tool forces
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD="${1:-build}"
STEPS="${2:-20000}"
echo "== fusion benchmark"
FUSION_BENCH="$BUILD/devel/lib/soilbin_twin/fusion_bench"
[ -x "$FUSION_BENCH" ] || FUSION_BENCH="$BUILD/bench/fusion/fusion_bench"  # core-only build
"$FUSION_BENCH"
echo
echo "== DEM benchmark against LIGGGHTS ($STEPS steps)"
bash bench/dem/run.sh "$STEPS" "$BUILD"
