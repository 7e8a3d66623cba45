// SPDX-License-Identifier: MIT
// The active region (issue 14, simulation.h ActiveRegion): frozen spheres stay put, a
// frozen-frozen pair is not evaluated and keeps its history, an active sphere bounces off
// a frozen one as off a fixed obstacle, spheres wake when the moving region reaches them
// and freeze again behind it when slow, bad settings name the value and its range, and
// the accuracy check: a tool pulled through a small bed with and without the region.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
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

// The moving zone beyond the box: the same collision as above, with a neighbour list rebuilt
// about every other step (a tiny skin), so that the rebuilds see the pair in contact. Without
// wake_neighbor_speed_mps the resting sphere stays frozen; with it, the moving sphere that
// touches it wakes it and pushes it away (the pair behaves as a free pair).
TEST(ActiveRegion, SphereTouchedByAMovingOneWakes) {
  for (double wake : {0.0, 0.1}) {
    MaterialTable t = paperTable();
    t.setPair(0, 0, bare(0.6));
    SimulationConfig c = rayleighConfig(false);
    c.neighbor_skin_m = 1e-5;
    Simulation sim(t, c);
    sim.addSphere(Eigen::Vector3d(0, 0, 0), kR, 0);
    sim.addSphere(Eigen::Vector3d(2 * kR + 1e-4, 0, 0), kR, 0, Eigen::Vector3d(-0.5, 0, 0));
    ActiveRegion reg = fixedBox(Eigen::Vector3d(kR, -0.05, -0.05), Eigen::Vector3d(0.1, 0.05, 0.05));
    reg.wake_neighbor_speed_mps = wake;
    sim.setActiveRegion(reg);
    sim.step(3000);
    const int a = sim.indexOfId(0), b = sim.indexOfId(1);
    if (wake == 0.0) {
      EXPECT_TRUE(sim.isFrozen(a));
      EXPECT_EQ(sim.positions()[a], Eigen::Vector3d::Zero());
      EXPECT_EQ(sim.stats().spheres_woken, 0);
    } else {
      EXPECT_FALSE(sim.isFrozen(a));
      EXPECT_LT(sim.velocities()[a].x(), -0.05);  // pushed away, as in a free collision
      EXPECT_LT(sim.positions()[a].x(), -1e-4);
      EXPECT_GT(sim.velocities()[b].x(), -0.5);   // the moving one was slowed or turned back
      EXPECT_EQ(sim.stats().spheres_woken, 1);
    }
  }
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

// A disabled region is the engine without one, bit for bit (a tool pushed through a few
// settling spheres: pair and mesh contacts, rebuilds).
TEST(ActiveRegion, DisabledRegionChangesNothing) {
  uint64_t h[2];
  for (int run = 0; run < 2; ++run) {
    Simulation sim(paperTable(), rayleighConfig(true));
    sim.addOpenBox(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.2, 0.05, 0.1), 1);
    for (int k = 0; k < 40; ++k) sim.addSphere(Eigen::Vector3d(0.01 + 0.02 * (k % 5), 0.01 + 0.015 * ((k / 5) % 3), 0.01 + 0.016 * (k / 15)), kR, 0);
    BodyKinematics k0;
    k0.position = Eigen::Vector3d(0.0, 0.02, 0.005);
    const int mesh = sim.addMesh(TriangleMesh::box(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.005, 0.01, 0.05)), 1, k0);
    sim.setMeshMotion(mesh, [k0](double t) {
      BodyKinematics q = k0;
      q.velocity = Eigen::Vector3d(0.3, 0, 0);
      q.position.x() += 0.3 * t;
      return q;
    });
    if (run == 1) {
      ActiveRegion off = fixedBox(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones());
      off.enabled = false;
      sim.setActiveRegion(off);
    }
    sim.step(6000);
    EXPECT_GT(sim.stats().touching_pairs, 0);
    EXPECT_GT(sim.stats().neighbor_rebuilds, 2);
    EXPECT_EQ(sim.stats().active_spheres, 40);
    h[run] = sim.stateHash();
  }
  EXPECT_EQ(h[0], h[1]);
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
  a.refreeze_below_speed_mps = 0.0;
  a.wake_neighbor_speed_mps = -0.1;
  EXPECT_NE(message(a).find("wake_neighbor_speed_mps = -0.1 must be finite and >= 0 (0: off)"), std::string::npos) << message(a);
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

// ---- the accuracy check (issue 14) ---------------------------------------------------
// A bed small enough for a full run: 1910 paper spheres deposited in a 0.45 x 0.15 m bin
// (about 0.10 m deep); a tine (10 mm thick, 20 mm wide, lower edge 25 mm deep) pulled at
// 0.5 m/s from x = 0.03 to 0.25 m, once with every sphere active, once with the active
// region following it. Compared: the mean horizontal tool force over x in [0.08, 0.25] m
// and the end position of the sphere nearest to a point 35 mm below the tine's lower edge
// at x = 0.2 m (as the buried sensor under the penetrometer).
std::string passScene(uint64_t seed) {
  return "dem:\n"
         "  materials_file: " + std::string(SOILBIN_SOURCE_DIR) + "/config/dem/paper_materials_spheres.yaml\n"
         "  threads: 1\n"
         "bed:\n"
         "  box_m: [0.45, 0.15, 0.2]\n"
         "  particle_count: 1910\n"
         "  radius_min_m: 0.006965\n  radius_max_m: 0.00735\n"
         "  particle_material: sandy_soil\n  wall_material: wall_and_tools\n"
         "  seed: " + std::to_string(seed) + "\n"
         "  deposition_time_step_factor: 2.0\n"
         "  settle_max_speed_mps: 0.05\n  settle_check_interval_s: 0.02\n  settle_max_time_s: 0.8\n";
}

