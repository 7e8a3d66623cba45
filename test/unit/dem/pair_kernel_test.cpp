// SPDX-License-Identifier: MIT
// The SIMD pair kernel (src/soilbin_twin/dem/engine/pair_kernel.h) against the scalar contact law
// contactForce(): bit for bit, for the baseline build and (where the CPU has it) the AVX2
// build, over random touching pairs with and without history, sticking and sliding, with
// and without cohesion, coincident centres included, without and with the EPSD rolling
// spring (capped and not, mu_r = 0 lanes among others). Then whole runs: the SIMD path
// against the scalar pair loop (SimulationConfig::simd_pair_kernel), same state hash.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cstring>
#include <random>
#include <vector>

#include "dem_test_util.h"
#include "soilbin_twin/dem/contact_law.h"
#include "soilbin_twin/dem/engine/pair_kernel.h"

namespace soilbin_twin::dem {
namespace {

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

struct Pair {
  Eigen::Vector3d d, vi, vj, wi, wj;
  double ri, rj, mi, mj, h[kHistorySizeEpsd];
  int p;
};

void runKernelCase(void (*kernel)(const detail::PairKernelArgs&), const char* name,
                   CohesionArea area = CohesionArea::kEdemOriginal, RollingModel rolling = RollingModel::kConstantTorque) {
  const bool epsd = rolling == RollingModel::kEpsd;
  const int hs = epsd ? kHistorySizeEpsd : kHistorySizeBase;
  std::mt19937_64 rng(20261213);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  // two material pairs: one without cohesion, one with (the paper's soil-soil values)
  std::vector<PairCoefficients> pc(2);
  pc[0].k1_per_radius = 5.0 * 2.3e6; pc[0].k2_over_k1 = 1.0 / (0.5 * 0.5); pc[0].mu_s = 0.6;
  pc[0].mu_r = 0.3; pc[0].damping_factor = 0.3; pc[0].stiffness_factor = 0.85; pc[0].cohesion = 0.0;
  pc[1] = pc[0];
  pc[1].cohesion = 3.0e4; pc[1].mu_s = 0.2; pc[1].damping_factor = 0.05;
  if (epsd) pc[0].mu_r = 0.0;  // no rolling spring in those lanes (mixed with pair 1 in the non-uniform chunk)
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
      // the rolling spring torque: new, small, near the cap mu_r R* F_s (about 6e-3 N m), beyond it
      for (int s = 4; s < kHistorySizeEpsd; ++s) q.h[s] = kind == 0 ? 0.0 : (kind == 1 ? 1e-4 : kind == 2 ? 4e-3 : 2e-2) * u(rng);
      q.p = uniform ? 1 : static_cast<int>(rng() % 2);
    }
    const int cap = (n + 3) & ~3;
    std::vector<double> in(static_cast<size_t>(epsd ? detail::kInFieldsEpsd : detail::kInFields) * cap),
        out(static_cast<size_t>(epsd ? detail::kOutFieldsEpsd : detail::kOutFields) * cap);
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
      if (epsd)
        for (int s = 4; s < kHistorySizeEpsd; ++s) put(detail::kH4 + s - 4, q.h[s]);
      cp[c] = q.p;
    }
    detail::PairKernelArgs ka;
    ka.n = n; ka.cap = cap; ka.in = in.data(); ka.out = out.data(); ka.cpair = cp.data();
    ka.uniform = uniform != 0; ka.pair = 1; ka.coef = kc.data(); ka.dt = dt;
    ka.cohesion_area = area;
    ka.epsd = epsd;
    ka.max_overlap_fraction = 0.3;
    ka.contact_out = contact_out.data();
    kernel(ka);
    ContactModelOptions opt;  // kTangential
    opt.cohesion_area = area;
    opt.rolling_model = rolling;
    int slid = 0, capped = 0, rolling_free = 0;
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
      double h[kHistorySizeEpsd];
      std::copy(q.h, q.h + kHistorySizeEpsd, h);
      ContactResult res;
      contactForce(pc[q.p], opt, g, dt, h, res);
      const Eigen::Vector3d ti = ai.cross(res.force) + res.torque_i, tj = aj.cross(res.force) + res.torque_i;
      auto o = [&](int f) { return out[static_cast<size_t>(f) * cap + c]; };
      for (int a = 0; a < 3; ++a) {
        EXPECT_TRUE(sameBits(o(detail::kFx + a), res.force[a])) << name << " contact " << c << " F" << a;
        EXPECT_TRUE(sameBits(o(detail::kTix + a), ti[a])) << name << " contact " << c << " Ti" << a;
        EXPECT_TRUE(sameBits(o(detail::kTjx + a), tj[a])) << name << " contact " << c << " Tj" << a;
      }
      for (int s = 0; s < hs; ++s)
        EXPECT_TRUE(sameBits(o(s < 4 ? detail::kO0 + s : detail::kO4 + s - 4), h[s])) << name << " contact " << c << " history " << s;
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
      if (epsd && pc[q.p].mu_r == 0.0) ++rolling_free;
      else if (epsd && res.torque_i.norm() >= 0.999999 * pc[q.p].mu_r * g.r_star * res.normal_spring) ++capped;
    }
    EXPECT_GT(slid, 10) << "the cases should include sliding contacts";
    EXPECT_LT(slid, n - 10) << "the cases should include sticking contacts";
    if (epsd) {
      EXPECT_GT(capped, 10) << "the cases should include capped rolling springs";
      EXPECT_LT(capped, n - rolling_free - 10) << "the cases should include rolling springs below the cap";
      EXPECT_GT(rolling_free, uniform ? -1 : 10) << "the non-uniform chunk should mix in lanes without rolling friction";
    }
  }
}

