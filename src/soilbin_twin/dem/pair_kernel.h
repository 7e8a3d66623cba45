// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Internal to the engine (simulation.cpp): the particle-particle contact law of
/// contact_law.h evaluated for a chunk of touching contacts at once, four contacts per SIMD
/// vector (GCC vector extensions; AVX2 when the CPU has it, else SSE2 pairs).
///
/// Bitwise contract: every lane performs exactly the IEEE operations of contactForce() for
/// DampingMode::kTangential and a rolling model without history (kConstantTorque, kNone),
/// in the same order (Eigen's 3-vector dot/squaredNorm are (x + y) + z, its cross product
/// the textbook one), branches become selects. No FMA contraction (-ffp-contract=off, no
/// -mfma), so results equal the scalar path to the bit on any x86-64 (tests pin a hash).
///
/// Layout: structure of arrays with row stride `cap` (a multiple of 4): in[f * cap + c] is
/// input field f of contact c, out[f * cap + c] output field f. Padding lanes up to the
/// next multiple of 4 must hold finite copies of a real contact (their output is ignored).

#include <cstdint>

#include "soilbin_twin/dem/contact_law.h"

namespace soilbin_twin::dem::detail {

/// Per material pair constants, computed exactly as contactForce() computes them.
struct KernelCoef {
  double k1_per_radius = 0.0;  ///< 5 min(Y1, Y2) [Pa]
  double k2_over_k1 = 1.0;     ///< 1 / e^2
  double d0_factor = 0.0;      ///< 1 - 1 / (k2/k1): residual overlap per overlap on the K1 branch
  double mu_s = 0.0;
  double stiffness_factor = 0.0;
  double damping2 = 0.0;       ///< damping_factor * 2
  double cohesion = 0.0;       ///< k [J/m^3]
  double mu_r = 0.0;
};

enum KernelIn : int {
  kDx, kDy, kDz, kD2,                 // x_i - x_j and its squared norm
  kRi, kRj,                           // radii [m]
  kRstar, kCt,                        // r* = r_i r_j / (r_i + r_j) [m], c_t = 2 damping sqrt(m* k_t) [kg/s] (per list entry)
  kVix, kViy, kViz, kVjx, kVjy, kVjz,  // velocities [m/s]
  kWix, kWiy, kWiz, kWjx, kWjy, kWjz,  // angular velocities [rad/s]
  kH0, kH1, kH2, kH3,                 // history: d0, xi (3)
  kInFields
};
enum KernelOut : int {
  kFx, kFy, kFz,      // force on i [N]
  kTix, kTiy, kTiz,   // a_i x F (torque on i about its centre) [N m]
  kTjx, kTjy, kTjz,   // a_j x F (j receives minus this) [N m]
  kFs, kDelta,        // hysteretic spring force [N], overlap [m]
  kO0, kO1, kO2, kO3,  // new history
  kOverlapFlag,        // 1 if delta > max_overlap_fraction min(r_i, r_j) or the centres coincide, else 0
  kOutFields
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
  const KernelCoef* coef = nullptr; ///< table indexed by cpair
  double dt = 0.0;
  double cohesion_area_c = 0.0;     ///< A = (c r*) delta - q delta^2: c = 4 pi (EDEM original), pi (V2), 2 pi (lens)
  double cohesion_area_q = 0.0;     ///< q: pi / 4 for the lens, else 0 (cohesionArea())
  double max_overlap_fraction = 1.0;  ///< blow-up guard (SimulationConfig)
};

/// Sets the sphere-pair coefficients c, q of cohesionArea(model, r*, delta, false).
inline void setCohesionArea(CohesionArea model, PairKernelArgs& ka) {
  constexpr double kPi = 3.14159265358979323846;
  ka.cohesion_area_c = model == CohesionArea::kEdemOriginal ? 4.0 * kPi : model == CohesionArea::kLens ? 2.0 * kPi : kPi;
  ka.cohesion_area_q = model == CohesionArea::kLens ? 0.25 * kPi : 0.0;
}

/// The row stride the engine's chunks use (Simulation: 1024 list entries + the longest
/// row); the kernels have a copy of their loop with this stride as a constant.
constexpr int kPairChunkStride = 1092;

void pairKernelGeneric(const PairKernelArgs& chunk);  ///< SSE2 (x86-64 baseline) or scalar lanes
void pairKernelAvx2(const PairKernelArgs& chunk);     ///< only call when the CPU has AVX2
/// The fastest variant this CPU runs.
void pairKernel(const PairKernelArgs& chunk);

}  // namespace soilbin_twin::dem::detail
