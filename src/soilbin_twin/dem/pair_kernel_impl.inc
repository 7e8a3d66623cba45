// SPDX-License-Identifier: MIT
// Body of the SIMD particle-pair kernel (pair_kernel.h), compiled once per instruction set:
// pair_kernel.cpp (x86-64 baseline) and pair_kernel_avx2.cpp (-mavx2). Define
// SOILBIN_PAIR_KERNEL_NAME before including. Everything else here has internal linkage,
// so the two builds never mix. Each statement mirrors one line of contactForce()
// (contact_law.h) or of the scalar pair setup in Simulation::Impl::pairPhase(); keep them in step.

#include <cstring>

#include "soilbin_twin/dem/pair_kernel.h"

namespace soilbin_twin::dem::detail {
namespace {

typedef double vd __attribute__((vector_size(32)));
typedef long long vm __attribute__((vector_size(32)));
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

// The body, with the row stride a compile-time constant (kS > 0: every field at a fixed
// offset, no stride arithmetic or spilled field pointers) or ch.cap at run time (kS = 0).
template <int kS>
void kernelBody(const PairKernelArgs& ch) {
  const int S = kS > 0 ? kS : ch.cap;
  const double* in = ch.in;
  double* out = ch.out;
  const vd zero = splat(0.0), one = splat(1.0), half = splat(0.5);
  const vd dt = splat(ch.dt), coh_c = splat(ch.cohesion_area_c), coh_q = splat(ch.cohesion_area_q), maxov = splat(ch.max_overlap_fraction);
  vd k1pr = zero, k2k1 = zero, d0f = zero, mus = zero, sf = zero, df2 = zero, coh = zero;
  auto coefLanes = [&](int c) {
    if (ch.uniform) {
      const KernelCoef& q = ch.coef[ch.pair];
      k1pr = splat(q.k1_per_radius); k2k1 = splat(q.k2_over_k1); d0f = splat(q.d0_factor);
      mus = splat(q.mu_s); sf = splat(q.stiffness_factor); df2 = splat(q.damping2); coh = splat(q.cohesion);
      return;
    }
    for (int l = 0; l < 4; ++l) {
      const KernelCoef& q = ch.coef[ch.cpair[c + l]];
      k1pr[l] = q.k1_per_radius; k2k1[l] = q.k2_over_k1; d0f[l] = q.d0_factor;
      mus[l] = q.mu_s; sf[l] = q.stiffness_factor; df2[l] = q.damping2; coh[l] = q.cohesion;
    }
  };
  if (ch.uniform) coefLanes(0);
  for (int c = 0; c < ch.n; c += 4) {
    auto I = [&](int f) { return ld(in + static_cast<size_t>(f) * S + c); };
    auto O = [&](int f, vd v) { st(out + static_cast<size_t>(f) * S + c, v); };
    if (!ch.uniform) coefLanes(c);
    const vd dx = I(kDx), dy = I(kDy), dz = I(kDz), d2 = I(kD2);
    const vd ri = I(kRi), rj = I(kRj);
    // geometry (pairForces): dist, overlap, unit normal j -> i, lever arms
    const vd rs = ri + rj;
    const vd dist = vsqrt(d2);
    const vd delta = rs - dist;
    const vm pos = dist > zero;
    const vd nx = pos ? dx / dist : zero, ny = pos ? dy / dist : zero, nz = pos ? dz / dist : one;
    const vd si = -(ri - half * delta), sj = rj - half * delta;
    const vd aix = si * nx, aiy = si * ny, aiz = si * nz;
    const vd ajx = sj * nx, ajy = sj * ny, ajz = sj * nz;
    // v_rel = v_i + w_i x a_i - v_j - w_j x a_j
    const vd wix = I(kWix), wiy = I(kWiy), wiz = I(kWiz), wjx = I(kWjx), wjy = I(kWjy), wjz = I(kWjz);
    const vd vrx = ((I(kVix) + (wiy * aiz - wiz * aiy)) - I(kVjx)) - (wjy * ajz - wjz * ajy);
    const vd vry = ((I(kViy) + (wiz * aix - wix * aiz)) - I(kVjy)) - (wjz * ajx - wjx * ajz);
    const vd vrz = ((I(kViz) + (wix * aiy - wiy * aix)) - I(kVjz)) - (wjx * ajy - wjy * ajx);
    const vd rstar = I(kRstar);  // ri * rj / rs, fixed per list entry (Simulation::Impl::entryConstants)
    // hysteretic spring: F = max(0, min(K1 d, K2 (d - d0)))
    const vd k1 = k1pr * rstar;
    const vd k2 = k1 * k2k1;
    const vd d0 = I(kH0);
    const vd f_load = k1 * delta;
    const vd f_unload = k2 * (delta - d0);
    const vm loading = f_load <= f_unload;
    const vd fs = loading ? f_load : ((zero < f_unload) ? f_unload : zero);
    O(kO0, loading ? delta * d0f : d0);
    const vd vn = (vrx * nx + vry * ny) + vrz * nz;
    // linear cohesion F = k A, A = (c r*) delta - q delta^2 (q = 0 leaves the first term exact)
    const vd fn = (coh > zero) ? fs - coh * ((coh_c * rstar) * delta - coh_q * (delta * delta)) : fs;
    // tangential spring, rotated into the tangent plane, with the Coulomb cap
    const vd vtx = vrx - vn * nx, vty = vry - vn * ny, vtz = vrz - vn * nz;
    vd xx = I(kH1), xy = I(kH2), xz = I(kH3);
    const vd xi2 = (xx * xx + xy * xy) + xz * xz;
    const vd xd = (xx * nx + xy * ny) + xz * nz;
    const vd px = xx - xd * nx, py = xy - xd * ny, pz = xz - xd * nz;
    const vd nn2 = (px * px + py * py) + pz * pz;
    const vm has_xi = xi2 > zero, has_nn = nn2 > zero;
    const vd scale = vsqrt(xi2 / nn2);
    xx = has_xi ? (has_nn ? px * scale : px) : xx;
    xy = has_xi ? (has_nn ? py * scale : py) : xy;
    xz = has_xi ? (has_nn ? pz * scale : pz) : xz;
    xx = xx + vtx * dt; xy = xy + vty * dt; xz = xz + vtz * dt;
    const vd kt = sf * k1;
    const vd ct = I(kCt);  // df2 * sqrt(m* kt), fixed per list entry
    const vd mkt = -kt;
    vd ftx = mkt * xx - ct * vtx, fty = mkt * xy - ct * vty, ftz = mkt * xz - ct * vtz;
    const vd cap = mus * fs;
    const vd ft2 = (ftx * ftx + fty * fty) + ftz * ftz;
    const vm slip = ft2 > cap * cap;
    if ((slip[0] | slip[1] | slip[2] | slip[3]) != 0) {  // sliding lanes only (skips 1 sqrt + 4 div)
      const vd fac = (ft2 > zero) ? cap / vsqrt(ft2) : zero;
      ftx = slip ? ftx * fac : ftx; fty = slip ? fty * fac : fty; ftz = slip ? ftz * fac : ftz;
      xx = slip ? (-(ftx + ct * vtx)) / kt : xx;
      xy = slip ? (-(fty + ct * vty)) / kt : xy;
      xz = slip ? (-(ftz + ct * vtz)) / kt : xz;
    }
    O(kO1, xx); O(kO2, xy); O(kO3, xz);
    const vd fx = fn * nx + ftx, fy = fn * ny + fty, fz = fn * nz + ftz;
    O(kFx, fx); O(kFy, fy); O(kFz, fz);
    // a x F + torque_i (zero without a rolling spring), as pairForces adds them
    O(kTix, (aiy * fz - aiz * fy) + zero); O(kTiy, (aiz * fx - aix * fz) + zero); O(kTiz, (aix * fy - aiy * fx) + zero);
    O(kTjx, (ajy * fz - ajz * fy) + zero); O(kTjy, (ajz * fx - ajx * fz) + zero); O(kTjz, (ajx * fy - ajy * fx) + zero);
    O(kFs, fs);
    O(kDelta, delta);
    // blow-up guard of pairForces: delta > maxov min(r_i, r_j) || !(dist > 0)
    const vd rmin = (rj < ri) ? rj : ri;
    O(kOverlapFlag, ((delta > maxov * rmin) | (d2 > zero ? vm{0, 0, 0, 0} : vm{-1, -1, -1, -1})) ? one : zero);
  }
}

}  // namespace

void SOILBIN_PAIR_KERNEL_NAME(const PairKernelArgs& ch) {
  if (ch.cap == kPairChunkStride) kernelBody<kPairChunkStride>(ch);
  else kernelBody<0>(ch);
}

}  // namespace soilbin_twin::dem::detail