TEST(PairKernel, BaselineBuildEqualsScalarContactLawBitwise) {
  runKernelCase(&detail::pairKernelGeneric, "baseline");
  runKernelCase(&detail::pairKernelGeneric, "baseline lens", CohesionArea::kLens);
  runKernelCase(&detail::pairKernelGeneric, "baseline v2", CohesionArea::kEdemV2);
  runKernelCase(&detail::pairKernelGeneric, "baseline epsd", CohesionArea::kEdemOriginal, RollingModel::kEpsd);
  runKernelCase(&detail::pairKernelGeneric, "baseline epsd lens", CohesionArea::kLens, RollingModel::kEpsd);
}

TEST(PairKernel, Avx2BuildEqualsScalarContactLawBitwise) {
#if defined(__x86_64__) && defined(__GNUC__)
  if (!__builtin_cpu_supports("avx2")) GTEST_SKIP() << "CPU without AVX2";
  runKernelCase(&detail::pairKernelAvx2, "avx2");
  runKernelCase(&detail::pairKernelAvx2, "avx2 lens", CohesionArea::kLens);
  runKernelCase(&detail::pairKernelAvx2, "avx2 epsd lens", CohesionArea::kLens, RollingModel::kEpsd);
#else
  GTEST_SKIP() << "not x86-64";
#endif
}

// A small bed in a box under gravity (walls, cohesion, friction): two soil materials, the
// second without rolling friction (chunks of mixed material pairs, lanes without the
// rolling spring), started packed with random velocities and spins. Returns the state hash
// after `steps`.
uint64_t runBox(ContactModelOptions model, int threads, bool simd, int steps) {
  MaterialTable t = test::paperTable();
  t.addMaterial(Material{"soil_b", 2600.0, 2.1e9, 7.5e8, 0.4, 1.5e7});
  t.setPair(2, 2, PairParameters{0.5, 0.4, 0.0, 0.3, 0.85, 2.0e5});
  t.setPair(0, 2, PairParameters{0.55, 0.45, 0.0, 0.4, 0.85, 3.0e5});
  t.setPair(1, 2, PairParameters{0.6, 0.6, 0.0, 0.5, 0.85, 0.0});
  SimulationConfig cfg;
  cfg.model = model;
  cfg.threads = threads;
  cfg.simd_pair_kernel = simd;
  cfg.initial_overlap_tolerance_m = 5e-5;
  Simulation sim(t, cfg);
  const double side = 0.08;
  sim.addPlane(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), 1);
  sim.addPlane(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), 1);
  sim.addPlane(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitY(), 1);
  sim.addPlane(Eigen::Vector3d(side, side, 0), -Eigen::Vector3d::UnitX(), 1);
  sim.addPlane(Eigen::Vector3d(side, side, 0), -Eigen::Vector3d::UnitY(), 1);
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double r = 0.004, spacing = 2 * r - 4e-5;
  int c = 0;
  for (int iz = 0; iz < 6; ++iz)
    for (int iy = 0; iy < 9; ++iy)
      for (int ix = 0; ix < 9; ++ix, ++c)
        sim.addSphere(Eigen::Vector3d(r + 1e-4 + ix * spacing, r + 1e-4 + iy * spacing, r + iz * spacing),
                      r - 1.5e-5 * (1.0 + u(rng)), c % 5 == 0 ? 2 : 0, Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.1,
                      Eigen::Vector3d(u(rng), u(rng), u(rng)) * 20.0);
  sim.step(steps);
  EXPECT_GT(sim.stats().touching_pairs, sim.sphereCount() / 2) << "the bed should be in contact";
  return sim.stateHash();
}

// The SIMD path evaluates the law of the scalar pair loop in the same order and sums in
// the same order on the same row blocks: the same state, to the bit, for the paper's
// model and for LIGGGHTS' (EPSD rolling, lens cohesion area), at 1 and 2 threads.
TEST(PairKernel, SimdPathEqualsScalarPairLoopBitwise) {
  ContactModelOptions paper;
  ContactModelOptions liggghts;
  liggghts.cohesion_area = CohesionArea::kLens;
  liggghts.rolling_model = RollingModel::kEpsd;
  ContactModelOptions epsd_original;
  epsd_original.rolling_model = RollingModel::kEpsd;
  const std::pair<const char*, ContactModelOptions> models[] = {{"paper", paper}, {"liggghts", liggghts},
                                                                {"epsd", epsd_original}};
  for (const auto& [name, model] : models)
    for (int threads : {1, 2}) {
      const uint64_t simd = runBox(model, threads, true, 1000), scalar = runBox(model, threads, false, 1000);
      EXPECT_EQ(simd, scalar) << name << " model, " << threads << " threads";
    }
}

}  // namespace
}  // namespace soilbin_twin::dem
