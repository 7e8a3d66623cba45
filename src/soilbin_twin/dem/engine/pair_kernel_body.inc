// SPDX-License-Identifier: MIT
// Body of the SIMD particle-pair kernel (pair_kernel.h), compiled once per instruction set:
// pair_kernel.cpp (x86-64 baseline) and pair_kernel_avx2.cpp (-mavx2). Define
// SOILBIN_PAIR_KERNEL_NAME before including. Everything else here has internal linkage,
// so the two builds never mix. The arithmetic is the contact law's own (contact_law.h:
// spherePair(), normalAndTangential(), epsdRollingTorque()), instantiated for four lanes: this file only loads,
// stores and supplies the lane type.

#include <cstring>

#include "soilbin_twin/dem/engine/pair_kernel.h"

namespace soilbin_twin::dem::detail {
namespace {

typedef double vd __attribute__((vector_size(32)));
typedef double v2d __attribute__((vector_size(16)));

inline vd ld(const double* p) {
  vd r;
  std::memcpy(&r, p, sizeof(r));
  return r;
}
inline void st(double* p, vd v) { std::memcpy(p, &v, sizeof(v)); }
inline vd splat(double a) { return vd{a, a, a, a}; }
// Correctly rounded square root per lane (IEEE 754), so equal to std::sqrt.
inline vd vsqrt(vd a) {
#if defined(__AVX__)
  return __builtin_ia32_sqrtpd256(a);
#elif defined(__SSE2__)
  v2d lo, hi;
  std::memcpy(&lo, &a, 16);
  std::memcpy(&hi, reinterpret_cast<const char*>(&a) + 16, 16);
  lo = __builtin_ia32_sqrtpd(lo);
  hi = __builtin_ia32_sqrtpd(hi);
  vd r;
  std::memcpy(&r, &lo, 16);
  std::memcpy(reinterpret_cast<char*>(&r) + 16, &hi, 16);
  return r;
#else
  return vd{__builtin_sqrt(a[0]), __builtin_sqrt(a[1]), __builtin_sqrt(a[2]), __builtin_sqrt(a[3])};
#endif
}

// Four contacts per value (lane_math.h); internal linkage, so this build's instantiations
// of the law stay its own.
struct Lanes4 {
  using V = vd;
  using M = decltype(vd{} > vd{});  // the comparison's own mask type
  static SOILBIN_LANES_INLINE V splat(double a) { return vd{a, a, a, a}; }
  static SOILBIN_LANES_INLINE V sqrt(V a) { return vsqrt(a); }
  static SOILBIN_LANES_INLINE V select(M m, V a, V b) { return m ? a : b; }
  static SOILBIN_LANES_INLINE bool any(M m) { return (m[0] | m[1] | m[2] | m[3]) != 0; }
};
using V3 = Vec3<Lanes4>;

// The LawConstants of four contacts.
struct CoefLanes {
  vd k1_per_radius, k2_over_k1, d0_factor, mu_s, stiffness_factor, damping2, cohesion;
};

// The body, with the row stride a compile-time constant (kS > 0: every field at a fixed
// offset, no stride arithmetic or spilled field pointers) or ch.cap at run time (kS = 0),
// and with the EPSD rolling spring (kEpsd) or without.
template <int kS, bool kEpsd>
void kernelBody(const PairKernelArgs& ch) {
  const int S = kS > 0 ? kS : ch.cap;
  const double* in = ch.in;
  double* out = ch.out;
  double* geo = ch.contact_out;
  const vd zero = splat(0.0), one = splat(1.0);
  const vd dt = splat(ch.dt);
  CoefLanes q{zero, zero, zero, zero, zero, zero, zero};
  vd mu_r = zero;  // (kEpsd only)
  auto coefLanes = [&](int c) {
    if (ch.uniform) {
      const LawConstants& k = ch.coef[ch.pair];
      q = CoefLanes{splat(k.k1_per_radius), splat(k.k2_over_k1), splat(k.d0_factor), splat(k.mu_s),
                    splat(k.stiffness_factor), splat(k.damping2), splat(k.cohesion)};
      if constexpr (kEpsd) mu_r = splat(k.mu_r);
      return;
    }
    for (int l = 0; l < 4; ++l) {
      const LawConstants& k = ch.coef[ch.cpair[c + l]];
      q.k1_per_radius[l] = k.k1_per_radius; q.k2_over_k1[l] = k.k2_over_k1; q.d0_factor[l] = k.d0_factor;
      q.mu_s[l] = k.mu_s; q.stiffness_factor[l] = k.stiffness_factor; q.damping2[l] = k.damping2; q.cohesion[l] = k.cohesion;
      if constexpr (kEpsd) mu_r[l] = k.mu_r;
    }
  };
  if (ch.uniform) coefLanes(0);
  for (int c = 0; c < ch.n; c += 4) {
    auto I = [&](int f) { return ld(in + static_cast<size_t>(f) * S + c); };
    auto O = [&](int f, vd v) { st(out + static_cast<size_t>(f) * S + c, v); };
    if (!ch.uniform) coefLanes(c);
    SpherePair<Lanes4> g;
    spherePair<Lanes4>(V3{I(kDx), I(kDy), I(kDz)}, I(kD2), I(kRi), I(kRj), V3{I(kVix), I(kViy), I(kViz)},
                       V3{I(kWix), I(kWiy), I(kWiz)}, V3{I(kVjx), I(kVjy), I(kVjz)}, V3{I(kWjx), I(kWjy), I(kWjz)},
                       ch.max_overlap_fraction, g);
    vd d0 = I(kH0);
    V3 xi{I(kH1), I(kH2), I(kH3)};
    vd fs, fn;
    V3 f;
    const vd r_star = I(kRstar);
    normalAndTangential<Lanes4>(q, ch.cohesion_area, false, false, g.n, g.delta, r_star, zero, I(kCt), g.v_rel, dt,
                                d0, xi, fs, fn, f);
    O(kO0, d0); O(kO1, xi.x); O(kO2, xi.y); O(kO3, xi.z);
    O(kFx, f.x); O(kFy, f.y); O(kFz, f.z);
    // a x F + torque_i (the EPSD spring torque, else zero), as the scalar pair loop adds them
    V3 torque{zero, zero, zero};
    if constexpr (kEpsd) {
      V3 m{I(kH4), I(kH5), I(kH6)};
      torque = epsdRollingTorque<Lanes4>(mu_r, q.k1_per_radius * r_star, r_star, fs, g.n,
                                         V3{I(kWix), I(kWiy), I(kWiz)} - V3{I(kWjx), I(kWjy), I(kWjz)}, dt, m);
      O(kO4, m.x); O(kO5, m.y); O(kO6, m.z);
    }
    const V3 ti = cross(g.arm_i, f) + torque, tj = cross(g.arm_j, f) + torque;
    O(kTix, ti.x); O(kTiy, ti.y); O(kTiz, ti.z);
    O(kTjx, tj.x); O(kTjy, tj.y); O(kTjz, tj.z);
    O(kFs, fs);
    O(kDelta, g.delta);
    O(kOverlapFlag, g.too_deep ? one : zero);
    if (geo) {  // what the contact effects read (PairKernelArgs::contact_out)
      auto G = [&](int fld, vd v) { st(geo + static_cast<size_t>(fld) * S + c, v); };
      G(kNx, g.n.x); G(kNy, g.n.y); G(kNz, g.n.z);
      G(kVrx, g.v_rel.x); G(kVry, g.v_rel.y); G(kVrz, g.v_rel.z);
    }
  }
}

}  // namespace

void SOILBIN_PAIR_KERNEL_NAME(const PairKernelArgs& ch) {
  if (ch.epsd) {
    if (ch.cap == kPairChunkStride) kernelBody<kPairChunkStride, true>(ch);
    else kernelBody<0, true>(ch);
  } else {
    if (ch.cap == kPairChunkStride) kernelBody<kPairChunkStride, false>(ch);
    else kernelBody<0, false>(ch);
  }
}

}  // namespace soilbin_twin::dem::detail
