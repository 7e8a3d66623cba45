// SPDX-License-Identifier: MIT
// Engine-level checks: free fall, Chung & Ooi (2011) model-independent tests, sliding to
// rolling, rolling resistance, conservation laws, bad input and blow-up diagnostics.
#include <gtest/gtest.h>

#include "dem_test_util.h"
#include "soilbin_twin/dem/time_step.h"

namespace soilbin_twin::dem {
namespace {
using namespace test;

TEST(FreeFall, MatchesDiscreteAndContinuousClosedForm) {
  SimulationConfig cfg;
  cfg.time_step_s = 2e-5;
  cfg.threads = 1;
  Simulation sim(paperTable(), cfg);
  sim.addSphere(Eigen::Vector3d(0, 0, 10), 0.007, 0, Eigen::Vector3d(0.3, 0, 0));
  const int n = 20000;
  sim.step(n);
  const double g = 9.81, dt = 2e-5, t = n * dt;
  // symplectic Euler: z_n = z0 - g dt^2 n (n + 1) / 2
  EXPECT_NEAR(sim.positions()[0].z(), 10 - g * dt * dt * n * (n + 1) / 2.0, 1e-9);
  EXPECT_NEAR(sim.positions()[0].z(), 10 - 0.5 * g * t * t, g * dt * t);
  EXPECT_NEAR(sim.velocities()[0].z(), -g * t, 1e-9);
  EXPECT_NEAR(sim.positions()[0].x(), 0.3 * t, 1e-9);
}

// Chung & Ooi Test 7: two spheres, spins +-w0 chosen so that their contact points move
// together: no relative slip, so no tangential force. Spin and tangential COM velocity
// must come out unchanged (e = 0.5, mu = 0.4, Al alloy-like mass; HSCM stiffness).
TEST(ChungOoi, Test7SpinningSpheresNoTangentialForce) {
  const double r = 0.1;
  MaterialTable t;
  t.addMaterial(Material{"al", 2700, 7.0e10, 2.63e10, 0.33, 1.0e8});
  t.setPair(0, 0, PairParameters{0.5, 0.4, 0.0, 0.5, 0.85, 0.0});
  Simulation sim(t, noGravity(2e-6));
  const double w0 = 10.0;
  sim.addSphere(Eigen::Vector3d(-r - 1e-5, 0, 0), r, 0, Eigen::Vector3d(0.2, 0, 0), Eigen::Vector3d(0, 0, w0));
  sim.addSphere(Eigen::Vector3d(r + 1e-5, 0, 0), r, 0, Eigen::Vector3d(-0.2, 0, 0), Eigen::Vector3d(0, 0, -w0));
  bool touched = false;
  for (int s = 0; s < 20000; ++s) {
    sim.step();
    touched = touched || sim.stats().touching_pairs > 0;
    if (touched && sim.stats().touching_pairs == 0) break;
  }
  ASSERT_TRUE(touched);
  EXPECT_NEAR(sim.angularVelocities()[0].z(), w0, 1e-9);
  EXPECT_NEAR(sim.angularVelocities()[1].z(), -w0, 1e-9);
  EXPECT_NEAR(sim.velocities()[0].y(), 0.0, 1e-12);
  EXPECT_NEAR(sim.velocities()[0].x(), -0.5 * 0.2, 0.002);  // rebound e = 0.5
}

// Chung & Ooi Tests 4-6, gross sliding limit (model independent): a sphere hits a plane at
// angle theta from the normal with tan(theta) > 3.5 mu (1 + e): the friction impulse is
// mu (1 + e) m v_n, so v_t' = v_t - mu (1 + e) v_n and w' = 2.5 mu (1 + e) v_n / R.
TEST(ChungOoi, ObliqueImpactSlidingLimit) {
  const double r = 0.0025, mu = 0.092, e = 0.98;
  MaterialTable t;
  t.addMaterial(Material{"alox", 4000, 3.8e11, 1.54e11, 0.23, 1.0e9});
  t.setPair(0, 0, PairParameters{e, mu, 0.0, 0.5, 0.85, 0.0});
  for (double theta_deg : {45.0, 60.0, 80.0}) {
    Simulation sim(t, noGravity(2e-9));
    sim.addPlane(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), 0);
    const double th = theta_deg * kPi / 180, v = 3.9;
    const double vn = v * std::cos(th), vt = v * std::sin(th);
    sim.addSphere(Eigen::Vector3d(0, 0, r + 1e-7), r, 0, Eigen::Vector3d(vt, 0, -vn));
    bool touched = false;
    for (int s = 0; s < 200000; ++s) {
      sim.step();
      touched = touched || sim.stats().geometry_contacts > 0;
      if (touched && sim.stats().geometry_contacts == 0) break;
    }
    ASSERT_TRUE(touched);
    const double et = sim.velocities()[0].x() / vt;
    EXPECT_NEAR(et, 1 - mu * (1 + e) / std::tan(th), 0.01) << theta_deg;
    EXPECT_NEAR(sim.velocities()[0].z() / vn, e, 0.01 * e) << theta_deg;
    // spin about +y for motion in +x on a floor below: w' = +2.5 mu (1+e) vn / R
    EXPECT_NEAR(sim.angularVelocities()[0].y() / (2.5 * mu * (1 + e) * vn / r), 1.0, 0.01) << theta_deg;
  }
}

TEST(SlidingToRolling, FinalSpeedIsFiveSeventhsOfInitial) {
  const double r = 0.007, mu = 0.3, v0 = 1.0;
  MaterialTable t = paperTable(2900, bare(0.6), PairParameters{0.6, mu, 0.0, 0.5, 0.85, 0.0});
  SimulationConfig cfg;
  cfg.time_step_s = 2e-6;
  cfg.threads = 1;
  Simulation sim(t, cfg);
  sim.addPlane(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), 1);
  const double m = sphereMass(2900, r);
  const double k1 = 5 * r * 1e7;
  sim.addSphere(Eigen::Vector3d(0, 0, r - m * 9.81 / k1), r, 0, Eigen::Vector3d(v0, 0, 0));
  const double t_roll = 2 * v0 / (7 * mu * 9.81);
  sim.step(static_cast<int64_t>(2.0 * t_roll / 2e-6));
  EXPECT_NEAR(sim.velocities()[0].x() / v0, 5.0 / 7.0, 0.01);
  EXPECT_NEAR(sim.angularVelocities()[0].y() * r / sim.velocities()[0].x(), 1.0, 0.01);  // rolls
}

