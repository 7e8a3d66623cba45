// SPDX-License-Identifier: MIT
// The effect registry: every registered effect is found, reads its YAML parameters, keeps
// Newton's third law and finite output, gives no force without overlap, and changes a
// contact when switched on; with no effect enabled the result is exactly the base model.
#include <gtest/gtest.h>

#include <random>

#include "dem_test_util.h"
#include "soilbin_twin/dem/effects/registry.h"
#include "soilbin_twin/dem/scene_config.h"

namespace soilbin_twin::dem {
namespace {
using namespace test;

EffectValues nonDefault(const ContactEffect& e) {
  EffectValues v;
  for (const auto& p : e.parameters()) {
    double x = p.default_value;
    if (std::isfinite(p.range.max) && p.range.max > 0) x = std::min(p.range.max, std::max(x, 1.0) * 1e4);
    else x = std::max(x, 1.0) * 1e4;
    if (p.name == "reference_height_m") x = 1.0;
    v[p.name] = x;
  }
  return v;
}

TEST(EffectRegistry, KnownTypesAndUnknownRejected) {
  ASSERT_GE(contactEffectRegistry().size(), 2u);
  for (const auto& r : contactEffectRegistry()) {
    auto e = makeContactEffect(r.type);
    EXPECT_EQ(e->type(), r.type);
    for (const auto& p : e->parameters()) {
      EXPECT_TRUE(p.range.contains(p.default_value)) << r.type << "." << p.name;
      EXPECT_FALSE(p.description.empty());
    }
  }
  EXPECT_THROW(makeContactEffect("no_such_effect"), std::invalid_argument);
}

// Contact 0 between two particles, contact 1 between a particle and a tool.
struct TwoContacts {
  int32_t part[2] = {0, 1}, mi[2] = {0, 0}, mj[2] = {0, 1};
  uint8_t g[2] = {0, 1};
  Eigen::Vector3d n[2] = {Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX()};
  double ov[2] = {0.0, 0.0}, rs[2] = {0.0035, 0.007};
  Eigen::Vector3d pt[2] = {Eigen::Vector3d(0, 0, 0.1), Eigen::Vector3d(0, 0, 0.2)};
  Eigen::Vector3d vr[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  Eigen::Vector3d f[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  void run(const ContactEffect& e) { e.accumulate(ContactBatch{2, part, mi, mj, g, n, ov, rs, pt, vr}, f); }
};

TEST(EffectRegistry, EveryEffectZeroWithoutOverlapAndFinite) {
  for (const auto& r : contactEffectRegistry()) {
    auto e = makeContactEffect(r.type);
    e->configure(nonDefault(*e), paperTable());
    TwoContacts t;
    t.run(*e);
    EXPECT_EQ(t.f[0].norm(), 0.0) << r.type;
    EXPECT_EQ(t.f[1].norm(), 0.0) << r.type;
    t.ov[0] = t.ov[1] = 1e-4;
    t.run(*e);
    EXPECT_TRUE(t.f[0].allFinite() && t.f[1].allFinite()) << r.type;
  }
}

TEST(EffectRegistry, EveryEffectAddsNothingOutsideItsContacts) {
  // contacts() tells the engine which batches to skip: the effect must add nothing there
  for (const auto& r : contactEffectRegistry()) {
    auto e = makeContactEffect(r.type);
    e->configure(nonDefault(*e), paperTable());
    TwoContacts t;
    t.ov[0] = t.ov[1] = 1e-4;
    t.vr[0] = Eigen::Vector3d(0.1, 0.2, -0.3);
    t.vr[1] = Eigen::Vector3d(0.3, -0.1, 0.2);
    t.run(*e);
    if (e->contacts() == EffectContacts::kGeometry) {
      EXPECT_EQ(t.f[0].norm(), 0.0) << r.type << " acts on a particle pair";
    }
    if (e->contacts() == EffectContacts::kParticlePairs) {
      EXPECT_EQ(t.f[1].norm(), 0.0) << r.type << " acts on geometry";
    }
    EXPECT_GT(t.f[0].norm() + t.f[1].norm(), 0.0) << r.type << " acts on nothing";
  }
}

// A free cluster of touching spheres (no walls, no gravity) with pair effects on, at 1 or
// 2 threads: the effects run inside the threaded pair pass, chunk by chunk.
struct ClusterRun {
  std::vector<Eigen::Vector3d> x;  // by particle id
  double momentum_error;
  uint64_t hash;
};
ClusterRun runCluster(int threads, bool with_effects, RollingModel rolling = RollingModel::kConstantTorque, bool simd = true) {
  SimulationConfig cfg = noGravity(2e-6);
  cfg.threads = threads;
  cfg.model.rolling_model = rolling;
  cfg.simd_pair_kernel = simd;  // false: the scalar pair loop and its effect batches instead of the pair kernel
  cfg.initial_overlap_tolerance_m = 2e-5;
  std::vector<std::unique_ptr<ContactEffect>> effects;
  if (with_effects) {
    effects.push_back(makeContactEffect(parseEffectSpec("capillary_cohesion", {{"surface_tension_n_per_m", 5.0}}), paperTable()));
    effects.push_back(makeContactEffect(parseEffectSpec("rate_dependent_damping", {{"viscosity_pa_s", 50.0}}), paperTable()));
  }
  Simulation sim(paperTable(), cfg, std::move(effects));
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double r = 0.004, spacing = 2 * r - 1e-5;
  for (int iz = 0; iz < 8; ++iz)
    for (int iy = 0; iy < 8; ++iy)
      for (int ix = 0; ix < 8; ++ix)
        sim.addSphere(Eigen::Vector3d(ix, iy, iz) * spacing, r, 0, Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.05,
                      Eigen::Vector3d(u(rng), u(rng), u(rng)) * 5.0);
  auto momentum = [&]() -> Eigen::Vector3d {
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    for (const auto& v : sim.velocities()) p += v;
    return sphereMass(2900, r) * p;
  };
  const Eigen::Vector3d p0 = momentum();
  sim.step(100);
  ClusterRun out;
  out.momentum_error = (momentum() - p0).norm();
  out.hash = sim.stateHash();
  for (int id = 0; id < sim.sphereCount(); ++id) out.x.push_back(sim.positions()[sim.indexOfId(id)]);
  return out;
}

double maxDistance(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b) {
  double d = 0.0;
  for (size_t i = 0; i < a.size(); ++i) d = std::max(d, (a[i] - b[i]).norm());
  return d;
}

TEST(EffectsPass, ThreadedPassKeepsNewtonsThirdLawAndAgreesAcrossThreadCounts) {
  const std::pair<RollingModel, bool> paths[] = {
      {RollingModel::kConstantTorque, true}, {RollingModel::kEpsd, true}, {RollingModel::kEpsd, false}};
  for (const auto& [rolling, simd] : paths) {
    const ClusterRun off = runCluster(2, false, rolling, simd);
    const ClusterRun one = runCluster(1, true, rolling, simd), two = runCluster(2, true, rolling, simd);
    const ClusterRun again = runCluster(2, true, rolling, simd);
    EXPECT_LT(off.momentum_error, 1e-15);
    EXPECT_LT(one.momentum_error, 1e-15);
    EXPECT_LT(two.momentum_error, 1e-15);
    EXPECT_EQ(two.hash, again.hash);  // bitwise for a given thread count
    // the effects move the spheres by micrometres; 1 and 2 threads differ only by rounding
    EXPECT_GT(maxDistance(two.x, off.x), 1e-7);
    EXPECT_LT(maxDistance(one.x, two.x), 1e-13);
  }
}

// Two spheres on a tool plate under gravity, squeezed; returns total momentum change error
// and the final state hash.
struct PairRun {
  double momentum_error;
  uint64_t hash;
  double plate_force_z;
};
PairRun runPair(std::vector<std::unique_ptr<ContactEffect>> effects) {
  SimulationConfig cfg = noGravity(2e-6);
  Simulation sim(paperTable(), cfg, std::move(effects));
  sim.addSphere(Eigen::Vector3d(0, 0, 0), 0.007, 0, Eigen::Vector3d(0.2, 0, 0.01), Eigen::Vector3d(1, 2, 3));
  sim.addSphere(Eigen::Vector3d(0.0142, 0, 0.001), 0.007, 0, Eigen::Vector3d(-0.2, 0, 0), Eigen::Vector3d(0, -2, 0));
  const auto plate = TriangleMesh::fromTriangles({{Eigen::Vector3d(-1, -1, 0), Eigen::Vector3d(1, -1, 0), Eigen::Vector3d(1, 1, 0)},
                                                  {Eigen::Vector3d(-1, -1, 0), Eigen::Vector3d(1, 1, 0), Eigen::Vector3d(-1, 1, 0)}});
  BodyKinematics k;
  k.position = Eigen::Vector3d(0, 0, -0.00699);  // sphere 0 starts on the plate
  const int mi = sim.addMesh(plate, 1, k);
  const double m = sphereMass(2900, 0.007);
  Eigen::Vector3d p0 = m * (sim.velocities()[0] + sim.velocities()[1]);
  Eigen::Vector3d impulse = Eigen::Vector3d::Zero();
  double fz = 0;
  for (int s = 0; s < 2000; ++s) {
    sim.step();
    impulse += sim.meshForce(mi) * 2e-6;
    fz += sim.meshForce(mi).z();
  }
  Eigen::Vector3d p1 = m * (sim.velocities()[0] + sim.velocities()[1]);
  return {(p1 - p0 + impulse).norm(), sim.stateHash(), fz};
}

TEST(EffectRegistry, EveryEffectKeepsNewtonsThirdLawAndChangesResult) {
  const PairRun base = runPair({});
  EXPECT_LT(base.momentum_error, 1e-12);
  for (const auto& r : contactEffectRegistry()) {
    auto e = makeContactEffect(r.type);
    e->configure(nonDefault(*e), paperTable());
    std::vector<std::unique_ptr<ContactEffect>> v;
    v.push_back(std::move(e));
    const PairRun with = runPair(std::move(v));
    EXPECT_LT(with.momentum_error, 1e-12) << r.type;
    EXPECT_NE(with.hash, base.hash) << r.type << " did not change the result";
    // configured with its defaults (all zero), an effect must not change anything
    auto d = makeContactEffect(r.type);
    EffectValues defaults;
    for (const auto& p : d->parameters()) defaults[p.name] = p.default_value;
    d->configure(defaults, paperTable());
    std::vector<std::unique_ptr<ContactEffect>> vd;
    vd.push_back(std::move(d));
    EXPECT_EQ(runPair(std::move(vd)).hash, base.hash) << r.type;
  }
}

TEST(EffectConfig, AdhesionReadFromYamlPullsOnTool) {
  const std::string yaml =
      "dem:\n  materials_file: " + std::string(SOILBIN_SOURCE_DIR) + "/config/dem/paper_materials_spheres.yaml\n"
      "  effects:\n    - {type: soil_tool_adhesion, params: {energy_density_j_per_m3: 2.0e+6}}\n";
  auto sc = loadSceneConfigString(yaml, "effects.yaml", ".");
  ASSERT_EQ(sc.effects.size(), 1u);
  EXPECT_DOUBLE_EQ(sc.effects[0].values.at("energy_density_j_per_m3"), 2.0e6);
  auto effects = sc.makeEffects();
  EXPECT_EQ(effects[0]->type(), "soil_tool_adhesion");
  // the adhesion lowers the push of a sphere pressed into a tool plate
  auto press = [&](std::vector<std::unique_ptr<ContactEffect>> eff) {
    Simulation sim(sc.materials, noGravity(1e-6), std::move(eff));
    const int mi = sim.addMesh(TriangleMesh::box(Eigen::Vector3d(-0.1, -0.1, -0.1), Eigen::Vector3d(0.1, 0.1, 0)),
                               sc.materials.index("wall_and_tools"));
    sim.addSphere(Eigen::Vector3d(0, 0, 0.007 - 1e-4), 0.007, sc.materials.index("sandy_soil"));
    sim.step();
    return sim.meshForce(mi).z();
  };
  const double f0 = press({});
  const double f1 = press(sc.makeEffects());
  EXPECT_NEAR(f1 - f0, 2.0e6 * 2 * kPi * 0.007 * 1e-4, 1e-9);  // tool pulled up by k_a 2 pi R delta
}

TEST(EffectConfig, BadParametersRejected) {
  const std::string base = "dem:\n  materials_file: " + std::string(SOILBIN_SOURCE_DIR) + "/config/dem/paper_materials_spheres.yaml\n";
  EXPECT_THROW(loadSceneConfigString(base + "  effects:\n    - {type: soil_tool_adhesion, params: {energy_density_j_per_m3: -1.0}}\n", "x", "."),
               core::ConfigError);
  EXPECT_THROW(loadSceneConfigString(base + "  effects:\n    - {type: soil_tool_adhesion, params: {energy_density: 1.0}}\n", "x", "."),
               core::ConfigError);
  EXPECT_THROW(loadSceneConfigString(base + "  effects:\n    - {type: magic}\n", "x", "."), core::ConfigError);
}

}  // namespace
}  // namespace soilbin_twin::dem
