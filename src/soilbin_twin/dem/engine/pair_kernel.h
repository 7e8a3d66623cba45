// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Internal to the engine (the pair pass): the particle-particle contact law of
/// contact_law.h evaluated for a chunk of touching contacts at once, four contacts per SIMD
/// vector (GCC vector extensions; AVX2 when the CPU has it, else SSE2 pairs).
///
/// Bitwise contract: the kernel instantiates the law's own templates (spherePair(),
/// normalAndTangential(), with RollingModel::kEpsd epsdRollingTorque()) for four lanes, for
/// DampingMode::kTangential and any rolling model (kConstantTorque's magnitudes are the pair
/// pass's, from the kernel's kFs and kDelta); the scalar engine instantiates them for one
/// double. Same IEEE operations in the same order, branches as selects, no FMA contraction
/// (-ffp-contract=off, no -mfma): results equal the scalar path to the bit on any x86-64
/// (test dem_pair_kernel_test; the pinned golden hash).
///
/// Layout: structure of arrays with row stride `cap` (a multiple of 4): in[f * cap + c] is
/// input field f of contact c, out[f * cap + c] output field f. Padding lanes up to the
/// next multiple of 4 must hold finite copies of a real contact (their output is ignored).

#include <cstdint>

#include "soilbin_twin/dem/contact_law.h"

namespace soilbin_twin::dem::detail {

enum KernelIn : int {
  kDx, kDy, kDz, kD2,                 // x_i - x_j and its squared norm
  kRi, kRj,                           // radii [m]
  kRstar, kCt,                        // r* = r_i r_j / (r_i + r_j) [m], c_t = 2 damping sqrt(m* k_t) [kg/s] (per list entry)
  kVix, kViy, kViz, kVjx, kVjy, kVjz,  // velocities [m/s]
  kWix, kWiy, kWiz, kWjx, kWjy, kWjz,  // angular velocities [rad/s]
  kH0, kH1, kH2, kH3,                 // history: d0, xi (3)
  kInFields,
  // only with PairKernelArgs::epsd (RollingModel::kEpsd): the rolling spring torque (3)
  kH4 = kInFields, kH5, kH6,
  kInFieldsEpsd
};
enum KernelOut : int {
  kFx, kFy, kFz,      // force on i [N]
  kTix, kTiy, kTiz,   // a_i x F + M (torque on i about its centre; M the EPSD torque, else 0) [N m]
  kTjx, kTjy, kTjz,   // a_j x F + M (j receives minus this) [N m]
  kFs, kDelta,        // hysteretic spring force [N], overlap [m]
  kO0, kO1, kO2, kO3,  // new history
  kOverlapFlag,        // 1 if delta > max_overlap_fraction min(r_i, r_j) or the centres coincide, else 0
  kOutFields,
  kO4 = kOutFields, kO5, kO6,  // only with PairKernelArgs::epsd: the new rolling spring torque
  kOutFieldsEpsd
};
enum KernelContactOut : int {  // only with PairKernelArgs::contact_out (contact effects)
  kNx, kNy, kNz,       // unit normal j -> i
  kVrx, kVry, kVrz,    // contact-point velocity of i minus j [m/s]
  kContactOutFields
};

/// One chunk of touching particle pairs, as the kernel sees it: plain pointers only, so
/// the AVX2 build instantiates no inline library code that the linker could merge with
/// (and hand to) the baseline build.
struct PairKernelArgs {
  int n = 0;    ///< contacts
  int cap = 0;  ///< row stride, multiple of 4
  const double* in = nullptr;
  double* out = nullptr;
  const int32_t* cpair = nullptr;   ///< material-pair index per contact (padding included)
  bool uniform = true;              ///< every contact has material pair `pair`
  int pair = 0;
  const LawConstants* coef = nullptr;  ///< table indexed by cpair
  double dt = 0.0;
  CohesionArea cohesion_area = CohesionArea::kEdemOriginal;
  /// RollingModel::kEpsd: the history has 7 fields (in: kH0 ... kH6, out: kO0 ... kO6, rows
  /// up to kInFieldsEpsd and kOutFieldsEpsd) and the torques include the spring torque.
  bool epsd = false;
  double max_overlap_fraction = 1.0;  ///< blow-up guard (SimulationConfig)
  /// Non-null: also write the KernelContactOut fields (stride cap) for the contact effects.
  double* contact_out = nullptr;
};

/// The row stride the engine's chunks use (Simulation: 1024 list entries + the longest
/// row); the kernels have a copy of their loop with this stride as a constant.
constexpr int kPairChunkStride = 1092;

void pairKernelGeneric(const PairKernelArgs& chunk);  ///< SSE2 (x86-64 baseline) or scalar lanes
void pairKernelAvx2(const PairKernelArgs& chunk);     ///< only call when the CPU has AVX2
/// The fastest variant this CPU runs.
void pairKernel(const PairKernelArgs& chunk);

}  // namespace soilbin_twin::dem::detail
