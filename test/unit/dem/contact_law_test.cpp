// SPDX-License-Identifier: MIT
// Closed-form checks of the hysteretic spring (docs/PHYSICS.md §1.1) on the whole engine: a
// head-on collision of two spheres and a sphere-wall impact, forces measured from the
// velocity change of each step (F = m dv / dt of the symplectic Euler update).
#include <gtest/gtest.h>

#include <algorithm>

#include "dem_test_util.h"
#include "soilbin_twin/dem/contact_law.h"
#include "soilbin_twin/dem/time_step.h"

namespace soilbin_twin::dem {
namespace {
using namespace test;

struct Collision {
  double peak_overlap = 0, peak_force = 0, residual_overlap = 0, contact_time = 0, rebound = 0;
};

// Two equal spheres r = 7 mm approach with relative speed v (or one sphere hits a plane).
Collision collide(double v, double e, bool wall, SimulationConfig cfg = noGravity(0.0), double damping = 0.0) {
  const double r = 0.007, rho = 2900.0;
  PairParameters p = bare(e);
  p.damping_factor = damping;
  MaterialTable t = paperTable(rho, p, p);
  const double m = sphereMass(rho, r);
  const double mstar = wall ? m : m / 2;
  const double k1 = 5.0 * (wall ? r : r / 2) * 1.0e7;
  const double tc = kPi / 2 * (std::sqrt(mstar / k1) + std::sqrt(mstar / (k1 / (e * e))));
  cfg.gravity_m_per_s2.setZero();
  cfg.time_step_s = tc / 4000.0;
  cfg.threads = 1;
  Simulation sim(t, cfg);
  const double gap = 1e-6;
  if (wall) {
    sim.addPlane(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), 1);
    sim.addSphere(Eigen::Vector3d(0, 0, r + gap), r, 0, Eigen::Vector3d(0, 0, -v));
  } else {
    sim.addSphere(Eigen::Vector3d(-r - gap / 2, 0, 0), r, 0, Eigen::Vector3d(v / 2, 0, 0));
    sim.addSphere(Eigen::Vector3d(r + gap / 2, 0, 0), r, 0, Eigen::Vector3d(-v / 2, 0, 0));
  }
  const double dt = sim.timeStep();
  Collision c;
  bool in_contact = false, unloading = false;
  double t_start = 0, prev_overlap = 0;
  double prev_force = 0;
  for (int s = 0; s < 200000; ++s) {
    const double vz0 = wall ? sim.velocities()[0].z() : sim.velocities()[0].x();
    sim.step();
    const double vz1 = wall ? sim.velocities()[0].z() : sim.velocities()[0].x();
    const double force = m * std::abs(vz1 - vz0) / dt;  // the force applied in this step
    // overlap at the start of this step (the state the force was computed from)
    const double overlap = prev_overlap;
    const Eigen::Vector3d& x0 = sim.positions()[0];
    prev_overlap = wall ? r - x0.z() : 2 * r - (sim.positions()[1] - x0).norm();
    if (force > 0 && !in_contact) { in_contact = true; t_start = sim.time() - dt; }
    if (in_contact) {
      if (force > c.peak_force) c.peak_force = force;
      c.peak_overlap = std::max(c.peak_overlap, overlap);
      if (force < prev_force) unloading = true;
      if (unloading && force == 0.0) {
        // linear interpolation of the zero crossing of the unloading line
        c.contact_time = sim.time() - dt - t_start;
        c.residual_overlap = overlap;
        break;
      }
    }
    prev_force = force;
  }
  const double vout = wall ? sim.velocities()[0].z() : (sim.velocities()[1] - sim.velocities()[0]).x();
  c.rebound = vout / v;
  return c;
}

TEST(HystereticSpring, ClosedFormsSphereSphere) {
  const double r = 0.007, rho = 2900, e = 0.6, v = 1.0;
  const double m = sphereMass(rho, r), mstar = m / 2, k1 = 5 * (r / 2) * 1e7, k2 = k1 / (e * e);
  const Collision c = collide(v, e, false);
  const double dmax = v * std::sqrt(mstar / k1);
  EXPECT_NEAR(c.peak_overlap / dmax, 1.0, 0.01);
  EXPECT_NEAR(c.peak_force / (v * std::sqrt(mstar * k1)), 1.0, 0.01);
  EXPECT_NEAR(c.residual_overlap / (dmax * (1 - e * e)), 1.0, 0.01);
  EXPECT_NEAR(c.contact_time / (kPi / 2 * (std::sqrt(mstar / k1) + std::sqrt(mstar / k2))), 1.0, 0.01);
  EXPECT_NEAR(c.rebound, e, 0.01 * e);
  // docs/PHYSICS.md §1.1 numbers: dmax = 0.109 mm, Fmax = 19.1 N, t_c = 274 us
  EXPECT_NEAR(dmax, 0.109e-3, 0.001e-3);
  EXPECT_NEAR(v * std::sqrt(mstar * k1), 19.1, 0.1);
}

TEST(HystereticSpring, ClosedFormsSphereWall) {
  const double r = 0.007, rho = 2900, e = 0.6, v = 1.0;
  const double m = sphereMass(rho, r), k1 = 5 * r * 1e7, k2 = k1 / (e * e);
  const Collision c = collide(v, e, true);
  const double dmax = v * std::sqrt(m / k1);
  EXPECT_NEAR(c.peak_overlap / dmax, 1.0, 0.01);
  EXPECT_NEAR(c.peak_force / (v * std::sqrt(m * k1)), 1.0, 0.01);
  EXPECT_NEAR(c.peak_force, 38.2, 0.4);
  EXPECT_NEAR(c.residual_overlap / (dmax * (1 - e * e)), 1.0, 0.01);
  EXPECT_NEAR(c.contact_time / (kPi / 2 * (std::sqrt(m / k1) + std::sqrt(m / k2))), 1.0, 0.01);
  EXPECT_NEAR(c.rebound, e, 0.01 * e);  // upward after the bounce
}

TEST(HystereticSpring, ReboundEqualsRestitutionAtSeveralSpeeds) {
  for (double e : {0.1, 0.6, 0.9})
    for (double v : {0.05, 0.5, 2.0, 5.0}) {
      const Collision c = collide(v, e, false);
      EXPECT_NEAR(c.rebound, e, 0.01 * e) << "e = " << e << ", v = " << v;
    }
}

TEST(HystereticSpring, TangentialDampingKeepsRestitution) {
  // damping factor 0.5 acts on the tangential motion only: head-on rebound is still e
  const Collision c = collide(1.0, 0.6, false, noGravity(0), 0.5);
  EXPECT_NEAR(c.rebound, 0.6, 0.006);
}

TEST(HystereticSpring, NormalDashpotLowersRestitution) {
  SimulationConfig cfg = noGravity(0);
  cfg.model.damping_mode = DampingMode::kTangentialAndNormal;
  const Collision c = collide(1.0, 0.6, false, cfg, 0.5);
  EXPECT_LT(c.rebound, 0.6 - 0.1);
  EXPECT_GT(c.rebound, 0.0);
}

TEST(HystereticSpring, UnloadAndReloadFollowK2Line) {
  PairCoefficients c;
  c.k1_per_radius = 5e7;
  c.k2_over_k1 = 1 / 0.36;
  ContactModelOptions o;
  double h[7] = {0};
  ContactGeometry g;
  g.n = Eigen::Vector3d::UnitX();
  g.r_star = 0.0035;
  g.m_star = 1e-3;
  g.v_rel.setZero();
  g.w_rel.setZero();
  ContactResult out;
  g.delta = 1e-4;
  contactForce(c, o, g, 1e-6, h, out);
  EXPECT_NEAR(out.normal_spring, c.k1_per_radius * g.r_star * 1e-4, 1e-9);
  EXPECT_NEAR(h[0], 1e-4 * (1 - 0.36), 1e-15);
  g.delta = 0.5e-4;  // unloading: on the K2 line
  contactForce(c, o, g, 1e-6, h, out);
  EXPECT_EQ(out.normal_spring, 0.0);  // below the residual overlap d0 = 0.64e-4
  EXPECT_NEAR(h[0], 0.64e-4, 1e-15);  // d0 frozen while unloading
  g.delta = 0.8e-4;  // reloading climbs K2 until it meets K1
  contactForce(c, o, g, 1e-6, h, out);
  EXPECT_NEAR(out.normal_spring, c.k1_per_radius * g.r_star / 0.36 * (0.8e-4 - 0.64e-4), 1e-9);
}

TEST(Cohesion, AreaModels) {
  const double rs = 0.0035, d = 1e-4;
  EXPECT_NEAR(cohesionArea(CohesionArea::kEdemOriginal, rs, d, false), 2 * kPi * 0.007 * d, 1e-15);
  EXPECT_NEAR(cohesionArea(CohesionArea::kEdemOriginal, 0.007, d, true), 2 * kPi * 0.007 * d, 1e-15);
  EXPECT_NEAR(cohesionArea(CohesionArea::kEdemV2, rs, d, false) * 4, cohesionArea(CohesionArea::kEdemOriginal, rs, d, false), 1e-15);
  EXPECT_NEAR(cohesionArea(CohesionArea::kEdemV2, 0.007, d, true) * 2, cohesionArea(CohesionArea::kEdemOriginal, 0.007, d, true), 1e-15);
  EXPECT_NEAR(cohesionArea(CohesionArea::kLens, 0.007, d, true), kPi * (2 * 0.007 * d - d * d), 1e-15);
}

// The lens area is the circle where the undeformed spheres intersect (LIGGGHTS sjkr):
// a^2 = (-D+ri-rj)(-D-ri+rj)(-D+ri+rj)(D+ri+rj) / (4 D^2) at centre distance D. Exact for
// equal spheres; within 0.5 % for a radius ratio of 1.06 (the paper's 6.965-7.35 mm).
TEST(Cohesion, LensAreaIsTheGeometricIntersectionCircle) {
  for (const auto& [ri, rj] : {std::pair{0.007, 0.007}, std::pair{0.006965, 0.00735}, std::pair{0.005, 0.01}}) {
    for (double d : {1e-6, 1e-5, 1e-4, 5e-4}) {
      const double D = ri + rj - d;
      const double a2 = (-D + ri - rj) * (-D - ri + rj) * (-D + ri + rj) * (D + ri + rj) / (4 * D * D);
      const double rs = ri * rj / (ri + rj);
      const double tol = ri == rj ? 1e-12 : (ri / rj > 0.9 ? 5e-3 : 5e-2);
      EXPECT_NEAR(cohesionArea(CohesionArea::kLens, rs, d, false) / (kPi * a2), 1.0, tol) << ri << " " << rj << " " << d;
    }
  }
}

TEST(Cohesion, AttractionReducesNormalForce) {
  PairCoefficients c;
  c.k1_per_radius = 5e7;
  c.k2_over_k1 = 1 / 0.36;
  c.cohesion = 4e5;
  ContactModelOptions o;
  double h[7] = {0};
  ContactGeometry g;
  g.n = Eigen::Vector3d::UnitZ();
  g.r_star = 0.0035;
  g.m_star = 1e-3;
  g.delta = 1e-4;
  g.v_rel.setZero();
  g.w_rel.setZero();
  ContactResult out;
  contactForce(c, o, g, 1e-6, h, out);
  EXPECT_NEAR(out.normal_total, out.normal_spring - 4e5 * 2 * kPi * 0.007 * 1e-4, 1e-9);
  EXPECT_NEAR(out.force.z(), out.normal_total, 1e-12);
}

TEST(TimeStep, RayleighMatchesPaper) {
  // paper: 20 % of T_R = 9.1827e-6 s (2900 kg/m^3) and 7.6258e-6 s (2000 kg/m^3), R = 7 mm
  EXPECT_NEAR(0.2 * rayleighTimeStep(0.007, 2900, 7.5e8, 0.4), 9.1827e-6, 1e-10);
  EXPECT_NEAR(0.2 * rayleighTimeStep(0.007, 2000, 7.5e8, 0.4), 7.6258e-6, 1e-10);
  EXPECT_THROW(rayleighTimeStep(-1, 2900, 7.5e8, 0.4), std::invalid_argument);
}

TEST(TimeStep, EngineUsesFractionOfRayleigh) {
  SimulationConfig cfg;
  Simulation sim(paperTable(), cfg);
  sim.addSphere(Eigen::Vector3d::Zero(), 0.007, 0);
  EXPECT_NEAR(sim.timeStep(), 9.1827e-6, 1e-10);
}

TEST(TimeStep, UnstableStepRefusedWithNumbers) {
  SimulationConfig cfg;
  cfg.time_step_s = 2e-4;
  Simulation sim(paperTable(), cfg);
  sim.addPlane(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), 1);
  sim.addSphere(Eigen::Vector3d(0, 0, 0.01), 0.007, 0);
  try {
    sim.step();
    FAIL() << "unstable step accepted";
  } catch (const UnstableTimeStepError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("0.0002"), std::string::npos) << w;
    EXPECT_NE(w.find("N/m"), std::string::npos) << w;
    EXPECT_NE(w.find("sandy_soil"), std::string::npos) << w;
  }
}

}  // namespace
}  // namespace soilbin_twin::dem