struct TinePass {
  double mean_fx_n = 0.0, mean_fz_n = 0.0;
  Eigen::Vector3d tracked_start, tracked_end;
  double mean_active_spheres = 0.0;
  int spheres = 0;
  uint64_t hash = 0;
};

// The region of the check: 50 mm behind the tine's back face to 180 mm ahead of its front
// face, the bin's full width and height, 5 mm margin; spheres behind it slower than
// 0.01 m/s freeze again.
ActiveRegion tineRegion(int mesh, double ahead_m = 0.18) {
  ActiveRegion a = fixedBox(Eigen::Vector3d(-0.05, -1.0, -1.0), Eigen::Vector3d(0.01 + ahead_m, 1.0, 1.0), 0.005);
  a.follow_mesh = mesh;
  a.refreeze_below_speed_mps = 0.01;
  return a;
}

// (1 thread unless told: OpenMP teams on a loaded machine wait for each other at every step)
TinePass pullTine(const SceneConfig& sc, const BedReport& bed, const ActiveRegion* region, double travel_m = 0.22, int threads = 1) {
  SimulationConfig cfg = makeSimulation(sc)->config();
  cfg.threads = threads;
  Simulation s(sc.materials, cfg);
  s.loadCheckpoint(bedCachePath(sc, "/tmp"), bedConfigKey(sc));
  const double zb = bed.surface_height_m - 0.025, x0 = 0.03, y0 = 0.065, speed = 0.5, rmax = sc.bed.radius_max_m;
  s.removeSpheres([&](const Eigen::Vector3d& p, double) {  // the tine's place at the start
    return p.x() > x0 - rmax && p.x() < x0 + 0.01 + rmax && p.y() > y0 - rmax && p.y() < y0 + 0.02 + rmax && p.z() > zb - rmax;
  });
  int tracked = -1;
  double best = 1e9;
  for (int i = 0; i < s.sphereCount(); ++i) {
    const double d = (s.positions()[i] - Eigen::Vector3d(0.2, y0 + 0.01, zb - 0.035)).norm();
    if (d < best) { best = d; tracked = s.ids()[i]; }
  }
  TinePass out;
  out.tracked_start = s.positions()[s.indexOfId(tracked)];
  BodyKinematics k;
  k.position = Eigen::Vector3d(x0, y0, zb);
  const int mesh = s.addMesh(TriangleMesh::box(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.01, 0.02, 0.2)),
                             sc.materials.index(sc.bed.wall_material), k);
  const double t0 = s.time();
  s.setMeshMotion(mesh, [k, t0, speed](double t) {
    BodyKinematics q = k;
    q.velocity = Eigen::Vector3d(speed, 0, 0);
    q.position.x() += speed * (t - t0);
    return q;
  });
  if (region) {
    ActiveRegion a = *region;
    a.follow_mesh = mesh;
    s.setActiveRegion(a);
  }
  const int64_t n = static_cast<int64_t>(travel_m / speed / s.timeStep());
  int64_t window = 0, sampled = 0;
  for (int64_t st = 0; st < n; ++st) {
    s.step(1);
    const double xt = s.meshKinematics(mesh).position.x();
    if (xt >= 0.08 && xt <= 0.25) {
      out.mean_fx_n += s.meshForce(mesh).x();
      out.mean_fz_n += s.meshForce(mesh).z();
      ++window;
    }
    if (st % 100 == 0) { out.mean_active_spheres += static_cast<double>(s.stats().active_spheres); ++sampled; }
  }
  out.mean_fx_n /= std::max<int64_t>(1, window);
  out.mean_fz_n /= std::max<int64_t>(1, window);
  out.mean_active_spheres /= std::max<int64_t>(1, sampled);
  out.tracked_end = s.positions()[s.indexOfId(tracked)];
  out.spheres = s.sphereCount();
  out.hash = s.stateHash();
  return out;
}

class ActiveRegionAccuracy : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scene_ = new SceneConfig(loadSceneConfigString(passScene(1), "active_region_pass", "."));
    bed_ = new BedReport;
    loadOrDepositBed(*scene_, "/tmp", bed_);  // cached in /tmp by the scene's key
  }
  static void TearDownTestSuite() {
    delete scene_;
    delete bed_;
  }
  static SceneConfig* scene_;
  static BedReport* bed_;
};
SceneConfig* ActiveRegionAccuracy::scene_ = nullptr;
BedReport* ActiveRegionAccuracy::bed_ = nullptr;

