// SPDX-License-Identifier: MIT
// Deposition, bulk measures, checkpoints keyed by the configuration, determinism (same
// hash for the same input and thread count, pinned golden hash), trench-and-place.
#include <gtest/gtest.h>

#include <omp.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "dem_test_util.h"
#include "soilbin_twin/dem/bed_builder.h"
#include "soilbin_twin/dem/scene_config.h"
#include "soilbin_twin/dem/time_step.h"

namespace soilbin_twin::dem {
namespace {

// A small bed: 0.1 x 0.1 m bin, ~300 paper spheres.
std::string smallScene(int count, uint64_t seed, bool sensor) {
  std::string s =
      "dem:\n"
      "  materials_file: " + std::string(SOILBIN_SOURCE_DIR) + "/config/dem/paper_materials_spheres.yaml\n"
      "  threads: 1\n"
      "bed:\n"
      "  box_m: [0.1, 0.1, 0.2]\n"
      "  particle_count: " + std::to_string(count) + "\n"
      "  radius_min_m: 0.006965\n  radius_max_m: 0.00735\n"
      "  particle_material: sandy_soil\n  wall_material: wall_and_tools\n"
      "  seed: " + std::to_string(seed) + "\n"
      "  deposition_time_step_factor: 2.0\n"
      "  settle_max_speed_mps: 0.05\n  settle_check_interval_s: 0.02\n  settle_max_time_s: 1.5\n";
  if (sensor)
    s += "sensor:\n  material: displacement_sensor\n  mass_kg: 0.0856\n"
         "  spheres:\n    - {offset_m: [-0.01, 0.0, 0.0], radius_m: 0.01}\n    - {offset_m: [0.01, 0.0, 0.0], radius_m: 0.01}\n"
         "  center_xy_m: [0.05, 0.05]\n  depth_m: 0.05\n  trench_length_m: 0.05\n";
  return s;
}

class BedFixture : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scene_ = new SceneConfig(loadSceneConfigString(smallScene(300, 11, true), "small_scene", "."));
    sim_ = makeSimulation(*scene_, 2.0).release();
    report_ = depositBed(*scene_, *sim_);
  }
  static void TearDownTestSuite() {
    delete sim_;
    delete scene_;
  }
  static SceneConfig* scene_;
  static Simulation* sim_;
  static BedReport report_;
};
SceneConfig* BedFixture::scene_ = nullptr;
Simulation* BedFixture::sim_ = nullptr;
BedReport BedFixture::report_;

TEST_F(BedFixture, DepositionSettlesWithPlausibleBulkState) {
  EXPECT_TRUE(report_.settled);
  EXPECT_EQ(report_.spheres, 300);
  EXPECT_LT(report_.max_speed_mps, 0.05);
  // the paper's cohesion (4e5 J/m^3, walls included) and rolling friction make a loose,
  // sticky packing in this 7-diameter box: solid fraction well below random close packing
  EXPECT_GT(report_.bulk_density_kg_per_m3, 0.30 * 2900);
  EXPECT_LT(report_.bulk_density_kg_per_m3, 0.64 * 2900);
  EXPECT_GT(report_.coordination_number, 1.5);
  EXPECT_LT(report_.coordination_number, 8.0);
  EXPECT_GT(report_.surface_height_m, 0.05);
  for (const auto& x : sim_->positions()) {
    EXPECT_GT(x.z(), 0.0);
    EXPECT_GT(x.x(), 0.0);
    EXPECT_LT(x.x(), 0.1);
  }
}

TEST_F(BedFixture, CheckpointRoundTripContinuesBitwise) {
  const uint64_t key = bedConfigKey(*scene_);
  const std::string path = "/tmp/dem_test_roundtrip.ckpt";
  sim_->saveCheckpoint(path, key);
  Simulation copy(scene_->materials, sim_->config(), scene_->makeEffects());
  copy.loadCheckpoint(path, key);
  EXPECT_EQ(copy.stateHash(), sim_->stateHash());
  EXPECT_EQ(copy.sphereCount(), sim_->sphereCount());
  // continue both: identical to the last bit
  Simulation original(scene_->materials, sim_->config(), scene_->makeEffects());
  original.loadCheckpoint(path, key);
  original.step(300);
  copy.step(300);
  EXPECT_EQ(copy.stateHash(), original.stateHash());
  // wrong key, wrong file
  Simulation other(scene_->materials, sim_->config());
  EXPECT_THROW(other.loadCheckpoint(path, key ^ 1), std::runtime_error);
  EXPECT_THROW(other.loadCheckpoint("/tmp/no_such_checkpoint.ckpt", key), std::runtime_error);
  {
    std::ofstream o("/tmp/dem_test_bad.ckpt", std::ios::binary);
    o << "SBDEMCKP garbage";
  }
  Simulation other2(scene_->materials, sim_->config());
  EXPECT_THROW(other2.loadCheckpoint("/tmp/dem_test_bad.ckpt", key), std::runtime_error);
}

