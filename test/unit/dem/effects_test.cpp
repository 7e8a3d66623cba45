// SPDX-License-Identifier: MIT
// The effect registry: every registered effect is found, reads its YAML parameters, keeps
// Newton's third law and finite output, gives no force without overlap, and changes a
// contact when switched on; with no effect enabled the result is exactly the base model.
#include <gtest/gtest.h>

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

TEST(EffectRegistry, EveryEffectZeroWithoutOverlapAndFinite) {
  for (const auto& r : contactEffectRegistry()) {
    auto e = makeContactEffect(r.type);
    e->configure(nonDefault(*e), paperTable());
    int32_t part[2] = {0, 1}, mi[2] = {0, 0}, mj[2] = {0, 1};
    uint8_t g[2] = {0, 1};
    Eigen::Vector3d n[2] = {Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX()};
    double ov[2] = {0.0, 0.0}, rs[2] = {0.0035, 0.007};
    Eigen::Vector3d pt[2] = {Eigen::Vector3d(0, 0, 0.1), Eigen::Vector3d(0, 0, 0.2)};
    Eigen::Vector3d vr[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
    ContactBatch b{2, part, mi, mj, g, n, ov, rs, pt, vr};
    Eigen::Vector3d f[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
    e->accumulate(b, f);
    EXPECT_EQ(f[0].norm(), 0.0) << r.type;
    EXPECT_EQ(f[1].norm(), 0.0) << r.type;
    ov[0] = ov[1] = 1e-4;
    e->accumulate(b, f);
    EXPECT_TRUE(f[0].allFinite() && f[1].allFinite()) << r.type;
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
