// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// The arithmetic the contact law (contact_law.h) is written in, so that one text of the law
/// serves the scalar engine and the SIMD pair kernel (engine/pair_kernel.h).
///
/// A lane type L says what one value is: ScalarLanes (below) holds one contact in a double;
/// the kernel's lane type holds four contacts in a GCC vector of doubles. Each L provides
///   V, M             the value and the mask (comparison result) type,
///   splat(a)         a constant in every lane,
///   sqrt(a)          the correctly rounded square root per lane (IEEE 754, = std::sqrt),
///   select(m, a, b)  a where m holds, else b, per lane,
///   any(m)           whether m holds in some lane.
/// Vec3<L> is a 3-vector of V with the operations of Eigen's Vector3d in the same IEEE
/// order: dot and squaredNorm are (x + y) + z, cross the textbook formula, s * v and v / s
/// per component. No FMA: every file that evaluates the law is built without contraction
/// into fused multiply-adds where it matters (engine/ kernels: -ffp-contract=off; the x86-64
/// baseline has no FMA instruction), so both instantiations give the same bits.
///
/// Linkage: every template here is instantiated with the lane type as an argument. The
/// kernel's lane type lives in an unnamed namespace of each kernel build (SSE2, AVX2), so
/// those instantiations have internal linkage and the linker never merges the AVX2 code into
/// the baseline build.

#include <cmath>

#define SOILBIN_LANES_INLINE __attribute__((always_inline)) inline

namespace soilbin_twin::dem::detail {

/// One contact per value (the scalar engine).
struct ScalarLanes {
  using V = double;
  using M = bool;
  static SOILBIN_LANES_INLINE V splat(double a) { return a; }
  static SOILBIN_LANES_INLINE V sqrt(V a) { return std::sqrt(a); }
  static SOILBIN_LANES_INLINE V select(M m, V a, V b) { return m ? a : b; }
  static SOILBIN_LANES_INLINE bool any(M m) { return m; }
};

template <class L>
struct Vec3 {
  typename L::V x, y, z;
};

template <class L>
SOILBIN_LANES_INLINE Vec3<L> operator+(const Vec3<L>& a, const Vec3<L>& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
template <class L>
SOILBIN_LANES_INLINE Vec3<L> operator-(const Vec3<L>& a, const Vec3<L>& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
template <class L>
SOILBIN_LANES_INLINE Vec3<L> operator-(const Vec3<L>& a) {
  return {-a.x, -a.y, -a.z};
}
template <class L>
SOILBIN_LANES_INLINE Vec3<L> operator*(typename L::V s, const Vec3<L>& a) {
  return {s * a.x, s * a.y, s * a.z};
}
template <class L>
SOILBIN_LANES_INLINE Vec3<L> operator/(const Vec3<L>& a, typename L::V s) {
  return {a.x / s, a.y / s, a.z / s};
}
template <class L>
SOILBIN_LANES_INLINE typename L::V dot(const Vec3<L>& a, const Vec3<L>& b) {
  return (a.x * b.x + a.y * b.y) + a.z * b.z;
}
template <class L>
SOILBIN_LANES_INLINE typename L::V squaredNorm(const Vec3<L>& a) {
  return (a.x * a.x + a.y * a.y) + a.z * a.z;
}
template <class L>
SOILBIN_LANES_INLINE Vec3<L> cross(const Vec3<L>& a, const Vec3<L>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class L>
SOILBIN_LANES_INLINE Vec3<L> select(typename L::M m, const Vec3<L>& a, const Vec3<L>& b) {
  return {L::select(m, a.x, b.x), L::select(m, a.y, b.y), L::select(m, a.z, b.z)};
}

}  // namespace soilbin_twin::dem::detail