// EDEM standard rolling friction on a rolling sphere: (I/R^2 + m) a = -mu_r m g, so the
// deceleration is 5/7 mu_r g.
TEST(RollingFriction, ConstantTorqueDecelerationIsFiveSeventhsMuRG) {
  const double r = 0.007, mur = 0.05;
  MaterialTable t = paperTable(2900, bare(0.6), PairParameters{0.6, 0.7, mur, 0.5, 0.85, 0.0});
  SimulationConfig cfg;
  cfg.time_step_s = 2e-6;
  cfg.threads = 1;
  Simulation sim(t, cfg);
  sim.addPlane(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), 1);
  const double m = sphereMass(2900, r), k1 = 5 * r * 1e7;
  const double v0 = 0.5;
  sim.addSphere(Eigen::Vector3d(0, 0, r - m * 9.81 / k1), r, 0, Eigen::Vector3d(v0, 0, 0), Eigen::Vector3d(0, v0 / r, 0));
  sim.step(5000);  // settle the tangential spring
  const double va = sim.velocities()[0].x();
  sim.step(50000);  // 0.1 s
  const double vb = sim.velocities()[0].x();
  EXPECT_NEAR((va - vb) / 0.1, 5.0 / 7.0 * mur * 9.81, 0.02 * 5.0 / 7.0 * mur * 9.81);
}

