// SPDX-License-Identifier: MIT
// Pass sets, effect specs, the VP scenario's checks and the merge of scenario records
// (no DEM run: everything here is refused or merged before a step is taken).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "soilbin_twin/core/yaml_config.h"
#include "soilbin_twin/dem/scene_config.h"
#include "soilbin_twin/twin/base_parameters.h"
#include "soilbin_twin/twin/effect_admissibility.h"
#include "soilbin_twin/twin/pass_set.h"
#include "twin_test_passes.h"

namespace soilbin_twin::twin {
namespace {
namespace fs = std::filesystem;
const std::string kConfig = std::string(SOILBIN_SOURCE_DIR) + "/config/twin/";

std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

std::string writeTemp(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / name;
  std::ofstream(p) << text;
  return p.string();
}

TEST(PassSet, ShippedSetLoadsWithItsThreeScenarios) {
  const auto s = PassSetConfig::loadFile(kConfig + "pass_set_small.yaml");
  ASSERT_TRUE(s.hp && s.sweep && s.vp);
  EXPECT_EQ(s.hp->tool, "hp");
  EXPECT_EQ(s.sweep->tool, "sweep");
  EXPECT_EQ(s.vp->tool, "vp");
  EXPECT_DOUBLE_EQ(s.vp->vp_cone_area_m2, 3.85e-3);
  EXPECT_DOUBLE_EQ(s.vp->vp_record_cone_area_m2, 1.0e-4);
}

TEST(PassSet, BadSetsNameTheKey) {
  const std::string wrong = writeTemp("_test_set_wrong.yaml", "pass_set:\n  sweep: " + kConfig + "set_small_hp.yaml\n");
  EXPECT_NE(messageOf([&] { PassSetConfig::loadFile(wrong); }).find("is a 'hp' scenario, not 'sweep'"), std::string::npos);
  const std::string missing = writeTemp("_test_set_missing.yaml", "pass_set:\n  hp: no_such_file.yaml\n");
  EXPECT_NE(messageOf([&] { PassSetConfig::loadFile(missing); }).find("no_such_file.yaml"), std::string::npos);
  const std::string empty = writeTemp("_test_set_empty.yaml", "pass_set: {}\n");
  EXPECT_NE(messageOf([&] { PassSetConfig::loadFile(empty); }).find("at least one of hp, sweep, vp"), std::string::npos);
  const std::string extra = writeTemp("_test_set_extra.yaml", "pass_set:\n  hp: " + kConfig + "set_small_hp.yaml\n  hpp: x.yaml\n");
  EXPECT_NE(messageOf([&] { PassSetConfig::loadFile(extra); }).find("hpp"), std::string::npos);
  for (const char* f : {"_test_set_wrong.yaml", "_test_set_missing.yaml", "_test_set_empty.yaml", "_test_set_extra.yaml"})
    fs::remove(fs::temp_directory_path() / f);
}

TEST(PassSet, PaperSetFitsItsBed) {
  // The paper's geometry (3 x 0.7 x 0.5 m, HP and sweep at 0.25 m, VP at five points): too
  // big to run in a test, but every scenario must accept the paper's passes.
  const auto s = PassSetConfig::loadFile(kConfig + "pass_set_paper.yaml");
  ASSERT_TRUE(s.hp && s.sweep && s.vp);
  EXPECT_EQ(messageOf([&] { TwinReplay(*s.hp, test::horizontalPass("hp_sweep", 3.0), dem::loadSceneConfig(s.hp->scene_file)); }), "");
  EXPECT_EQ(messageOf([&] { TwinReplay(*s.sweep, test::horizontalPass("hp_sweep", 3.0), dem::loadSceneConfig(s.sweep->scene_file)); }), "");
  EXPECT_EQ(messageOf([&] { TwinReplay(*s.vp, test::verticalPass(1.25, 0.3), dem::loadSceneConfig(s.vp->scene_file)); }), "");
}

TEST(PassSet, ToolsThatDoNotFitTheBedAreRefused) {
  // the paper's 0.3 m sweep on the 0.16 m wide small bed
  auto sweep = TwinConfig::loadFile(kConfig + "set_small_sweep.yaml");
  sweep.measured_meshes = {std::string(SOILBIN_SOURCE_DIR) + "/config/tools/sweep.stl"};
  const auto scene = dem::loadSceneConfig(sweep.scene_file);
  const std::string wide = messageOf([&] { TwinReplay(sweep, test::horizontalPass("sweep", 2.0), scene); });
  EXPECT_NE(wide.find("m wide: it does not fit the 0.16 m wide bed"), std::string::npos) << "[" << wide << "]";
  // the paper's 0.25 m depth in the 0.11 m deep small bed
  auto hp = TwinConfig::loadFile(kConfig + "set_small_hp.yaml");
  hp.tool_depth_override_m = -1.0;
  const std::string deep = messageOf([&] { TwinReplay(hp, test::horizontalPass("hp", 2.0), scene); });
  EXPECT_NE(deep.find("tool depth 0.25 m does not fit the bed"), std::string::npos) << deep;
}

TEST(EffectSpec, DefaultsFilledAndBadInputNamed) {
  const auto s = dem::parseEffectSpec("depth_compaction", {{"cohesion_gradient_j_per_m4", 2e6}});
  EXPECT_DOUBLE_EQ(s.values.at("cohesion_gradient_j_per_m4"), 2e6);
  EXPECT_DOUBLE_EQ(s.values.at("reference_height_m"), 0.0);  // default filled in
  EXPECT_NE(messageOf([] { dem::parseEffectSpec("moisture", {}); }).find("registered: soil_tool_adhesion"), std::string::npos);
  EXPECT_NE(messageOf([] { dem::parseEffectSpec("capillary_cohesion", {{"tension", 1.0}}); }).find("surface_tension_n_per_m"),
            std::string::npos);
  const std::string range = messageOf([] { dem::parseEffectSpec("soil_tool_friction", {{"friction_increase", -0.1}}); });
  EXPECT_NE(range.find("friction_increase = -0.1"), std::string::npos) << range;
  EXPECT_NE(range.find("[0, 2]"), std::string::npos) << range;
}


/// A diagnosis config of the tiny pass set with one catalog entry, in the temporary folder.
std::string writeTinyDiagnosis(const std::string& name, const std::string& entry) {
  const std::string data = std::string(SOILBIN_SOURCE_DIR) + "/test/data/twin/tiny/";
  return writeTemp(name, "diagnosis:\n  compare_file: " + data + "compare_tiny.yaml\n  pass_set_file: " + data +
                             "pass_set_tiny.yaml\n  baseline_seed: 1\n  replicate_seeds: [2, 3, 4, 5, 6, 7]\n"
                             "  catalog:\n    - " + entry + "\n");
}

compare::DiagnosisSetup loadChecked(const std::string& path) {
  return compare::DiagnosisSetup::loadFile(path, effectRegistryCheck());
}

// A diagnosis config is checked against the effect registry when it loads: the file, the
// catalog entry's key and the refused value are named before any DEM run.
TEST(DiagnosisConfig, CatalogCheckedAgainstTheEffectRegistryAtLoad) {
  const std::string data = std::string(SOILBIN_SOURCE_DIR) + "/test/data/twin/tiny/";
  const auto& write = writeTinyDiagnosis;
  const auto& load = loadChecked;
  EXPECT_NO_THROW(load(data + "diagnosis_tiny.yaml"));
  EXPECT_NO_THROW(load(kConfig + "../diagnosis/demo.yaml"));
  const auto good = write("diag_good.yaml", "{effect: capillary_cohesion, parameter: surface_tension_n_per_m, step: 50, lower: 0, upper: 400}");
  EXPECT_NO_THROW(load(good));
  const auto effect = messageOf([&] { load(write("diag_effect.yaml", "{effect: capilary_cohesion, parameter: surface_tension_n_per_m, step: 50, lower: 0, upper: 400}")); });
  EXPECT_NE(effect.find("diag_effect.yaml"), std::string::npos) << effect;
  EXPECT_NE(effect.find("catalog[0].effect"), std::string::npos) << effect;
  EXPECT_NE(effect.find("capillary_cohesion"), std::string::npos) << effect;  // the registered ones listed
  const auto param = messageOf([&] { load(write("diag_param.yaml", "{effect: capillary_cohesion, parameter: tension, step: 50, lower: 0, upper: 400}")); });
  EXPECT_NE(param.find("catalog[0].parameter"), std::string::npos) << param;
  const auto upper = messageOf([&] { load(write("diag_upper.yaml", "{effect: capillary_cohesion, parameter: surface_tension_n_per_m, step: 50, lower: 0, upper: 4000}")); });
  EXPECT_NE(upper.find("catalog[0].upper"), std::string::npos) << upper;
  EXPECT_NE(upper.find("4000"), std::string::npos) << upper;
  EXPECT_NE(upper.find("[0, 1000]"), std::string::npos) << upper;
  const auto fixed = messageOf([&] { load(write("diag_fixed.yaml", "{effect: depth_compaction, parameter: cohesion_gradient_j_per_m4, step: 6e6, lower: 0, upper: 4e7, fixed: {reference_height: 0.09}}")); });
  EXPECT_NE(fixed.find("catalog[0].fixed.reference_height"), std::string::npos) << fixed;
  // fingerprint_beds: the baseline's bed and the replicates' (six here), so 1 .. 7
  auto beds = [&](const std::string& name, const std::string& value) {
    return writeTemp(name, "diagnosis:\n  compare_file: " + data + "compare_tiny.yaml\n  pass_set_file: " + data +
                               "pass_set_tiny.yaml\n  baseline_seed: 1\n  replicate_seeds: [2, 3, 4, 5, 6, 7]\n"
                               "  fingerprint_beds: " + value + "\n  catalog:\n    - {effect: capillary_cohesion, "
                               "parameter: surface_tension_n_per_m, step: 50, lower: 0, upper: 400}\n");
  };
  EXPECT_EQ(load(beds("diag_beds_ok.yaml", "7")).plan.fingerprint_beds, 7);
  EXPECT_EQ(load(good).plan.fingerprint_beds, 1);  // absent: one bed, as before
  const auto too_many = messageOf([&] { load(beds("diag_beds.yaml", "8")); });
  EXPECT_NE(too_many.find("diag_beds.yaml"), std::string::npos) << too_many;
  EXPECT_NE(too_many.find("fingerprint_beds"), std::string::npos) << too_many;
  EXPECT_NE(too_many.find("8"), std::string::npos) << too_many;
  // without the check (the compare layer alone) the same file loads: the check is the engine's
  EXPECT_NO_THROW(compare::DiagnosisSetup::loadFile(write("diag_effect2.yaml", "{effect: capilary_cohesion, parameter: x, step: 50, lower: 0, upper: 400}")));
}
// Effect values the engine cannot run are known before a DEM step: the soft sensor's contacts
// collapse under depth compaction of 1.5e7 J/m^3 per m (the value that blew the demo up at
// t = 0.56 s), a bound is found between a stable and an unstable value, a huge viscosity fails
// the damping criterion at a coarse step, and a catalog range is narrowed with its fingerprint step.
TEST(EffectAdmissibility, UnstableValuesAreFoundBeforeAnyRun) {
  const auto set = PassSetConfig::loadFile(kConfig + "pass_set_small.yaml");
  const auto scene = dem::loadSceneConfig(set.hp->scene_file);
  const auto sites = contactSites(scene);
  ASSERT_EQ(sites.size(), 4u);  // soil-soil, soil-wall, soil-sensor, sensor-wall
  const auto limits = stabilityLimits(scene);
  EXPECT_GT(limits.time_step_s, 1e-7);
  auto problems = [&](const std::string& text) { return dem::effectStabilityProblems(dem::parseEffectSpec(text), scene.materials, sites, limits); };
  const auto collapse = problems("depth_compaction:cohesion_gradient_j_per_m4=1.5e7,reference_height_m=0.11");
  ASSERT_FALSE(collapse.empty());
  EXPECT_TRUE(std::any_of(collapse.begin(), collapse.end(), [](const std::string& p) {
    return p.find("sandy_soil-displacement_sensor contacts") != std::string::npos;
  })) << collapse.front();
  EXPECT_NE(collapse.front().find("K1 = 5 R* Y"), std::string::npos) << collapse.front();
  EXPECT_TRUE(problems("capillary_cohesion:surface_tension_n_per_m=250").empty());
  EXPECT_TRUE(problems("depth_compaction:cohesion_gradient_j_per_m4=1e5,reference_height_m=0.11").empty());
  auto coarse = limits;  // the viscosity's whole range is stable at the scene's step, not at 1e-4 s
  coarse.time_step_s = 1e-4;
  EXPECT_TRUE(problems("rate_dependent_damping:viscosity_pa_s=1e4").empty());
  const auto damping = dem::effectStabilityProblems(dem::parseEffectSpec("rate_dependent_damping:viscosity_pa_s=1e4"),
                                                    scene.materials, sites, coarse);
  ASSERT_FALSE(damping.empty());
  EXPECT_NE(damping.front().find("c dt / m*"), std::string::npos) << damping.front();
  const auto bound = dem::admissibleUpperBound("depth_compaction", "cohesion_gradient_j_per_m4", {{"reference_height_m", 0.11}},
                                               0.0, 4e7, scene.materials, sites, limits);
  ASSERT_TRUE(bound);
  EXPECT_GT(*bound, 1e5);
  EXPECT_LT(*bound, 1.5e7);
  auto at = [](double v) { return "depth_compaction:cohesion_gradient_j_per_m4=" + std::to_string(v) + ",reference_height_m=0.11"; };
  EXPECT_TRUE(problems(at(*bound)).empty());
  EXPECT_FALSE(problems(at(*bound * 1.01)).empty());
  // a twin model with the unstable value is refused, naming the scene
  TwinModel model;
  model.effects.push_back(dem::parseEffectSpec(at(1.5e7)));
  const auto refused = messageOf([&] { checkModelStability(model, set); });
  EXPECT_NE(refused.find("scene hp"), std::string::npos) << refused;
  // the demo's catalog: compaction narrowed, its step moved to the bound, capillary kept
  auto setup = compare::DiagnosisSetup::loadFile(kConfig + "../diagnosis/demo.yaml", effectRegistryCheck());
  const auto ranges = admissibleRanges(setup, PassSetConfig::loadFile(setup.pass_set_file));
  const auto changed = narrowToAdmissible(setup, ranges);
  ASSERT_FALSE(changed.empty());
  for (const auto& c : setup.plan.candidates) {
    EXPECT_LE(c.step, c.upper) << c.effect;
    if (c.effect == "capillary_cohesion") {
      EXPECT_DOUBLE_EQ(c.upper, 250.0);
    }
    if (c.effect == "depth_compaction") {
      EXPECT_LT(c.upper, 4e7);
    }
  }
}

// The base candidate (issue 15 item 6): its parameter names a base parameter of the soil–soil
// pair, its value is a change of the scene's; the catalog check knows the names, the ranges
// are checked on the pass set's scenes, and the twin applies the change to the bed too.
TEST(BaseCandidate, ChangesTheSoilPairAndIsCheckedByNameAndRange) {
  const auto set = PassSetConfig::loadFile(kConfig + "pass_set_small.yaml");
  dem::SceneConfig scene = dem::loadSceneConfig(set.hp->scene_file);
  const double rolling = baseParameterValue(scene, "rolling_friction_soil_soil");
  applyBaseChanges(scene, {{"rolling_friction_soil_soil", 0.15}, {"static_friction_soil_soil", -0.04}});
  const int soil = scene.materials.index(scene.bed.particle_material);
  EXPECT_DOUBLE_EQ(scene.materials.pair(soil, soil).rolling_friction, rolling + 0.15);
  const auto below = messageOf([&] { applyBaseChanges(scene, {{"rolling_friction_soil_soil", -5.0}}); });
  EXPECT_NE(below.find("rolling_friction_soil_soil"), std::string::npos) << below;
  EXPECT_NE(below.find("outside [0, inf)"), std::string::npos) << below;
  const auto unknown = messageOf([&] { applyBaseChanges(scene, {{"restitution_soil_soil", 0.1}}); });
  EXPECT_NE(unknown.find("restitution_soil_soil"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("cohesion_energy_density_soil_soil_j_per_m3"), std::string::npos) << unknown;  // the allowed ones
  const auto& write = writeTinyDiagnosis;
  const auto& load = loadChecked;
  // the catalog: a known name loads; an unknown one is refused at load, naming the key
  auto setup = load(write("diag_base.yaml", "{effect: base, parameter: rolling_friction_soil_soil, step: 0.05, lower: -0.1, upper: 0.6}"));
  ASSERT_EQ(setup.plan.candidates.size(), 1u);
  const auto ranges = admissibleRanges(setup, PassSetConfig::loadFile(setup.pass_set_file));
  ASSERT_EQ(ranges.size(), 1u);
  EXPECT_FALSE(ranges[0].narrowed()) << ranges[0].limit;
  const auto name = messageOf([&] { load(write("diag_base_name.yaml", "{effect: base, parameter: rolling_friction, step: 0.05, lower: -0.1, upper: 0.6}")); });
  EXPECT_NE(name.find("catalog[0].parameter"), std::string::npos) << name;
  EXPECT_NE(name.find("rolling_friction_soil_soil"), std::string::npos) << name;
  // the cohesion energy's range is narrowed where the base law's own cohesion would collapse a
  // soil-soil contact (k dA/d(delta) above K1/2: about 4e6 J/m^3 in all; the tiny sweep blew
  // up at 4.4e6), as an effect's range is
  auto coh = load(write("diag_base_coh.yaml", "{effect: base, parameter: cohesion_energy_density_soil_soil_j_per_m3, step: 2e5, lower: -3e5, upper: 1e7}"));
  const auto coh_ranges = admissibleRanges(coh, PassSetConfig::loadFile(coh.pass_set_file));
  ASSERT_TRUE(coh_ranges[0].narrowed()) << coh_ranges[0].limit;
  EXPECT_GT(*coh_ranges[0].admissible_upper, 1.2e6);
  EXPECT_LT(*coh_ranges[0].admissible_upper, 4.0e6);
  EXPECT_NE(coh_ranges[0].limit.find("the base law's cohesion on sandy_soil-sandy_soil contacts"), std::string::npos)
      << coh_ranges[0].limit;
  // a lower change below the scene's value is refused before any run, with the least allowed
  auto low = load(write("diag_base_low.yaml", "{effect: base, parameter: rolling_friction_soil_soil, step: 0.05, lower: -3, upper: 0.6}"));
  const auto refused = messageOf([&] { admissibleRanges(low, PassSetConfig::loadFile(low.pass_set_file)); });
  EXPECT_NE(refused.find("lower change -3"), std::string::npos) << refused;
  EXPECT_NE(refused.find("least allowed"), std::string::npos) << refused;
}

// A base change acts in the replay on the scene's own bed, as an effect does: the same cached
// bed (its report unchanged), and a tiny sweep pass drawn harder through it with a higher
// soil-soil sliding friction (0.49 + 0.5: 883 -> 2778 N when written) and more easily with almost
// no rolling friction (0.39 - 0.35: 107 N).
TEST(BaseCandidate, ActsInTheReplayOnTheScenesOwnBed) {
  const std::string data = std::string(SOILBIN_SOURCE_DIR) + "/test/data/twin/tiny/";
  const auto sweep = TwinConfig::loadFile(data + "tiny_sweep.yaml");
  const auto pass = test::horizontalPass("hp_sweep", 1.45);
  TwinModel model;
  model.bed_seed = 1201;
  model.threads = 1;
  auto draught = [&](const std::map<std::string, double>& changes, core::TruthRun* run = nullptr) {
    model.base_changes = changes;
    const auto r = replayPass(sweep, pass, {}, 5.0, model);
    if (run) *run = r;
    double s = 0.0;
    for (double v : r.column("sweep_force_n")) s += v;
    return s / static_cast<double>(r.column("sweep_force_n").size());
  };
  core::TruthRun base_run, changed_run;
  const double base = draught({}, &base_run);
  EXPECT_GT(draught({{"static_friction_soil_soil", 0.5}}, &changed_run), 1.5 * base) << base << " N without a change";
  EXPECT_EQ(changed_run.metadata.at("bulk_density_kg_per_m3"), base_run.metadata.at("bulk_density_kg_per_m3"));
  EXPECT_EQ(changed_run.metadata.at("spheres"), base_run.metadata.at("spheres"));
  EXPECT_LT(draught({{"rolling_friction_soil_soil", -0.35}}), 0.5 * base) << base << " N without a change";
}

// The tool's footprint is cleared of soil clumps too (the paper's clumps of four spheres): a
// clump left inside the sweep's start box overlapped the blade by 6.5 mm and stopped the
// paper bench's clump sweep before its first row. The tiny sweep through a clump bed runs.
TEST(TwinReplay, AClumpBedIsClearedFromTheToolsFootprint) {
  const std::string data = std::string(SOILBIN_SOURCE_DIR) + "/test/data/twin/tiny/";
  std::ifstream in(data + "tiny_scene.yaml");
  std::string scene((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  scene.replace(scene.find("  seed:"), 0, "  particle_shape: paper_clump\n");
  scene.replace(scene.find("estimated_solid_fraction: 0.55"), 30, "estimated_solid_fraction: 0.40");
  scene.replace(scene.find("../../../../config/dem/"), 23, std::string(SOILBIN_SOURCE_DIR) + "/config/dem/");
  scene.replace(scene.find("paper_materials_spheres.yaml"), 28, "paper_materials_clumps.yaml");
  const std::string scene_file = writeTemp("_test_clump_scene.yaml", scene);
  std::ifstream sin(data + "tiny_sweep.yaml");
  std::string sweep((std::istreambuf_iterator<char>(sin)), std::istreambuf_iterator<char>());
  sweep.replace(sweep.find("scene_file: tiny_scene.yaml"), 27, "scene_file: " + scene_file);
  sweep.replace(sweep.find("../../../../config/tools/"), 25, std::string(SOILBIN_SOURCE_DIR) + "/config/tools/");
  const auto config = TwinConfig::loadFile(writeTemp("_test_clump_sweep.yaml", sweep));
  TwinModel model;
  model.threads = 1;
  // (a shorter pass than the spheres': at the end wall the tiny box squeezes the clumps past the overlap guard)
  const auto run = replayPass(config, test::horizontalPass("hp_sweep", 1.28), {}, 5.0, model);
  ASSERT_GT(run.column("sweep_force_n").size(), 5u);
  EXPECT_LT(run.metadata.at("bodies"), run.metadata.at("spheres")) << "a bed of clumps";
  double peak = 0.0;
  for (double f : run.column("sweep_force_n")) peak = std::max(peak, std::abs(f));
  EXPECT_GT(peak, 10.0) << "the sweep met the clumps";
}

TEST(VpScenario, PassesWithoutUsablePointsAreRefused) {
  const auto c = TwinConfig::loadFile(kConfig + "set_small_vp.yaml");
  const auto scene = dem::loadSceneConfig(c.scene_file);
  // a horizontal pass has no VP points
  EXPECT_NE(messageOf([&] { TwinReplay(c, test::horizontalPass("hp", 2.0), scene); }).find("used tool 'hp'"),
            std::string::npos);
  core::PassRecord no_points = test::verticalPass(1.25, 0.08);
  for (auto& s : no_points.cart) s.vp_point = -1;
  EXPECT_NE(messageOf([&] { TwinReplay(c, no_points, scene); }).find("no vertical-penetrometer points"), std::string::npos);
  const std::string outside = messageOf([&] { TwinReplay(c, test::verticalPass(2.25, 0.08), scene); });
  EXPECT_NE(outside.find("bin x 2.25 m"), std::string::npos) << outside;
  EXPECT_NE(outside.find("lies inside the DEM box"), std::string::npos) << outside;
  EXPECT_EQ(messageOf([&] { TwinReplay(c, test::verticalPass(1.25, 0.08), scene); }), "");
}

TEST(MergeRuns, HpRowsCarryTheSweepAndTheVpPoints) {
  core::TruthRun hp, sweep, vp;
  hp.setPassColumn("x_m", {0.0, 1.2, 1.3});
  hp.setPassColumn("hp_cone_force_n", {0.0, 50.0, 60.0});
  hp.metadata["spheres"] = 1500;
  sweep.setPassColumn("x_m", {0.0, 1.1, 1.4});
  sweep.setPassColumn("sweep_force_n", {0.0, 100.0, 400.0});
  vp.addVpPoint({1.25, 0.0, {0.01, 0.02}, {1.0, 2.0}});
  const auto m = mergeRuns(&hp, &sweep, &vp);
  ASSERT_EQ(m.x().size(), 3u);
  EXPECT_DOUBLE_EQ(m.column("hp_cone_force_n")[2], 60.0);
  EXPECT_NEAR(m.column("sweep_force_n")[1], 200.0, 1e-9);  // 1.2 m: a third of the way 1.1 -> 1.4
  EXPECT_NEAR(m.column("sweep_force_n")[2], 300.0, 1e-9);
  ASSERT_EQ(m.vpPoints().size(), 1u);
  EXPECT_DOUBLE_EQ(m.metadata.at("hp.spheres"), 1500);
  const auto only_vp = mergeRuns(nullptr, nullptr, &vp);
  EXPECT_TRUE(only_vp.x().empty());
  EXPECT_EQ(only_vp.vpPoints().size(), 1u);
}

}  // namespace
}  // namespace soilbin_twin::twin
