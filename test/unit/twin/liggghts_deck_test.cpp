// SPDX-License-Identifier: MIT
// The LIGGGHTS deck of a DEM scene (src/soilbin_twin/twin/liggghts_deck.h): the deck of the
// test scene equals its golden files, each mapped keyword holds the value the mapping of
// docs/LIGGGHTS.md gives, settings with no counterpart are refused naming file, key and value,
// and (when liggghts and mpirun are installed) the deck runs at 2 ranks and its force reads back.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "soilbin_twin/dem/bed_builder.h"
#include "soilbin_twin/dem/scene_config.h"
#include "soilbin_twin/twin/liggghts_deck.h"
#include "soilbin_twin/twin/liggghts_run.h"
#include "soilbin_twin/twin/liggghts_scenario.h"
#include "twin_test_passes.h"

namespace soilbin_twin::twin {
namespace {
namespace fs = std::filesystem;

const char* kScene = "test/data/twin/liggghts/deck_scene.yaml";  // tests run in the source folder
const fs::path kGolden = fs::path(SOILBIN_SOURCE_DIR) / "test/data/twin/liggghts/golden";

/// A 10 mm x 20 mm x 60 mm tine, 30 mm deep, pulled 10 mm in +x at 0.5 m/s.
LiggghtsJob tinyJob() {
  LiggghtsJob j;
  j.scene = dem::loadSceneConfig(kScene);
  j.source = "liggghts_deck_test";
  j.tools.push_back({"tine", dem::TriangleMesh::box({0.0, -0.01, 0.0}, {0.01, 0.01, 0.06}), true, ""});
  j.tool_start_m = Eigen::Vector3d(0.03, 0.04, -0.03);
  j.motion = LiggghtsMotion::constant(Eigen::Vector3d(0.5, 0.0, 0.0));
  j.tool_time_s = 0.02;
  j.force_period_s = 0.001;
  j.dump_period_s = 0.01;
  return j;
}

fs::path freshDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("soilbin_liggghts_test_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  return d;
}

/// Removes a freshDir() folder and its per-process parent once that is empty.
void removeDir(const fs::path& d) {
  std::error_code ec;
  fs::remove_all(d, ec);
  fs::remove(d.parent_path(), ec);  // fails, harmlessly, while another folder is left in it
}

std::string readFile(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The property/global values of the deck: keyword -> numbers (a type-pair table row-major,
/// without its size).
std::map<std::string, std::vector<double>> properties(const std::string& deck) {
  std::map<std::string, std::vector<double>> out;
  std::istringstream in(deck);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream s(line.substr(0, line.find('#')));
    std::string fix, id, group, style, key, kind;
    if (!(s >> fix >> id >> group >> style >> key >> kind) || fix != "fix" || style != "property/global") continue;
    if (kind == "peratomtypepair") { int n; s >> n; }
    double v;
    while (s >> v) out[key].push_back(v);
  }
  return out;
}

/// The deck's lines that start with `prefix`.
std::vector<std::string> lines(const std::string& deck, const std::string& prefix) {
  std::vector<std::string> out;
  std::istringstream in(deck);
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(prefix, 0) == 0) out.push_back(line);
  return out;
}

TEST(LiggghtsDeck, TinySceneEqualsGoldenFiles) {
  const LiggghtsDeck deck = makeLiggghtsDeck(tinyJob());
  ASSERT_EQ(deck.files.count("in.scene"), 1u);
  ASSERT_EQ(deck.files.count("tine.stl"), 1u);
  ASSERT_EQ(deck.files.count("mapping.txt"), 1u);
  if (std::getenv("SOILBIN_REGENERATE_GOLDEN")) writeLiggghtsDeck(deck, kGolden.string());
  for (const auto& [name, text] : deck.files) {
    ASSERT_TRUE(fs::is_regular_file(kGolden / name)) << kGolden / name << " missing; run with SOILBIN_REGENERATE_GOLDEN=1 to create it";
    EXPECT_EQ(text, readFile(kGolden / name)) << name << " differs from its golden file; if intended, run with SOILBIN_REGENERATE_GOLDEN=1";
  }
  int golden_files = 0;
  for (const auto& e : fs::directory_iterator(kGolden)) golden_files += deck.files.count(e.path().filename().string()) ? 1 : 100;
  EXPECT_EQ(golden_files, static_cast<int>(deck.files.size())) << "a golden file the deck no longer writes";
}

TEST(LiggghtsDeck, MappedKeywordsHoldTheSceneValues) {
  const LiggghtsJob job = tinyJob();
  const LiggghtsDeck deck = makeLiggghtsDeck(job);
  const std::string& in = deck.files.at("in.scene");
  ASSERT_EQ(deck.atom_types, (std::vector<std::string>{"sandy_soil", "wall_and_tools"}));
  const auto p = properties(in);
  // per atom type: 1 soil, 2 walls and tool; per type pair row-major [11 12 21 22]
  // Young's modulus: the soil's; the walls' derived (below: k1 at a wall = our K1 there)
  ASSERT_EQ(p.at("youngsModulus").size(), 2u);
  EXPECT_EQ(p.at("youngsModulus")[0], 2.1e9);
  EXPECT_NEAR(p.at("youngsModulus")[1], deck.youngs_modulus_pa[1], 1e-9 * deck.youngs_modulus_pa[1]);
  EXPECT_EQ(p.at("poissonsRatio"), (std::vector<double>{0.4, 0.25}));
  EXPECT_EQ(p.at("coefficientFriction"), (std::vector<double>{0.49, 0.7, 0.7, 0.0}));
  EXPECT_EQ(p.at("coefficientRestitution"), (std::vector<double>{0.6, 0.6, 0.6, 1.0}));  // 1: geometry-geometry
  // constant-torque rolling -> cdt, mu_r x R_i/R*: 2 between equal spheres, 1 at walls
  EXPECT_EQ(p.at("coefficientRollingFriction"), (std::vector<double>{0.78, 0.6, 0.6, 0.0}));
  // EDEM-original cohesion area 4 pi R* delta (2 pi R delta at walls) -> sjkr's lens 2 pi R* delta
  EXPECT_EQ(p.at("cohesionEnergyDensity"), (std::vector<double>{8.0e5, 4.0e5, 4.0e5, 0.0}));
  ASSERT_EQ(p.at("coefficientMaxElasticStiffness").size(), 4u);
  EXPECT_NEAR(p.at("coefficientMaxElasticStiffness")[0], 1.0 / 0.36, 1e-9);  // k2/k1 = 1/e^2
  EXPECT_EQ(p.at("coefficientAdhesionStiffness"), (std::vector<double>(4, 0.0)));
  // characteristicVelocity: hooke's k1 between two spheres of the mean radius = our K1 = 5 R* Y
  ASSERT_EQ(p.at("characteristicVelocity").size(), 1u);
  const double r = 0.5 * (0.006965 + 0.00735), m = 2900.0 * 4.0 / 3.0 * M_PI * r * r * r;
  const double y_star = 2.1e9 / (2.0 * (1.0 - 0.16));
  EXPECT_NEAR(liggghtsHookeStiffness(0.5 * r, y_star, 0.5 * m, p.at("characteristicVelocity")[0]), 5.0 * 0.5 * r * 1.0e7, 1.0);
  // ... and at a wall (R* = R, m* = m; the walls have no yield strength: the soil's Y counts)
  const double y_wall = 1.0 / ((1.0 - 0.16) / 2.1e9 + (1.0 - 0.0625) / p.at("youngsModulus")[1]);
  EXPECT_NEAR(liggghtsHookeStiffness(r, y_wall, m, p.at("characteristicVelocity")[0]), 5.0 * r * 1.0e7, 10.0);
  // the contact model, at particle pairs, walls and the tool alike
  const auto pair_style = lines(in, "pair_style");
  ASSERT_EQ(pair_style.size(), 1u);
  EXPECT_EQ(pair_style[0], "pair_style gran model hooke/hysteresis tangential history cohesion sjkr rolling_friction cdt");
  const auto walls = lines(in, "fix w");
  ASSERT_EQ(walls.size(), 5u);
  for (const auto& w : walls) EXPECT_NE(w.find("model hooke/hysteresis tangential history cohesion sjkr rolling_friction cdt primitive type 2"), std::string::npos) << w;
  EXPECT_NE(in.find("xplane 0.12\n"), std::string::npos);
  EXPECT_NE(in.find("yplane 0.08\n"), std::string::npos);
  EXPECT_NE(in.find("hard_particles yes"), std::string::npos);  // E = 2.1e9 Pa > 1e9
  // bed: the count, the density, the radii inside the range, the steps
  EXPECT_EQ(deck.particle_count, 200);
  EXPECT_NE(in.find("particles_in_region 200\n"), std::string::npos);
  const auto templates = lines(in, "fix pts");
  ASSERT_EQ(templates.size(), 5u);
  for (const auto& t : templates) {
    EXPECT_NE(t.find("density constant 2900 "), std::string::npos) << t;
    const double radius = std::stod(t.substr(t.find("radius constant ") + 16));
    EXPECT_GT(radius, 0.006965);
    EXPECT_LT(radius, 0.00735);
  }
  EXPECT_DOUBLE_EQ(deck.time_step_s, dem::sceneTimeStep(job.scene));
  EXPECT_DOUBLE_EQ(deck.deposition_time_step_s, 2.0 * deck.time_step_s);
  EXPECT_EQ(lines(in, "timestep").size(), 2u);
  EXPECT_EQ(deck.tool_steps, std::llround(0.02 / deck.time_step_s));
  EXPECT_NE(in.find("if \"${vmax_now} < 0.05\" then \"jump SELF settled\""), std::string::npos);
  // tool: mesh file, constant-velocity motion, force of the measured mesh, the dump
  EXPECT_NE(in.find("fix tool_tine all mesh/surface/stress file tine.stl type 2 move 0.03 0.04 ${tool_z}"), std::string::npos);
  EXPECT_NE(in.find("fix tool_move_tine all move/mesh mesh tool_tine linear 0.5 0 0\n"), std::string::npos);
  EXPECT_NE(in.find("variable tool_z equal ${surface_m}+(-0.03)\n"), std::string::npos);
  EXPECT_NE(in.find("variable tool_fx equal f_tool_tine[1]\n"), std::string::npos);
  EXPECT_NE(in.find("file force_tool.txt\n"), std::string::npos);
  EXPECT_NE(in.find("dump particles all custom " + std::to_string(std::llround(0.01 / deck.time_step_s)) + " dump_particles.txt id type x y z radius"),
            std::string::npos);
  // the STL written into the job folder reads back as the tool's mesh
  const fs::path dir = freshDir("stl");
  writeLiggghtsDeck(deck, dir.string());
  const auto stl = dem::TriangleMesh::readStl((dir / "tine.stl").string());
  EXPECT_EQ(stl.triangleCount(), job.tools[0].mesh.triangleCount());
  EXPECT_EQ(stl.vertexCount(), job.tools[0].mesh.vertexCount());
  removeDir(dir);
}

TEST(LiggghtsDeck, ModelChoicesMapToTheirKeywords) {
  LiggghtsJob job = tinyJob();
  job.scene.simulation.model.rolling_model = dem::RollingModel::kEpsd;
  job.scene.simulation.model.cohesion_area = dem::CohesionArea::kLens;
  auto in = makeLiggghtsDeck(job).files.at("in.scene");
  EXPECT_EQ(lines(in, "pair_style")[0], "pair_style gran model hooke/hysteresis tangential history cohesion sjkr rolling_friction epsd2");
  EXPECT_EQ(properties(in).at("coefficientRollingFriction"), (std::vector<double>{0.39, 0.6, 0.6, 0.0}));  // epsd2: same mu_r
  EXPECT_EQ(properties(in).at("cohesionEnergyDensity"), (std::vector<double>{4.0e5, 4.0e5, 4.0e5, 0.0}));  // lens: same k
  job.scene.simulation.model.cohesion_area = dem::CohesionArea::kEdemV2;
  job.scene.simulation.model.rolling_model = dem::RollingModel::kNone;
  in = makeLiggghtsDeck(job).files.at("in.scene");
  EXPECT_EQ(lines(in, "pair_style")[0], "pair_style gran model hooke/hysteresis tangential history cohesion sjkr");
  EXPECT_EQ(properties(in).count("coefficientRollingFriction"), 0u);
  EXPECT_EQ(properties(in).at("cohesionEnergyDensity"), (std::vector<double>{2.0e5, 2.0e5, 2.0e5, 0.0}));  // pi R* delta: half
}

TEST(LiggghtsDeck, MotionTableBecomesLinearVariable) {
  LiggghtsJob job = tinyJob();
  // cart positions: 0.5 m/s for 10 ms, then standing 5 ms, then 0.25 m/s
  job.motion = LiggghtsMotion::fromPositions({2.0, 2.01, 2.015, 2.035}, {Eigen::Vector3d(1.0, 0, 0), Eigen::Vector3d(1.005, 0, 0),
                                                                           Eigen::Vector3d(1.005, 0, 0), Eigen::Vector3d(1.01, 0, 0)});
  ASSERT_EQ(job.motion.time_s.size(), 3u);
  EXPECT_EQ(job.motion.time_s[0], 0.0);
  EXPECT_NEAR(job.motion.time_s[1], 0.01, 1e-12);
  EXPECT_NEAR(job.motion.time_s[2], 0.015, 1e-12);
  EXPECT_NEAR(job.motion.displacement(0.035).x(), 0.01, 1e-12);
  EXPECT_NEAR(job.motion.displacement(0.0125).x(), 0.005, 1e-12);
  const auto in = makeLiggghtsDeck(job).files.at("in.scene");
  EXPECT_NE(in.find("variable tool_vx equal 0.5+(v_tool_t>=0.01)*(-0.5)+(v_tool_t>=0.015)*(0.25)\n"), std::string::npos) << in;
  EXPECT_NE(in.find("variable tool_vy equal 0\n"), std::string::npos);
  EXPECT_NE(in.find("move/mesh mesh tool_tine linear/variable v_tool_vx v_tool_vy v_tool_vz\n"), std::string::npos);
  EXPECT_THROW(LiggghtsMotion::fromPositions({0.0, 0.0}, {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()}), std::invalid_argument);
}

/// The message of the LiggghtsRefusal that `job` raises ("" if none).
std::string refusal(const LiggghtsJob& job) {
  try {
    makeLiggghtsDeck(job);
  } catch (const LiggghtsRefusal& e) {
    return e.what();
  }
  return "";
}

TEST(LiggghtsDeck, SettingsWithoutCounterpartAreRefusedByFileKeyAndValue) {
  LiggghtsJob job = tinyJob();
  dem::EffectSpec effect;
  effect.type = "soil_tool_adhesion";
  job.scene.effects.push_back(effect);
  EXPECT_EQ(refusal(job), std::string(kScene) + ": key 'dem.effects[0].type' = 'soil_tool_adhesion' is refused by the LIGGGHTS deck: "
                                                "contact effects of our catalog have no LIGGGHTS-PUBLIC 3.8 contact model "
                                                "(issue #16: catalog effects mapping)");
  job = tinyJob();
  job.scene.bed.particle_shape = "paper_clump";
  EXPECT_NE(refusal(job).find(std::string(kScene) + ": key 'bed.particle_shape' = 'paper_clump' is refused"), std::string::npos);
  // the tiny twin scene has the buried sensor: refused when the scenario places it
  job = tinyJob();
  job.scene = dem::loadSceneConfig("test/data/twin/tiny/tiny_scene.yaml");
  job.place_sensor = true;
  job.source = "test/data/twin/tiny/tiny_hp.yaml";
  EXPECT_NE(refusal(job).find("test/data/twin/tiny/tiny_hp.yaml: key 'twin.place_sensor' = 'true' is refused by the LIGGGHTS deck"),
            std::string::npos);
  job.place_sensor = false;
  EXPECT_EQ(refusal(job), "");
  job = tinyJob();
  job.scene.bed.wall_material = job.scene.bed.particle_material;
  EXPECT_NE(refusal(job).find("key 'bed.wall_material' = 'sandy_soil' is refused"), std::string::npos);
}

TEST(LiggghtsDeck, JobErrorsNameWhatIsWrong) {
  auto message = [](const LiggghtsJob& job) {
    try {
      makeLiggghtsDeck(job);
    } catch (const core::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  LiggghtsJob job = tinyJob();
  job.tools[0].measured = false;
  EXPECT_NE(message(job).find("no tool mesh is measured"), std::string::npos);
  job = tinyJob();
  job.tools[0].name = "my tine";
  EXPECT_NE(message(job).find("tool name 'my tine' must be letters, digits and '_'"), std::string::npos);
  job = tinyJob();
  job.tools[0].material = "steel";
  EXPECT_NE(message(job).find("tool 'tine' names unknown material 'steel'"), std::string::npos);
  job.tools[0].material = "sandy_soil";
  EXPECT_NE(message(job).find("tool 'tine' is of the particle material 'sandy_soil'"), std::string::npos);
  job = tinyJob();
  job.motion.time_s = {0.0, 0.0};
  job.motion.velocity_mps.resize(2, Eigen::Vector3d::Zero());
  EXPECT_NE(message(job).find("tool motion: segment start times must increase"), std::string::npos);
}

TEST(LiggghtsDeck, DomainReachesTheToolPathWallsStayAtTheBox) {
  LiggghtsJob job = tinyJob();
  job.tool_start_m.x() = 0.005;
  job.tools[0].mesh = dem::TriangleMesh::box({-0.05, -0.01, 0.0}, {0.0, 0.01, 0.06});  // body behind the tip, as the HP's
  job.tool_time_s = 0.2;                                                                // 0.1 m of travel
  const auto in = makeLiggghtsDeck(job).files.at("in.scene");
  // x: 0.005 - 0.05 - r_max .. 0.005 + 0.1 + r_max (inside the box's 0.12); y: the box
  EXPECT_NE(in.find("region        domain block -0.05235 0.12 0 0.08 0.0 "), std::string::npos) << in.substr(0, 1200);
  EXPECT_NE(in.find("xplane 0.0\n"), std::string::npos);
  EXPECT_NE(in.find("xplane 0.12\n"), std::string::npos);
}

TEST(LiggghtsDeck, TwinScenarioAndMeasuredPassBecomeAJob) {
  const TwinConfig config = TwinConfig::loadFile("test/data/twin/liggghts/deck_hp.yaml");
  const core::PassRecord pass = test::horizontalPass("hp", 0.3);  // 0.5 m/s from bin x 0 to 0.3
  const LiggghtsJob job = liggghtsJobForPass(config, pass);
  ASSERT_EQ(job.tools.size(), 2u);
  EXPECT_EQ(job.tools[0].name, "hp_cone_0");
  EXPECT_TRUE(job.tools[0].measured);
  EXPECT_EQ(job.tools[1].name, "hp_body_1");
  EXPECT_FALSE(job.tools[1].measured);
  EXPECT_TRUE(job.tool_start_m.isApprox(Eigen::Vector3d(0.02, 0.04, -0.03)));
  // the box spans bin x 0.1 .. 0.22: the tip enters at 0.12 and stops 0.03 before the far wall
  EXPECT_NEAR(job.tool_time_s, 0.14, 0.011);
  ASSERT_EQ(job.motion.velocity_mps.size(), 1u);  // a constant cart speed is one segment
  EXPECT_NEAR(job.motion.velocity_mps[0].x(), 0.5, 1e-9);
  EXPECT_DOUBLE_EQ(job.force_period_s, 0.01);
  const auto deck = makeLiggghtsDeck(job);
  const auto& in = deck.files.at("in.scene");
  EXPECT_EQ(deck.files.count("hp_cone_0.stl") + deck.files.count("hp_body_1.stl"), 2u);
  EXPECT_NE(in.find("variable tool_fx equal f_tool_hp_cone_0[1]\n"), std::string::npos);  // the cone only
  EXPECT_NE(in.find("fix tool_move_hp_body_1 all move/mesh mesh tool_hp_body_1 linear 0.5 0 0\n"), std::string::npos);
  EXPECT_NE(in.find("mesh n_meshes 2 meshes tool_hp_cone_0 tool_hp_body_1\n"), std::string::npos);
  // the scenarios that place the sensor, and the VP, are refused by file and key
  const TwinConfig tiny = TwinConfig::loadFile("test/data/twin/tiny/tiny_hp.yaml");
  try {
    liggghtsJobForPass(tiny, test::horizontalPass("hp", 1.4));
    makeLiggghtsDeck(liggghtsJobForPass(tiny, test::horizontalPass("hp", 1.4)));
    ADD_FAILURE() << "the sensor passed";
  } catch (const LiggghtsRefusal& e) {
    EXPECT_EQ(e.file, "test/data/twin/tiny/tiny_hp.yaml");
    EXPECT_EQ(e.key, "twin.place_sensor");
  }
  try {
    liggghtsJobForPass(TwinConfig::loadFile("test/data/twin/tiny/tiny_vp.yaml"), test::verticalPass(1.25, 0.05));
    ADD_FAILURE() << "the VP passed";
  } catch (const LiggghtsRefusal& e) {
    EXPECT_EQ(e.key, "twin.tool");
    EXPECT_EQ(e.value, "vp");
  }
}

TEST(LiggghtsDeck, ForceRowsBecomeARunRecordInTheBinFrame) {
  const TwinConfig config = TwinConfig::loadFile("test/data/twin/liggghts/deck_hp.yaml");
  const core::PassRecord pass = test::horizontalPass("hp", 0.3);
  const LiggghtsDeck deck = makeLiggghtsDeck(liggghtsJobForPass(config, pass));
  // the reference point starts at box x 0.02 (bin x 0.12, where the tip enters); Fx < 0 resists
  std::vector<LiggghtsForceRow> rows(3);
  rows[0].x_ref_m = 0.025, rows[0].force_n = Eigen::Vector3d(-2.0, 0.1, 0.2);
  rows[1].x_ref_m = 0.025;  // no travel: left out, x must increase
  rows[2].x_ref_m = 0.03, rows[2].force_n = Eigen::Vector3d(-5.0, 0.0, 0.0);
  const core::TruthRun run = liggghtsRunRecord(config, pass, deck, rows);
  EXPECT_EQ(run.source, "liggghts_twin");
  EXPECT_DOUBLE_EQ(run.tool_depth_m, 0.03);
  EXPECT_EQ(run.metadata.at("spheres"), 200.0);
  const auto& x = run.x();
  ASSERT_EQ(x.size(), 3u);  // the rest row at x = 0 and two rows
  EXPECT_EQ(x[0], 0.0);
  EXPECT_NEAR(x[1], 0.125, 1e-9);
  EXPECT_NEAR(x[2], 0.13, 1e-9);
  const auto f = run.column("hp_cone_force_n");
  EXPECT_EQ(f, (std::vector<double>{0.0, 2.0, 5.0}));
}

TEST(LiggghtsDeck, CharacteristicVelocityOfTheBenchmarkDecks) {
  // bench/dem/liggghts/in.materials: V = 0.0452 m/s gives k1 = 1.75e5 N/m between two 7 mm spheres
  const double r = 0.007, m = 2900.0 * 4.0 / 3.0 * M_PI * r * r * r, y = 2.1e9 / (2.0 * (1.0 - 0.16));
  EXPECT_NEAR(liggghtsCharacteristicVelocity(0.5 * r, y, 0.5 * m, 1.75e5), 0.0452, 2e-4);
  EXPECT_NEAR(liggghtsHookeStiffness(0.5 * r, y, 0.5 * m, liggghtsCharacteristicVelocity(0.5 * r, y, 0.5 * m, 1.75e5)), 1.75e5, 1e-6);
}

// ---- running LIGGGHTS (skipped where it is not installed) ------------------------------

bool haveLiggghts() { return !findOnPath("liggghts").empty() && !findOnPath("mpirun").empty(); }

TEST(LiggghtsRun, TinyDeckRunsAtTwoRanksAndItsForceReadsBack) {
  if (!haveLiggghts()) {
    GTEST_SKIP() << "liggghts or mpirun not on PATH (Debian packages liggghts, openmpi-bin: scripts/install_deps.sh)";
  }
  const LiggghtsDeck deck = makeLiggghtsDeck(tinyJob());
  const fs::path dir = freshDir("tiny");
  writeLiggghtsDeck(deck, dir.string());
  const LiggghtsRunResult run = runLiggghts(dir.string(), 2);
  std::printf("LIGGGHTS tiny deck at 2 ranks: %.1f s wall\n", run.wall_s);
  const auto rows = readLiggghtsForce((dir / LiggghtsDeck::kForceFile).string());
  ASSERT_EQ(static_cast<int64_t>(rows.size()), deck.tool_steps / deck.force_every_steps);
  double fx = 0.0;
  for (size_t i = 0; i < rows.size(); ++i) {
    if (i > 0) {
      EXPECT_GT(rows[i].t_s, rows[i - 1].t_s);
    }
    // the reference point moves with the tool at 0.5 m/s from x = 0.03
    EXPECT_NEAR(rows[i].x_ref_m, 0.03 + 0.5 * rows[i].t_s, 2e-4) << "row " << i;
    if (2 * i >= rows.size()) fx += rows[i].force_n.x() / (rows.size() - rows.size() / 2);
  }
  EXPECT_LT(fx, 0.0) << "the soil pushes back against the tine moving in +x";
  const std::string csv = liggghtsForceCsv(rows);
  EXPECT_EQ(csv.rfind("t_s,x_ref_m,fx_n,fy_n,fz_n\n", 0), 0u);
  EXPECT_TRUE(fs::is_regular_file(dir / LiggghtsDeck::kDumpFile));
  removeDir(dir);
}

TEST(LiggghtsRun, DeckErrorQuotesLiggghtsErrorLineAndTheJobFolder) {
  if (!haveLiggghts()) {
    GTEST_SKIP() << "liggghts or mpirun not on PATH (Debian packages liggghts, openmpi-bin: scripts/install_deps.sh)";
  }
  const fs::path dir = freshDir("broken");
  fs::create_directories(dir);
  std::ofstream(dir / LiggghtsDeck::kInput) << "units si\nbogus_command 1 2 3\n";
  try {
    runLiggghts(dir.string(), 1);
    ADD_FAILURE() << "a broken deck ran";
  } catch (const LiggghtsRunError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind(dir.string() + ": LIGGGHTS failed", 0), 0u) << m;
    EXPECT_NE(m.find("ERROR: Unknown command: bogus_command"), std::string::npos) << m;
  }
  // a deck that runs but leaves no force file
  std::ofstream(dir / LiggghtsDeck::kInput) << "units si\n";
  try {
    runLiggghts(dir.string(), 1);
    ADD_FAILURE() << "no force file passed";
  } catch (const LiggghtsRunError& e) {
    EXPECT_NE(std::string(e.what()).find(dir.string() + ": LIGGGHTS wrote no force_tool.txt"), std::string::npos) << e.what();
  }
  removeDir(dir);
}

TEST(LiggghtsRun, MissingBinaryAndMissingDeckAreNamed) {
  const fs::path dir = freshDir("missing");
  EXPECT_THROW(runLiggghts(dir.string(), 1), LiggghtsRunError);
  fs::create_directories(dir);
  std::ofstream(dir / LiggghtsDeck::kInput) << "units si\n";
  const std::string path = std::getenv("PATH") ? std::getenv("PATH") : "";
  ::setenv("PATH", "/nonexistent", 1);
  std::string m;
  try {
    runLiggghts(dir.string(), 2);
  } catch (const LiggghtsRunError& e) {
    m = e.what();
  }
  ::setenv("PATH", path.c_str(), 1);
  EXPECT_EQ(m, dir.string() + ": 'liggghts' is not on PATH (Debian package liggghts, scripts/install_deps.sh)");
  EXPECT_THROW(readLiggghtsForce((dir / "none.txt").string()), LiggghtsRunError);
  std::ofstream(dir / "bad.txt") << "# header\n100 0.1 0.2 x\n";
  try {
    readLiggghtsForce((dir / "bad.txt").string());
    ADD_FAILURE();
  } catch (const LiggghtsRunError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.txt:2: expected 6 numbers"), std::string::npos) << e.what();
  }
  removeDir(dir);
}

}  // namespace
}  // namespace soilbin_twin::twin
