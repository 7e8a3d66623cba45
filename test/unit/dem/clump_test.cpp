// SPDX-License-Identifier: MIT
// Clumps: union mass and inertia, the paper's soil clump and sensor, rigid-body motion.
#include <gtest/gtest.h>

#include "dem_test_util.h"
#include "soilbin_twin/dem/clump_template.h"

namespace soilbin_twin::dem {
namespace {
using namespace test;

TEST(ClumpTemplate, SingleSphereMassAndInertia) {
  const double r = 0.007, rho = 2900;
  ClumpTemplate c("one", {{Eigen::Vector3d(0.01, 0, 0), r}}, rho);
  const double m = sphereMass(rho, r);
  EXPECT_NEAR(c.mass() / m, 1.0, 0.005);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(c.principalInertia()[k] / (0.4 * m * r * r), 1.0, 0.01);
  EXPECT_NEAR(c.spheres()[0].offset_m.norm(), 0.0, 1e-4 * r);  // recentred on the COM
}

TEST(ClumpTemplate, OverlapCountedOnce) {
  const double r = 0.007, rho = 2900;
  ClumpTemplate same("twice", {{Eigen::Vector3d::Zero(), r}, {Eigen::Vector3d::Zero(), r}}, rho);
  EXPECT_NEAR(same.mass() / sphereMass(rho, r), 1.0, 0.005);
  // two spheres overlapping by half a radius: union = 2 V - lens (h = r/4 cap height each)
  const double d = 1.5 * r, h = r - d / 2;
  const double lens = 2 * kPi * h * h * (3 * r - h) / 3;
  ClumpTemplate two("two", {{Eigen::Vector3d(-d / 2, 0, 0), r}, {Eigen::Vector3d(d / 2, 0, 0), r}}, rho);
  EXPECT_NEAR(two.unionVolume() / (2 * 4.0 / 3.0 * kPi * r * r * r - lens), 1.0, 0.005);
  // disjoint spheres: parallel-axis theorem
  ClumpTemplate apart("apart", {{Eigen::Vector3d(-0.02, 0, 0), r}, {Eigen::Vector3d(0.02, 0, 0), r}}, rho);
  const double m = sphereMass(rho, r);
  const Eigen::Vector3d I = apart.principalInertia();  // ascending
  EXPECT_NEAR(I[0] / (2 * 0.4 * m * r * r), 1.0, 0.01);
  EXPECT_NEAR(I[2] / (2 * (0.4 * m * r * r + m * 0.02 * 0.02)), 1.0, 0.01);
}

TEST(ClumpTemplate, PaperSoilClumpAndSensor) {
  const auto c = ClumpTemplate::paperSoilClump(2900);
  EXPECT_EQ(c.spheres().size(), 4u);
  EXPECT_LT(c.mass(), 4 * sphereMass(2900, 0.007));  // overlaps not counted twice
  EXPECT_GT(c.mass(), 2 * sphereMass(2900, 0.007));
  ClumpTemplate sensor("sensor", {{Eigen::Vector3d(-0.015, 0, 0), 0.015}, {Eigen::Vector3d(0, 0, 0), 0.015}, {Eigen::Vector3d(0.015, 0, 0), 0.015}},
                       2500, 0.0856);
  EXPECT_DOUBLE_EQ(sensor.mass(), 0.0856);
  EXPECT_THROW(ClumpTemplate("bad", {}, 2500), std::invalid_argument);
  EXPECT_THROW(ClumpTemplate("bad", {{Eigen::Vector3d::Zero(), -1.0}}, 2500), std::invalid_argument);
}

TEST(ClumpMotion, FreeFallAndTorqueFreeSpin) {
  SimulationConfig cfg;
  cfg.time_step_s = 1e-5;
  cfg.threads = 1;
  Simulation sim(paperTable(), cfg);
  const auto c = ClumpTemplate::paperSoilClump(2900);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(0, 0, 1);
  // spin about the long (principal, smallest inertia) axis: stays constant
  const Eigen::Vector3d w_axis = Eigen::Vector3d::UnitX() * 20.0;
  const int ci = sim.addClump(c, 0, T, Eigen::Vector3d::Zero(), w_axis);
  sim.step(10000);
  const double t = 0.1;
  const auto s = sim.clumpState(ci);
  EXPECT_NEAR(s.position.z(), 1 - 0.5 * 9.81 * t * t, 9.81 * 1e-5 * t);
  EXPECT_NEAR((s.angular_velocity - w_axis).norm(), 0.0, 1e-9);
  EXPECT_NEAR(s.orientation.norm(), 1.0, 1e-12);
  // elements follow the rigid body
  const auto& x = sim.positions();
  EXPECT_NEAR((x[0] - x[1]).norm(), 0.007, 1e-12);
  EXPECT_EQ(sim.sphereClump()[0], ci);
}

TEST(ClumpMotion, ClumpSettlesOnFloor) {
  SimulationConfig cfg;
  cfg.time_step_s = 1e-5;
  // small rolling resistance, no cohesion: with the paper's mu_r = 0.6 a tilted clump may stay propped,
  // with mu_r = 0 it rolls about its long axis for ever
  Simulation sim(paperTable(2900, bare(0.6), PairParameters{0.6, 0.7, 0.1, 0.5, 0.85, 0.0}), cfg);
  sim.addPlane(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), 1);
  const auto c = ClumpTemplate::paperSoilClump(2900);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d(0.3, 1, 0.2).normalized()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(0, 0, 0.05);
  const int ci = sim.addClump(c, 0, T, Eigen::Vector3d(0.1, 0, 0), Eigen::Vector3d(1, 2, 3));
  sim.step(60000);
  const auto s = sim.clumpState(ci);
  EXPECT_LT(s.velocity.norm(), 1e-3);
  EXPECT_TRUE(s.position.allFinite());
  // lying down: all four elements near the floor
  for (int i = 0; i < 4; ++i) EXPECT_LT(sim.positions()[i].z(), 0.0075);
}

}  // namespace
}  // namespace soilbin_twin::dem