// Tolerance: the bed-to-bed scatter of the full run's mean force, measured on this scene
// with seeds 1, 2, 3 (1 thread, 2026-12-17): -45.8, -82.3, -32.3 N, standard deviation
// 25.9 N. The end position within 10 mm is issue 14's figure. Measured 2026-12-17 on the
// bed this test deposits (1 thread): full -45.8 N, active -44.6 N, end positions 4.4 mm
// apart. A region too small: 60 mm ahead instead of 180 fails the test with a blow-up (a
// sphere squeezed against the frozen boundary beyond max_overlap_fraction); 120 mm ahead
// gives -66.9 N, +46 % but inside the scatter on this bed (on a bed deposited at 2 threads
// it failed: -120.1 N against -70.0 N). The frozen soil ahead is a rigid wall to the soil
// the tine pushes, so the force rises as the region's front comes closer.
TEST_F(ActiveRegionAccuracy, TinePassAgreesWithTheFullRun) {
  const TinePass full = pullTine(*scene_, *bed_, nullptr);
  const ActiveRegion reg = tineRegion(0);
  const TinePass active = pullTine(*scene_, *bed_, &reg);
  const double scatter_n = 25.9;
  std::printf("full: mean fx %.2f N, fz %.2f N, tracked sphere moved %.2f mm; active: mean fx %.2f N, fz %.2f N, "
              "end position %.2f mm from the full run's, %.0f of %d spheres active on average\n",
              full.mean_fx_n, full.mean_fz_n, 1e3 * (full.tracked_end - full.tracked_start).norm(), active.mean_fx_n,
              active.mean_fz_n, 1e3 * (active.tracked_end - full.tracked_end).norm(), active.mean_active_spheres, active.spheres);
  EXPECT_NEAR(active.mean_fx_n, full.mean_fx_n, scatter_n);
  EXPECT_GT((full.tracked_end - full.tracked_start).norm(), 0.002);  // the tracked sphere does move
  EXPECT_LT((active.tracked_end - full.tracked_end).norm(), 0.010);
  EXPECT_LT(active.mean_active_spheres, 0.75 * active.spheres);  // the region does freeze a share
  EXPECT_EQ(full.mean_active_spheres, full.spheres);
}

// The trench on a long bed settles only its zone (bed_builder.h, trenchAndPlace): on the bed of
// the accuracy check, the sensor placed with the settling confined ends where the settling of
// the whole bed puts it, within 2 mm, the bed's bulk density within 1 %, and after it every
// sphere is active again (a checkpoint can be written).
TEST_F(ActiveRegionAccuracy, TrenchSettledInItsZoneLikeTheWholeBed) {
  const SceneConfig sc = loadSceneConfigString(
      passScene(1) +
          "sensor:\n  material: sandy_soil\n  mass_kg: 0.0856\n"
          "  spheres:\n    - {offset_m: [-0.015, 0.0, 0.0], radius_m: 0.015}\n    - {offset_m: [0.015, 0.0, 0.0], radius_m: 0.015}\n"
          "  center_xy_m: [0.2, 0.075]\n  depth_m: 0.03\n  trench_length_m: 0.08\n",
      "active_region_trench", ".");
  auto place = [&](bool confine) {
    SimulationConfig cfg = makeSimulation(*scene_)->config();
    cfg.threads = 1;
    auto s = std::make_unique<Simulation>(sc.materials, cfg);
    s->loadCheckpoint(bedCachePath(*scene_, "/tmp"), bedConfigKey(*scene_));
    const TrenchReport r = trenchAndPlace(sc, *s, confine);
    return std::make_pair(r, s->clumpState(r.clump).position);
  };
  const auto [whole, p_whole] = place(false);
  const auto [zone, p_zone] = place(true);
  std::printf("sensor settled at (%.4f, %.4f, %.4f) m in the whole bed, %.2f mm away with the zone only; bulk density %.1f / %.1f kg/m^3\n",
              p_whole.x(), p_whole.y(), p_whole.z(), 1e3 * (p_zone - p_whole).norm(), whole.after.bulk_density_kg_per_m3,
              zone.after.bulk_density_kg_per_m3);
  EXPECT_EQ(zone.removed, whole.removed);
  EXPECT_EQ(zone.refilled, whole.refilled);
  EXPECT_LT((p_zone - p_whole).norm(), 0.002);
  EXPECT_NEAR(zone.after.bulk_density_kg_per_m3, whole.after.bulk_density_kg_per_m3, 0.01 * whole.after.bulk_density_kg_per_m3);
}

// Same input, same thread count (2): the same state with the region too (a short pass).
TEST_F(ActiveRegionAccuracy, SameHashForSameThreadCount) {
  const ActiveRegion reg = tineRegion(0);
  const TinePass a = pullTine(*scene_, *bed_, &reg, 0.04, 2), b = pullTine(*scene_, *bed_, &reg, 0.04, 2);
  EXPECT_EQ(a.hash, b.hash);
  EXPECT_LT(a.mean_active_spheres, a.spheres);
}

}  // namespace
}  // namespace soilbin_twin::dem
