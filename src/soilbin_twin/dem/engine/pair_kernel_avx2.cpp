// SPDX-License-Identifier: MIT
// The pair kernel built for AVX2 (CMake adds -mavx2 -mno-fma -ffp-contract=off to this
// file only; dispatch in pair_kernel.cpp). Same operations as the baseline build, four
// lanes per instruction: bitwise identical results.
#if defined(__x86_64__) && defined(__GNUC__)
#define SOILBIN_PAIR_KERNEL_NAME pairKernelAvx2
#include "soilbin_twin/dem/engine/pair_kernel_body.inc"
#endif
