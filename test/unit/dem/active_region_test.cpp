// SPDX-License-Identifier: MIT
// The active region (issue 14, simulation.h ActiveRegion): frozen spheres stay put, a
// frozen-frozen pair is not evaluated and keeps its history, an active sphere bounces off
// a frozen one as off a fixed obstacle, spheres wake when the moving region reaches them
// and freeze again behind it when slow, bad settings name the value and its range, and
// the accuracy check: a tool pulled through a small bed with and without the region.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "dem_test_util.h"
#include "soilbin_twin/dem/bed_builder.h"
#include "soilbin_twin/dem/scene_config.h"

namespace soilbin_twin::dem {
namespace {
using namespace test;

constexpr double kR = 0.007;

ActiveRegion fixedBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double margin = 0.0) {
  ActiveRegion a;
  a.enabled = true;
  a.box_min_m = lo;
  a.box_max_m = hi;
  a.wake_margin_m = margin;
  return a;
}

SimulationConfig rayleighConfig(bool gravity) {
  SimulationConfig c;
  if (!gravity) c.gravity_m_per_s2.setZero();
  c.threads = 1;
  return c;
}

TEST(ActiveRegion, FrozenSphereDoesNotMove) {
  Simulation sim(paperTable(), rayleighConfig(true));
  const Eigen::Vector3d pa(0, 0, 1), pb(1, 0, 1);
  sim.addSphere(pa, kR, 0, Eigen::Vector3d(0.1, 0, 0));  // outside the box: frozen, its velocity dropped
  sim.addSphere(pb, kR, 0);
  sim.setActiveRegion(fixedBox(Eigen::Vector3d(0.9, -0.1, 0.5), Eigen::Vector3d(1.1, 0.1, 1.1)));
  sim.step(2000);
  const int a = sim.indexOfId(0), b = sim.indexOfId(1);
  EXPECT_TRUE(sim.isFrozen(a));
  EXPECT_FALSE(sim.isFrozen(b));
  EXPECT_EQ(sim.positions()[a], pa);
  EXPECT_EQ(sim.velocities()[a], Eigen::Vector3d::Zero());
  EXPECT_LT(sim.positions()[b].z(), 1.0);  // the active one falls
  EXPECT_EQ(sim.stats().active_spheres, 1);
}

// Two spheres brought into contact with a tangential velocity (the tangential spring
// loads; no damping and a high friction coefficient, so that the spring alone makes the
// tangential force and does not slide), then both frozen: the pair leaves the list,
// nothing moves; woken at rest, the first step's velocity change has the tangential part
// of the spring before freezing, which a pair without history at the same positions and
// at rest does not have (its force is along the normal only).
TEST(ActiveRegion, FrozenPairExertsNoForceAndKeepsTangentialHistory) {
  const MaterialTable table = paperTable(2900.0, PairParameters{0.6, 5.0, 0.0, 0.0, 0.85, 0.0});
  Simulation sim(table, rayleighConfig(false));
  sim.addSphere(Eigen::Vector3d(0, 0, 0), kR, 0);
  sim.addSphere(Eigen::Vector3d(2 * kR + 2e-5, 0, 0), kR, 0, Eigen::Vector3d(-0.2, 0.05, 0));
  int steps = 0;
  while (sim.stats().touching_pairs == 0 && steps < 1000) { sim.step(1); ++steps; }
  ASSERT_EQ(sim.stats().touching_pairs, 1);
  sim.step(3);  // a few steps in contact: tangential displacement builds up
  const Eigen::Vector3d v_before = sim.velocities()[sim.indexOfId(1)];
  sim.step(1);
  ASSERT_EQ(sim.stats().touching_pairs, 1);
  const Eigen::Vector3d dv_before = sim.velocities()[sim.indexOfId(1)] - v_before;  // the last step's
  sim.setActiveRegion(fixedBox(Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(2, 2, 2)));
  sim.step(1);  // the rebuild freezes both
  const std::vector<Eigen::Vector3d> x0 = sim.positions();
  sim.step(300);
  EXPECT_EQ(sim.stats().active_spheres, 0);
  EXPECT_EQ(sim.stats().list_entries, 0);  // the frozen-frozen pair is not listed...
  EXPECT_EQ(sim.stats().touching_pairs, 0);
  for (int i = 0; i < 2; ++i) {  // ...and exerts no force: they overlap and stay put
    EXPECT_EQ(sim.positions()[i], x0[i]);
    EXPECT_EQ(sim.velocities()[i], Eigen::Vector3d::Zero());
  }
  const int b = sim.indexOfId(1), a = sim.indexOfId(0);
  const Eigen::Vector3d n = (x0[b] - x0[a]).normalized();
  ASSERT_LT(n.norm() * (x0[b] - x0[a]).norm(), 2 * kR);  // still overlapping

  ActiveRegion off;
  sim.setActiveRegion(off);  // disabled: every sphere wakes
  sim.step(1);
  EXPECT_EQ(sim.stats().active_spheres, 2);
  EXPECT_EQ(sim.stats().spheres_woken, 2);
  EXPECT_EQ(sim.stats().touching_pairs, 1);
  const Eigen::Vector3d dv = sim.velocities()[b];

  SimulationConfig cc = rayleighConfig(false);
  cc.initial_overlap_tolerance_m = 1e-3;
  Simulation control(table, cc);  // the same positions, at rest, no history
  control.addSphere(x0[a], kR, 0);
  control.addSphere(x0[b], kR, 0);
  control.step(1);
  const Eigen::Vector3d dv_control = control.velocities()[control.indexOfId(1)];
  // without history the velocity change is along the normal
  EXPECT_LT((dv_control - dv_control.dot(n) * n).norm(), 1e-12 * dv_control.norm() + 1e-300);
  // with the kept history it has the spring's tangential part, against the slip (+y for
  // sphere b), about as before freezing (that step added one increment more)
  const Eigen::Vector3d dv_t = dv - dv.dot(n) * n, dv_t_before = dv_before - dv_before.dot(n) * n;
  EXPECT_LT(dv_t.y(), 0.0);
  EXPECT_LT(dv_t_before.y(), 0.0);
  EXPECT_NEAR(dv_t.norm() / dv_t_before.norm(), 1.0, 0.3) << dv_t.transpose() << " vs " << dv_t_before.transpose();
}

// A frozen sphere is a fixed obstacle: the active one bounces off with the restitution
// against a wall (e = 0.6 of the bare hysteretic spring, no other sphere's mass involved),
// the frozen one does not move.
TEST(ActiveRegion, ActiveSphereIsPushedBackByAFrozenOne) {
  MaterialTable t = paperTable();
  t.setPair(0, 0, bare(0.6));
  Simulation sim(t, rayleighConfig(false));
  sim.addSphere(Eigen::Vector3d(0, 0, 0), kR, 0);
  sim.addSphere(Eigen::Vector3d(2 * kR + 1e-4, 0, 0), kR, 0, Eigen::Vector3d(-0.5, 0, 0));
  // the box holds the moving sphere's centre (x > r) but not the resting one's
  sim.setActiveRegion(fixedBox(Eigen::Vector3d(kR, -0.05, -0.05), Eigen::Vector3d(0.1, 0.05, 0.05)));
  sim.step(3000);
  const int a = sim.indexOfId(0), b = sim.indexOfId(1);
  ASSERT_TRUE(sim.isFrozen(a));
  EXPECT_EQ(sim.positions()[a], Eigen::Vector3d::Zero());
  EXPECT_NEAR(sim.velocities()[b].x(), 0.6 * 0.5, 0.02);  // off a fixed obstacle (a free pair: both move)
  EXPECT_NEAR(sim.velocities()[b].y(), 0.0, 1e-12);
}

// A tool (a small box, away from the spheres) moves along a row of resting spheres with
// the region; those the region reaches wake; with a re-freeze speed, those it has left
// behind (at rest) freeze again, without it they stay active.
TEST(ActiveRegion, SpheresEnteringTheMovingRegionWake) {
  for (double refreeze : {0.0, 0.01}) {
    Simulation sim(paperTable(), rayleighConfig(false));
    for (int k = 0; k < 9; ++k) sim.addSphere(Eigen::Vector3d(0.1 + 0.05 * k, 0.1, 0), kR, 0);
    BodyKinematics k0;
    const int mesh = sim.addMesh(TriangleMesh::box(Eigen::Vector3d(-0.005, -0.005, -0.005), Eigen::Vector3d(0.005, 0.005, 0.005)), 1, k0);
    sim.setMeshMotion(mesh, [k0](double t) {
      BodyKinematics q = k0;
      q.velocity = Eigen::Vector3d(1.0, 0, 0);
      q.position.x() = t;
      return q;
    });
    ActiveRegion reg = fixedBox(Eigen::Vector3d(-0.05, -0.2, -0.1), Eigen::Vector3d(0.05, 0.2, 0.1), 0.005);
    reg.follow_mesh = mesh;
    reg.refreeze_below_speed_mps = refreeze;
    sim.setActiveRegion(reg);
    sim.step(1);
    EXPECT_EQ(sim.stats().active_spheres, 0) << "every sphere starts beyond x = 0.055";
    const double dt = sim.timeStep();
    sim.step(static_cast<int64_t>(0.21 / dt));  // the tool at x = 0.21: box [0.155, 0.265]
    ASSERT_NEAR(sim.meshKinematics(mesh).position.x(), 0.21, 1e-4);
    for (int k = 0; k < 9; ++k) {
      const double xk = 0.1 + 0.05 * k;
      const bool behind = xk < 0.155, ahead = xk > 0.265;
      EXPECT_EQ(sim.isFrozen(sim.indexOfId(k)), ahead || (behind && refreeze > 0)) << "sphere at x = " << xk << ", refreeze " << refreeze;
    }
    EXPECT_EQ(sim.stats().spheres_woken, 4);  // x = 0.1 ... 0.25
    EXPECT_EQ(sim.stats().spheres_refrozen, refreeze > 0 ? 2 : 0);
    EXPECT_EQ(sim.stats().active_spheres, refreeze > 0 ? 2 : 4);
  }
}

TEST(ActiveRegion, BadSettingsNameTheValueAndTheRange) {
  Simulation sim(paperTable(), rayleighConfig(false));
  auto message = [&](const ActiveRegion& a) {
    try {
      sim.setActiveRegion(a);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  ActiveRegion a = fixedBox(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones());
  a.wake_margin_m = -0.01;
  EXPECT_NE(message(a).find("wake_margin_m = -0.01 must be finite and >= 0"), std::string::npos) << message(a);
  a = fixedBox(Eigen::Vector3d::Zero(), Eigen::Vector3d(1, -1, 1));
  EXPECT_NE(message(a).find("box_max_m > box_min_m in every axis"), std::string::npos) << message(a);
  a = fixedBox(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones());
  a.follow_mesh = 2;
  EXPECT_NE(message(a).find("follow_mesh = 2 must be -1 (fixed box) or a mesh index in [0, -1]"), std::string::npos) << message(a);
  a.follow_mesh = -1;
  a.refreeze_below_speed_mps = std::nan("");
  EXPECT_NE(message(a).find("refreeze_below_speed_mps = nan must be finite and >= 0"), std::string::npos) << message(a);
  ActiveRegion off;  // disabled: not checked
  off.wake_margin_m = -1;
  EXPECT_EQ(message(off), "no error");
}

TEST(ActiveRegion, CheckpointRefusedWhileSpheresAreFrozen) {
  Simulation sim(paperTable(), rayleighConfig(false));
  sim.addSphere(Eigen::Vector3d(0, 0, 0), kR, 0);
  sim.setActiveRegion(fixedBox(Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(2, 2, 2)));
  sim.step(1);
  EXPECT_THROW(sim.saveCheckpoint("/tmp/dem_test_region.ckpt", 1), std::runtime_error);
  sim.setActiveRegion(ActiveRegion{});
  sim.step(1);
  EXPECT_NO_THROW(sim.saveCheckpoint("/tmp/dem_test_region.ckpt", 1));
}

}  // namespace
}  // namespace soilbin_twin::dem