TEST(RollingFriction, ConstantTorqueDoesNotReverseSpin) {
  MaterialTable t = paperTable(2900, bare(0.6), PairParameters{0.6, 0.7, 0.6, 0.5, 0.85, 0.0});
  SimulationConfig cfg;
  cfg.time_step_s = 5e-6;
  cfg.threads = 1;
  Simulation sim(t, cfg);
  sim.addPlane(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), 1);
  sim.addSphere(Eigen::Vector3d(0, 0, 0.007), 0.007, 0, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 5.0));
  sim.step(20000);
  EXPECT_EQ(sim.angularVelocities()[0].z(), 0.0);  // twist stopped, not oscillating
}

// Newton's third law for the full base law (friction, cohesion, EPSD rolling): total
// linear and angular momentum of two colliding, spinning spheres are conserved.
TEST(Conservation, MomentumWithAllBaseTerms) {
  for (auto rm : {RollingModel::kEpsd, RollingModel::kConstantTorque}) {
    MaterialTable t = paperTable();
    SimulationConfig cfg = noGravity(1e-6);
    cfg.model.rolling_model = rm;
    Simulation sim(t, cfg);
    sim.addSphere(Eigen::Vector3d(0, 0, 0), 0.007, 0, Eigen::Vector3d(0.3, 0.1, -0.05), Eigen::Vector3d(3, -20, 7));
    sim.addSphere(Eigen::Vector3d(0.0141, 0.004, 0.001), 0.0072, 0, Eigen::Vector3d(-0.2, 0.0, 0.1), Eigen::Vector3d(-9, 4, 1));
    auto momentum = [&]() {
      Eigen::Vector3d p = Eigen::Vector3d::Zero(), l = Eigen::Vector3d::Zero();
      for (int i = 0; i < 2; ++i) {
        const double r = sim.radii()[i], m = sphereMass(2900, r);
        p += m * sim.velocities()[i];
        l += m * sim.positions()[i].cross(sim.velocities()[i]) + 0.4 * m * r * r * sim.angularVelocities()[i];
      }
      return std::make_pair(p, l);
    };
    auto [p0, l0] = momentum();
    bool touched = false;
    for (int s = 0; s < 3000; ++s) {
      sim.step();
      touched = touched || sim.stats().touching_pairs > 0;
    }
    ASSERT_TRUE(touched);
    auto [p1, l1] = momentum();
    EXPECT_LT((p1 - p0).norm(), 1e-12 * (1 + p0.norm()));
    for (int i = 0; i < 2; ++i) EXPECT_TRUE(sim.velocities()[i].allFinite());
    if (rm == RollingModel::kEpsd) {
      EXPECT_LT((l1 - l0).norm(), 1e-9 * (1 + l0.norm()));
    }
  }
}

TEST(BadInput, MaterialsAndPairsRejected) {
  MaterialTable t;
  EXPECT_THROW(t.addMaterial(Material{"neg_e", 2900, -2.1e9, 7.5e8, 0.4, 1e7}), std::invalid_argument);
  EXPECT_THROW(t.addMaterial(Material{"neg_g", 2900, 2.1e9, -1, 0.4, 1e7}), std::invalid_argument);
  EXPECT_THROW(t.addMaterial(Material{"neg_rho", -1, 2.1e9, 7.5e8, 0.4, 1e7}), std::invalid_argument);
  EXPECT_THROW(t.addMaterial(Material{"nu", 2900, 2.1e9, 7.5e8, 0.6, 1e7}), std::invalid_argument);
  t.addMaterial(Material{"soil", 2900, 2.1e9, 7.5e8, 0.4, 1e7});
  EXPECT_THROW(t.addMaterial(Material{"soil", 2900, 2.1e9, 7.5e8, 0.4, 1e7}), std::invalid_argument);
  EXPECT_THROW(t.setPair(0, 0, PairParameters{0.0, 0.5, 0.1, 0.5, 0.85, 0}), std::invalid_argument);   // e = 0
  EXPECT_THROW(t.setPair(0, 0, PairParameters{1.2, 0.5, 0.1, 0.5, 0.85, 0}), std::invalid_argument);   // e > 1
  EXPECT_THROW(t.setPair(0, 0, PairParameters{0.6, -0.1, 0.1, 0.5, 0.85, 0}), std::invalid_argument);  // mu < 0
  EXPECT_THROW(t.setPair(0, 0, PairParameters{0.6, 0.5, -0.1, 0.5, 0.85, 0}), std::invalid_argument);
  EXPECT_THROW(t.setPair(0, 0, PairParameters{0.6, 0.5, 0.1, 0.5, 0.85, -4e5}), std::invalid_argument);
  EXPECT_NO_THROW(t.setPair(0, 0, PairParameters{1.0, 0.5, 0.1, 0.5, 0.85, 0}));  // e = 1 allowed
  try {
    t.setPair(0, 0, PairParameters{1.5, 0.5, 0.1, 0.5, 0.85, 0});
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("restitution = 1.5"), std::string::npos) << e.what();
  }
}

