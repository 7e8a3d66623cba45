// SPDX-License-Identifier: MIT
// Every shipped file in config/dem loads and validates; bad files are refused with the
// file, key, value and allowed range in the message.
#include <gtest/gtest.h>

#include <dirent.h>

#include <string>
#include <vector>

#include "soilbin_twin/dem/scene_config.h"

namespace soilbin_twin::dem {
namespace {

std::vector<std::string> yamlFiles(const std::string& dir) {
  std::vector<std::string> out;
  if (DIR* d = opendir(dir.c_str())) {
    while (dirent* e = readdir(d)) {
      std::string n = e->d_name;
      if (n.size() > 5 && n.substr(n.size() - 5) == ".yaml") out.push_back(dir + "/" + n);
    }
    closedir(d);
  }
  return out;
}

TEST(DemConfig, EveryShippedFileLoads) {
  const auto files = yamlFiles(std::string(SOILBIN_SOURCE_DIR) + "/config/dem");
  ASSERT_GE(files.size(), 4u);
  for (const auto& f : files) {
    SCOPED_TRACE(f);
    SceneConfig sc;
    ASSERT_NO_THROW(sc = loadSceneConfig(f));
    EXPECT_TRUE(sc.materials.validate().empty());
    EXPECT_TRUE(sc.materials.hasMaterial("sandy_soil"));
  }
}

TEST(DemConfig, PaperTablesRead) {
  const auto sc = loadSceneConfig(std::string(SOILBIN_SOURCE_DIR) + "/config/dem/bench_scene.yaml");
  const auto& m = sc.materials;
  const int soil = m.index("sandy_soil"), sensor = m.index("displacement_sensor"), wall = m.index("wall_and_tools");
  EXPECT_DOUBLE_EQ(m.material(soil).yield_strength_pa, 1.0e7);
  EXPECT_DOUBLE_EQ(m.material(sensor).yield_strength_pa, 5.35e5);
  EXPECT_TRUE(std::isinf(m.material(wall).yield_strength_pa));
  EXPECT_DOUBLE_EQ(m.pair(soil, soil).static_friction, 0.49);
  EXPECT_DOUBLE_EQ(m.pair(soil, wall).rolling_friction, 0.6);
  EXPECT_DOUBLE_EQ(m.pair(sensor, soil).restitution, 0.1);
  EXPECT_DOUBLE_EQ(m.pair(sensor, wall).cohesion_energy_density_j_per_m3, 8.0e3);
  EXPECT_EQ(sc.bed.particle_count, 20000);
  const auto cl = loadSceneConfig(std::string(SOILBIN_SOURCE_DIR) + "/config/dem/paper_materials_clumps.yaml");
  EXPECT_DOUBLE_EQ(cl.materials.pair(0, 0).static_friction, 0.24);
  EXPECT_DOUBLE_EQ(cl.materials.pair(0, 0).rolling_friction, 0.2);
}

// A bed is deposited without the sensor: its cache key holds the bed's own materials and
// pairs, so an experiment on the sensor material reuses the bed; the soil's do change it.
TEST(DemConfig, BedKeyHoldsOnlyTheMaterialsOfTheBed) {
  const auto base = loadSceneConfig(std::string(SOILBIN_SOURCE_DIR) + "/config/dem/bench_scene.yaml");
  auto other_sensor = base;
  auto sensor = other_sensor.materials.material(other_sensor.materials.index("displacement_sensor"));
  sensor.yield_strength_pa *= 3;
  MaterialTable changed;
  for (int a = 0; a < base.materials.size(); ++a)
    changed.addMaterial(base.materials.material(a).name == "displacement_sensor" ? sensor : base.materials.material(a));
  for (int a = 0; a < base.materials.size(); ++a)
    for (int b = a; b < base.materials.size(); ++b)
      if (base.materials.hasPair(a, b)) changed.setPair(a, b, base.materials.pair(a, b));
  other_sensor.materials = changed;
  EXPECT_EQ(bedConfigKey(base), bedConfigKey(other_sensor));
  EXPECT_NE(bedConfigText(base, {"displacement_sensor"}), bedConfigText(other_sensor, {"displacement_sensor"}));
  auto other_soil = base;
  auto pp = base.materials.pair(0, 0);
  pp.static_friction += 0.01;
  other_soil.materials.setPair(0, 0, pp);
  EXPECT_NE(bedConfigKey(base), bedConfigKey(other_soil));
}

TEST(DemConfig, BadValuesNameFileKeyValueAndRange) {
  const std::string mat =
      "dem:\n  materials:\n    soil: {density_kg_per_m3: 2.9e+3, youngs_modulus_pa: 2.1e+9, shear_modulus_pa: 7.5e+8,"
      " poisson_ratio: 0.4, yield_strength_pa: 1.0e+7}\n  pairs:\n";
  auto expectError = [&](const std::string& pair, const std::string& needle) {
    try {
      loadSceneConfigString(mat + pair, "bad.yaml", ".");
      ADD_FAILURE() << "accepted: " << pair;
    } catch (const core::ConfigError& e) {
      const std::string w = e.what();
      EXPECT_NE(w.find("bad.yaml"), std::string::npos) << w;
      EXPECT_NE(w.find(needle), std::string::npos) << w;
    }
  };
  const std::string ok = "restitution: 0.6, static_friction: 0.49, rolling_friction: 0.39, damping_factor: 0.5, stiffness_factor: 0.85, cohesion_energy_density_j_per_m3: 0.0";
  expectError("    - {material_a: soil, material_b: soil, restitution: 1.5, static_friction: 0.49, rolling_friction: 0.39, damping_factor: 0.5, stiffness_factor: 0.85, cohesion_energy_density_j_per_m3: 0.0}\n", "restitution");
  expectError("    - {material_a: soil, material_b: soil, restitution: 0.6, static_friction: -0.49, rolling_friction: 0.39, damping_factor: 0.5, stiffness_factor: 0.85, cohesion_energy_density_j_per_m3: 0.0}\n", "static_friction");
  expectError("    - {material_a: soil, material_b: clay, " + ok + "}\n", "clay");
  expectError("    - {material_a: soil, material_b: soil, colour: red, " + ok + "}\n", "colour");
  // the blow-up guard of one pair: read, its material names and its range checked
  const std::string pair = "    - {material_a: soil, material_b: soil, " + ok + "}\n";
  const auto guarded = loadSceneConfigString(
      mat + pair + "  max_overlap_fraction: 0.9\n  pair_max_overlap_fraction:\n    - {material_a: soil, material_b: soil, max_overlap_fraction: 1.5}\n",
      "guard.yaml", ".");
  ASSERT_EQ(guarded.simulation.pair_max_overlap_fraction.size(), 1u);
  EXPECT_DOUBLE_EQ(guarded.simulation.pair_max_overlap_fraction[0].max_overlap_fraction, 1.5);
  EXPECT_DOUBLE_EQ(guarded.simulation.max_overlap_fraction, 0.9);
  expectError(pair + "  pair_max_overlap_fraction:\n    - {material_a: soil, material_b: sensor, max_overlap_fraction: 1.5}\n", "sensor");
  expectError(pair + "  pair_max_overlap_fraction:\n    - {material_a: soil, material_b: soil, max_overlap_fraction: 2.5}\n",
              "pair_max_overlap_fraction[0].max_overlap_fraction");
  expectError(pair + "  max_overlap_fraction: 1.5\n", "max_overlap_fraction");
  try {
    loadSceneConfigString("dem:\n  materials:\n    soil: {density_kg_per_m3: 2.9e+3, youngs_modulus_pa: -2.1e+9, shear_modulus_pa: 7.5e+8, poisson_ratio: 0.4}\n  pairs: []\n", "neg.yaml", ".");
    ADD_FAILURE();
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("youngs_modulus_pa"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace soilbin_twin::dem
