// SPDX-License-Identifier: MIT
// The SIMD pair kernel (src/soilbin_twin/dem/engine/pair_kernel.h) against the scalar contact law
// contactForce(): bit for bit, for the baseline build and (where the CPU has it) the AVX2
// build, over random touching pairs with and without history, sticking and sliding, with
// and without cohesion, coincident centres included.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cstring>
#include <random>
#include <vector>

#include "soilbin_twin/dem/contact_law.h"
#include "soilbin_twin/dem/engine/pair_kernel.h"

namespace soilbin_twin::dem {
namespace {

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

struct Pair {
  Eigen::Vector3d d, vi, vj, wi, wj;
  double ri, rj, mi, mj, h[4];
  int p;
};

void runKernelCase(void (*kernel)(const detail::PairKernelArgs&), const char* name,
                   CohesionArea area = CohesionArea::kEdemOriginal) {
  std::mt19937_64 rng(20261213);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  // two material pairs: one without cohesion, one with (the paper's soil-soil values)
  std::vector<PairCoefficients> pc(2);
  pc[0].k1_per_radius = 5.0 * 2.3e6; pc[0].k2_over_k1 = 1.0 / (0.5 * 0.5); pc[0].mu_s = 0.6;
  pc[0].mu_r = 0.3; pc[0].damping_factor = 0.3; pc[0].stiffness_factor = 0.85; pc[0].cohesion = 0.0;
  pc[1] = pc[0];
  pc[1].cohesion = 3.0e4; pc[1].mu_s = 0.2; pc[1].damping_factor = 0.05;
  std::vector<LawConstants> kc = {lawConstants(pc[0]), lawConstants(pc[1])};
  const double dt = 9.2e-6;
  for (int uniform = 0; uniform < 2; ++uniform) {
    const int n = 203;  // not a multiple of 4: padding lanes
    std::vector<Pair> pairs(n);
    for (int c = 0; c < n; ++c) {
      Pair& q = pairs[c];
      q.ri = 0.007 + 0.0004 * u(rng);
      q.rj = 0.007 + 0.0004 * u(rng);
      const double ov = (0.5 + 0.5 * u(rng)) * 1e-3 * 0.3;
      Eigen::Vector3d dir(u(rng), u(rng), u(rng));
      dir.normalize();
      q.d = (q.ri + q.rj - ov) * dir;
      if (c == 7) q.d.setZero();  // coincident centres: the UnitZ fallback and the flag
      q.vi = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.2;
      q.vj = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.2;
      q.wi = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 20.0;
      q.wj = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 20.0;
      q.mi = 0.004 + 0.001 * u(rng);
      q.mj = 0.004 + 0.001 * u(rng);
      const int kind = c % 4;  // new contact, K1 branch history, unloading history, big spring (slides)
      q.h[0] = kind == 0 ? 0.0 : kind == 2 ? 0.8 * ov : 0.1 * ov;
      for (int s = 1; s < 4; ++s) q.h[s] = kind == 0 ? 0.0 : (kind == 3 ? 1e-3 : 1e-5) * u(rng);
      q.p = uniform ? 1 : static_cast<int>(rng() % 2);
    }
    const int cap = (n + 3) & ~3;
    std::vector<double> in(static_cast<size_t>(detail::kInFields) * cap), out(static_cast<size_t>(detail::kOutFields) * cap);
    std::vector<double> contact_out(static_cast<size_t>(detail::kContactOutFields) * cap);
    std::vector<int32_t> cp(cap);
    for (int c = 0; c < cap; ++c) {
      const Pair& q = pairs[std::min(c, n - 1)];
      auto put = [&](int f, double v) { in[static_cast<size_t>(f) * cap + c] = v; };
      put(detail::kDx, q.d.x()); put(detail::kDy, q.d.y()); put(detail::kDz, q.d.z()); put(detail::kD2, q.d.squaredNorm());
      put(detail::kRi, q.ri); put(detail::kRj, q.rj);
      const double rs = q.ri + q.rj, r_star = q.ri * q.rj / rs, m_star = q.mi * q.mj / (q.mi + q.mj);
      const double kt = kc[q.p].stiffness_factor * (kc[q.p].k1_per_radius * r_star);
      put(detail::kRstar, r_star); put(detail::kCt, kc[q.p].damping2 * std::sqrt(m_star * kt));
      for (int a = 0; a < 3; ++a) {
        put(detail::kVix + a, q.vi[a]); put(detail::kVjx + a, q.vj[a]);
        put(detail::kWix + a, q.wi[a]); put(detail::kWjx + a, q.wj[a]);
      }
      for (int s = 0; s < 4; ++s) put(detail::kH0 + s, q.h[s]);
      cp[c] = q.p;
    }
    detail::PairKernelArgs ka;
    ka.n = n; ka.cap = cap; ka.in = in.data(); ka.out = out.data(); ka.cpair = cp.data();
    ka.uniform = uniform != 0; ka.pair = 1; ka.coef = kc.data(); ka.dt = dt;
    ka.cohesion_area = area;
    ka.max_overlap_fraction = 0.3;
    ka.contact_out = contact_out.data();
    kernel(ka);
    ContactModelOptions opt;  // kTangential, kConstantTorque
    opt.cohesion_area = area;
    int slid = 0;
    for (int c = 0; c < n; ++c) {
      const Pair& q = pairs[c];
      // the scalar pair setup, written with Eigen here (the engine's is spherePair())
      const double rs = q.ri + q.rj;
      const double dist = std::sqrt(q.d.squaredNorm());
      ContactGeometry g;
      g.delta = rs - dist;
      g.n = dist > 0.0 ? Eigen::Vector3d(q.d / dist) : Eigen::Vector3d::UnitZ();
      const Eigen::Vector3d ai = -(q.ri - 0.5 * g.delta) * g.n;
      const Eigen::Vector3d aj = (q.rj - 0.5 * g.delta) * g.n;
      g.v_rel = q.vi + q.wi.cross(ai) - q.vj - q.wj.cross(aj);
      g.w_rel = q.wi - q.wj;
      g.r_star = q.ri * q.rj / rs;
      g.m_star = q.mi * q.mj / (q.mi + q.mj);
      double h[4] = {q.h[0], q.h[1], q.h[2], q.h[3]};
      ContactResult res;
      contactForce(pc[q.p], opt, g, dt, h, res);
      const Eigen::Vector3d ti = ai.cross(res.force) + res.torque_i, tj = aj.cross(res.force) + res.torque_i;
      auto o = [&](int f) { return out[static_cast<size_t>(f) * cap + c]; };
      for (int a = 0; a < 3; ++a) {
        EXPECT_TRUE(sameBits(o(detail::kFx + a), res.force[a])) << name << " contact " << c << " F" << a;
        EXPECT_TRUE(sameBits(o(detail::kTix + a), ti[a])) << name << " contact " << c << " Ti" << a;
        EXPECT_TRUE(sameBits(o(detail::kTjx + a), tj[a])) << name << " contact " << c << " Tj" << a;
      }
      for (int s = 0; s < 4; ++s) EXPECT_TRUE(sameBits(o(detail::kO0 + s), h[s])) << name << " contact " << c << " history " << s;
      EXPECT_TRUE(sameBits(o(detail::kFs), res.normal_spring)) << name << " contact " << c;
      EXPECT_TRUE(sameBits(o(detail::kDelta), g.delta)) << name << " contact " << c;
      for (int a = 0; a < 3; ++a) {  // what the contact effects read
        EXPECT_TRUE(sameBits(contact_out[static_cast<size_t>(detail::kNx + a) * cap + c], g.n[a])) << name << " contact " << c;
        EXPECT_TRUE(sameBits(contact_out[static_cast<size_t>(detail::kVrx + a) * cap + c], g.v_rel[a])) << name << " contact " << c;
      }
      const bool flag = g.delta > 0.3 * std::min(q.ri, q.rj) || !(dist > 0.0);
      EXPECT_EQ(o(detail::kOverlapFlag) != 0.0, flag) << name << " contact " << c;
      const double ftn = (res.force - res.normal_total * g.n).norm();
      if (ftn >= 0.999999 * pc[q.p].mu_s * res.normal_spring && res.normal_spring > 0) ++slid;
    }
    EXPECT_GT(slid, 10) << "the cases should include sliding contacts";
    EXPECT_LT(slid, n - 10) << "the cases should include sticking contacts";
  }
}

TEST(PairKernel, BaselineBuildEqualsScalarContactLawBitwise) {
  runKernelCase(&detail::pairKernelGeneric, "baseline");
  runKernelCase(&detail::pairKernelGeneric, "baseline lens", CohesionArea::kLens);
  runKernelCase(&detail::pairKernelGeneric, "baseline v2", CohesionArea::kEdemV2);
}

TEST(PairKernel, Avx2BuildEqualsScalarContactLawBitwise) {
#if defined(__x86_64__) && defined(__GNUC__)
  if (!__builtin_cpu_supports("avx2")) GTEST_SKIP() << "CPU without AVX2";
  runKernelCase(&detail::pairKernelAvx2, "avx2");
  runKernelCase(&detail::pairKernelAvx2, "avx2 lens", CohesionArea::kLens);
#else
  GTEST_SKIP() << "not x86-64";
#endif
}

}  // namespace
}  // namespace soilbin_twin::dem