TEST(BadInput, MissingPairNamedAtStart) {
  MaterialTable t;
  t.addMaterial(Material{"soil", 2900, 2.1e9, 7.5e8, 0.4, 1e7});
  t.addMaterial(Material{"wall", 2500, 2.5e8, 1e8, 0.25});
  t.setPair(0, 0, PairParameters{});
  Simulation sim(t, SimulationConfig{});
  sim.addPlane(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), 1);
  sim.addSphere(Eigen::Vector3d(0, 0, 0.01), 0.007, 0);
  try {
    sim.step();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("(soil, wall)"), std::string::npos) << e.what();
  }
}

TEST(BadInput, OverlappingInitialSpheresRejected) {
  Simulation sim(paperTable(), SimulationConfig{});
  sim.addSphere(Eigen::Vector3d(0, 0, 0), 0.007, 0);
  sim.addSphere(Eigen::Vector3d(0.013, 0, 0), 0.007, 0);
  try {
    sim.step();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("overlap"), std::string::npos) << e.what();
  }
}

TEST(BadInput, BadSphereAndConfigRejected) {
  Simulation sim(paperTable(), SimulationConfig{});
  EXPECT_THROW(sim.addSphere(Eigen::Vector3d::Zero(), -0.007, 0), std::invalid_argument);
  EXPECT_THROW(sim.addSphere(Eigen::Vector3d::Zero(), 0.007, 7), std::invalid_argument);
  EXPECT_THROW(sim.addSphere(Eigen::Vector3d(NAN, 0, 0), 0.007, 0), std::invalid_argument);
  SimulationConfig bad;
  bad.neighbor_skin_m = -1;
  EXPECT_THROW(Simulation(paperTable(), bad), std::invalid_argument);
  bad = SimulationConfig{};
  bad.time_step_fraction_of_rayleigh = 1.5;
  EXPECT_THROW(Simulation(paperTable(), bad), std::invalid_argument);
}

TEST(BlowUp, ReportsParticlePlaceTimeAndReason) {
  SimulationConfig cfg;
  cfg.max_speed_mps = 10;
  Simulation sim(paperTable(), cfg);
  sim.addSphere(Eigen::Vector3d(0, 0, 0), 0.007, 0);
  const int id = sim.addSphere(Eigen::Vector3d(1, 0, 0), 0.007, 0, Eigen::Vector3d(0, 0, -9.99));  // gravity pushes it past 10 m/s
  try {
    sim.step(1000);
    FAIL();
  } catch (const BlowUpError& e) {
    EXPECT_EQ(e.particle_id, id);
    EXPECT_GT(e.time_s, 0);
    EXPECT_TRUE(e.position.allFinite());
    EXPECT_NE(e.reason.find("speed"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("particle id 1"), std::string::npos) << e.what();
  }
}

TEST(BlowUp, ExcessiveOverlapStopsRun) {
  SimulationConfig cfg;
  cfg.time_step_s = 9e-6;
  Simulation sim(paperTable(), cfg);
  sim.addPlane(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), 1);
  sim.addSphere(Eigen::Vector3d(0, 0, 0.0071), 0.007, 0, Eigen::Vector3d(0, 0, -45));
  try {
    sim.step(2000);
    FAIL();
  } catch (const BlowUpError& e) {
    EXPECT_NE(e.reason.find("overlap"), std::string::npos) << e.what();
    // the other side of the contact is named: the wall plane and its material
    EXPECT_NE(e.reason.find("with wall plane 0 (wall_and_tools)"), std::string::npos) << e.what();
  }
}

