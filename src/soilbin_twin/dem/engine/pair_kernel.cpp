// SPDX-License-Identifier: MIT
// The pair kernel for the x86-64 baseline (SSE2) or any other target, and the dispatch.
#define SOILBIN_PAIR_KERNEL_NAME pairKernelGeneric
#include "soilbin_twin/dem/engine/pair_kernel_body.inc"

namespace soilbin_twin::dem::detail {

#if !(defined(__x86_64__) && defined(__GNUC__))
void pairKernelAvx2(const PairKernelArgs& chunk) { pairKernelGeneric(chunk); }
#endif

void pairKernel(const PairKernelArgs& chunk) {
#if defined(__x86_64__) && defined(__GNUC__)
  static const bool avx2 = __builtin_cpu_supports("avx2");
  if (avx2) return pairKernelAvx2(chunk);
#endif
  pairKernelGeneric(chunk);
}

}  // namespace soilbin_twin::dem::detail