TEST_F(BedFixture, ContinuationEqualsUninterruptedRun) {
  // save -> load -> N steps equals the same N steps without the round trip
  const uint64_t key = bedConfigKey(*scene_);
  sim_->saveCheckpoint("/tmp/dem_test_cont.ckpt", key);
  Simulation a(scene_->materials, sim_->config()), b(scene_->materials, sim_->config());
  a.loadCheckpoint("/tmp/dem_test_cont.ckpt", key);
  a.step(100);
  a.saveCheckpoint("/tmp/dem_test_cont2.ckpt", key);
  b.loadCheckpoint("/tmp/dem_test_cont2.ckpt", key);
  a.step(100);
  b.step(100);
  EXPECT_EQ(a.stateHash(), b.stateHash());
}

TEST_F(BedFixture, SameHashForSameThreadCount) {
  const uint64_t key = bedConfigKey(*scene_);
  sim_->saveCheckpoint("/tmp/dem_test_threads.ckpt", key);
  uint64_t h[4];
  for (int run = 0; run < 4; ++run) {
    SimulationConfig cfg = sim_->config();
    cfg.threads = 1 + run / 2;  // 1, 1, 2, 2
    Simulation s(scene_->materials, cfg);
    s.loadCheckpoint("/tmp/dem_test_threads.ckpt", key);
    // disturb the bed: a tool pushes through it (mesh contacts, rebuilds, spatial sorts)
    BodyKinematics k;
    k.position = Eigen::Vector3d(0.0, 0.04, 0.02);
    const int mi = s.addMesh(TriangleMesh::box(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.01, 0.02, 0.1)), 1, k);
    s.setMeshMotion(mi, [k](double t) { BodyKinematics q = k; q.velocity = Eigen::Vector3d(1.0, 0, 0); q.position.x() += 1.0 * t; return q; });
    s.step(1500);
    h[run] = s.stateHash();
    EXPECT_GT(s.stats().neighbor_rebuilds, 2);
  }
  EXPECT_EQ(h[0], h[1]);  // 1 thread, twice
  EXPECT_EQ(h[2], h[3]);  // 2 threads, twice
}

TEST_F(BedFixture, TrenchAndPlaceSensor) {
  const uint64_t key = bedConfigKey(*scene_);
  sim_->saveCheckpoint("/tmp/dem_test_trench.ckpt", key);
  Simulation s(scene_->materials, sim_->config());
  s.loadCheckpoint("/tmp/dem_test_trench.ckpt", key);
  const BedReport before = measureBed(s, scene_->bed);
  const TrenchReport t = trenchAndPlace(*scene_, s);
  ASSERT_GE(t.clump, 0);
  EXPECT_GT(t.removed, 0);
  EXPECT_GT(t.refilled, 0);
  EXPECT_LE(t.refilled, t.removed);
  EXPECT_DOUBLE_EQ(s.clumpMass(t.clump), 0.0856);
  const auto st = s.clumpState(t.clump);
  // buried: below the surface, above the floor, near the requested place
  EXPECT_LT(st.position.z(), t.after.surface_height_m);
  EXPECT_GT(st.position.z(), 0.0);
  EXPECT_NEAR(st.position.z(), before.surface_height_m - 0.05, 0.02);
  EXPECT_NEAR(st.position.x(), 0.05, 0.02);
  EXPECT_TRUE(t.after.settled);
}