TEST(BlowUp, ExcessiveOverlapNamesThePartnerSphere) {
  SimulationConfig cfg = noGravity(9e-6);
  Simulation sim(paperTable(), cfg);
  sim.addSphere(Eigen::Vector3d(0, 0, 0), 0.007, 0, Eigen::Vector3d(30, 0, 0));
  const int other = sim.addSphere(Eigen::Vector3d(0.0141, 0, 0), 0.006, 0, Eigen::Vector3d(-30, 0, 0));
  try {
    sim.step(2000);
    FAIL();
  } catch (const BlowUpError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("particle id 0 (sandy_soil, radius 0.007 m)"), std::string::npos) << what;
    EXPECT_NE(e.reason.find("with particle id " + std::to_string(other) + " (sandy_soil, radius 0.006 m)"),
              std::string::npos)
        << what;
  }
}

// The paper's soil against its sensor (K1 = 5 R* min(Y) with the sensor's Y = 5.35e5 Pa): a
// 7 mm soil sphere thrown at 15 m/s into a 15 mm sensor sphere indents it by about
// v sqrt(m*/K1) = 8 mm, more than 0.9 of its radius. The global guard stops it; the pair's own
// guard of 1.5 lets it rebound, and one of 1.1 stops it again, naming the pair.
TEST(BlowUp, PairGuardAllowsTheSoftSensorContact) {
  MaterialTable t = paperTable();
  t.addMaterial(Material{"displacement_sensor", 2500.0, 1.875e8, 7.5e7, 0.25, 5.35e5});
  t.setPair(0, 2, PairParameters{0.1, 0.5, 0.01, 0.5, 0.85, 8.0e3});
  auto run = [&](std::vector<SimulationConfig::PairOverlapLimit> limits) {
    SimulationConfig cfg = noGravity(1e-6);
    cfg.max_overlap_fraction = 0.9;
    cfg.pair_max_overlap_fraction = std::move(limits);
    Simulation sim(t, cfg);
    sim.addSphere(Eigen::Vector3d(0, 0, 0), 0.007, 0, Eigen::Vector3d(15, 0, 0));
    sim.addSphere(Eigen::Vector3d(0.0221, 0, 0), 0.015, 2);
    double deepest = 0;
    for (int s = 0; s < 3000; ++s) {
      sim.step(1);
      deepest = std::max(deepest, 0.022 - (sim.positions()[1] - sim.positions()[0]).norm());
    }
    return deepest;
  };
  try {
    run({});
    ADD_FAILURE() << "the global guard of 0.9 let an overlap of more than 0.9 of the radius pass";
  } catch (const BlowUpError& e) {
    EXPECT_NE(e.reason.find("with particle id 1 (displacement_sensor"), std::string::npos) << e.what();
  }
  const double deepest = run({{"sandy_soil", "displacement_sensor", 1.5}});
  EXPECT_GT(deepest, 0.9 * 0.007);
  EXPECT_LT(deepest, 1.5 * 0.007);
  EXPECT_THROW(run({{"displacement_sensor", "sandy_soil", 1.1}}), BlowUpError);
  // the pair's guard is checked: range and material names
  SimulationConfig bad;
  bad.pair_max_overlap_fraction = {{"sandy_soil", "displacement_sensor", 2.5}};
  EXPECT_THROW(Simulation(t, bad), std::invalid_argument);
  bad.pair_max_overlap_fraction = {{"sandy_soil", "granite", 1.5}};
  Simulation unknown(t, bad);
  unknown.addSphere(Eigen::Vector3d(0, 0, 0), 0.007, 0);
  try {
    unknown.step(1);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("granite"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace soilbin_twin::dem