TEST(Determinism, SameInputSameHashAndPinnedGolden) {
  // tiny deposition (60 spheres, 0.2 s, 1 thread) run twice; the hash is pinned in test/data/dem
  const std::string yaml = smallScene(60, 5, false);
  uint64_t h[2];
  for (int rep = 0; rep < 2; ++rep) {
    auto sc = loadSceneConfigString(yaml, "tiny", ".");
    sc.bed.settle_max_time_s = 0.2;
    sc.simulation.threads = 1;
    auto sim = makeSimulation(sc, 2.0);
    depositBed(sc, *sim);
    h[rep] = sim->stateHash();
  }
  EXPECT_EQ(h[0], h[1]);
  const std::string golden = std::string(SOILBIN_SOURCE_DIR) + "/test/data/dem/determinism_hash.txt";
  if (std::getenv("SOILBIN_REGENERATE_GOLDEN")) {
    std::ofstream o(golden);
    o << std::hex << h[0] << "\n";
  }
  std::ifstream in(golden);
  ASSERT_TRUE(in) << golden << " missing; run with SOILBIN_REGENERATE_GOLDEN=1 to create it";
  uint64_t pinned = 0;
  in >> std::hex >> pinned;
  EXPECT_EQ(h[0], pinned) << "final-state hash changed: review the physics change and regenerate with "
                             "SOILBIN_REGENERATE_GOLDEN=1";
}

TEST(Deposition, PaperClumpBedSettles) {
  std::string yaml = smallScene(60, 9, false);
  yaml.replace(yaml.find("  seed:"), 0, "  particle_shape: paper_clump\n");
  auto sc = loadSceneConfigString(yaml, "clumps", ".");
  sc.bed.settle_max_time_s = 0.6;
  auto sim = makeSimulation(sc, 2.0);
  const BedReport r = depositBed(sc, *sim);
  EXPECT_EQ(sim->clumpCount(), 60);
  EXPECT_EQ(r.spheres, 240);
  EXPECT_EQ(r.bodies, 60);
  EXPECT_TRUE(r.settled);
  for (int c = 0; c < sim->clumpCount(); ++c) {
    const auto k = sim->clumpState(c);
    EXPECT_GT(k.position.z(), 0.0);
    EXPECT_NEAR(k.orientation.norm(), 1.0, 1e-12);
  }
}

TEST(Deposition, TrenchAndPlaceInClumpBed) {
  std::string yaml = smallScene(50, 13, true);
  yaml.replace(yaml.find("  seed:"), 0, "  particle_shape: paper_clump\n");
  yaml.replace(yaml.find("trench_length_m: 0.05"), 21, "trench_length_m: 0.08");
  auto sc = loadSceneConfigString(yaml, "clumps_sensor", ".");
  sc.bed.settle_max_time_s = 0.5;
  auto sim = makeSimulation(sc, 2.0);
  depositBed(sc, *sim);
  const TrenchReport t = trenchAndPlace(sc, *sim);
  EXPECT_GT(t.removed, 0);
  // soil clumps removed, refilled clumps added, plus the sensor
  EXPECT_EQ(sim->clumpCount(), 50 - t.removed + t.refilled + 1);
  EXPECT_DOUBLE_EQ(sim->clumpMass(t.clump), 0.0856);
  EXPECT_TRUE(sim->clumpState(t.clump).position.allFinite());
}

TEST(BedCache, SecondCallLoadsTheCheckpoint) {
  auto sc = loadSceneConfigString(smallScene(40, 3, false), "cache", ".");
  sc.bed.settle_max_time_s = 0.15;
  const std::string dir = "/tmp";
  std::remove(bedCachePath(sc, dir).c_str());
  BedReport r1, r2;
  auto a = loadOrDepositBed(sc, dir, &r1);
  auto b = loadOrDepositBed(sc, dir, &r2);
  EXPECT_FALSE(r1.from_cache);
  EXPECT_TRUE(r2.from_cache);
  EXPECT_EQ(a->stateHash(), b->stateHash());
  // another seed is another key, another file
  auto sc2 = sc;
  sc2.bed.seed = 4;
  EXPECT_NE(bedConfigKey(sc), bedConfigKey(sc2));
  EXPECT_NE(bedCachePath(sc, dir), bedCachePath(sc2, dir));
  // the cached bed runs with the configured step, not the doubled deposition step
  // 20 % of T_R of the smallest radius the bed may hold (6.965 mm)
  EXPECT_DOUBLE_EQ(a->timeStep(), 0.2 * rayleighTimeStep(0.006965, 2900, 7.5e8, 0.4));
}

}  // namespace
}  // namespace soilbin_twin::dem
