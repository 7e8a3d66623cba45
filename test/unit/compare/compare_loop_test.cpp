// SPDX-License-Identifier: MIT
// The diagnosis setup file, the error table, and the pass-signals file of the report.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>

#include "soilbin_twin/compare/diagnosis_loop.h"
#include "soilbin_twin/core/yaml_config.h"

namespace soilbin_twin::compare {
namespace {
namespace fs = std::filesystem;
const std::string kSource = SOILBIN_SOURCE_DIR;

std::string writeSetup(const std::string& name, const std::string& body) {
  const fs::path p = fs::temp_directory_path() / name;
  std::ofstream(p) << "diagnosis:\n  compare_file: " << kSource << "/config/twin/compare_set_small.yaml\n"
                   << "  pass_set_file: " << kSource << "/config/twin/pass_set_small.yaml\n" << body;
  return p.string();
}

std::string messageOf(const std::string& path) {
  try {
    DiagnosisSetup::loadFile(path);
  } catch (const core::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(DiagnosisSetup, ShippedDemoConfigLoads) {
  const auto s = DiagnosisSetup::loadFile(kSource + "/config/diagnosis/demo.yaml");
  EXPECT_GE(s.catalog.size(), 5u);
  EXPECT_EQ(s.plan.candidates.size(), s.catalog.size());
  EXPECT_GE(static_cast<int>(s.plan.replicate_seeds.size()), s.compare.noise.min_replicates);
  EXPECT_TRUE(s.selection.validate().empty());
  EXPECT_GE(s.selection.top_k, 1);
  // the fixed parameters go with their effect only
  const auto e = s.withFixed({{"depth_compaction", {{"cohesion_gradient_j_per_m4", 1e6}}}, {"soil_tool_adhesion", {}}});
  EXPECT_DOUBLE_EQ(e[0].params.at("reference_height_m"), 0.11);
  EXPECT_TRUE(e[1].params.empty());
}

TEST(DiagnosisSetup, BadValuesNameTheKey) {
  const std::string ok_seeds = "  baseline_seed: 1\n  replicate_seeds: [2, 3, 4]\n";
  const std::string entry = "  catalog:\n    - {effect: capillary_cohesion, parameter: surface_tension_n_per_m, ";
  EXPECT_NE(messageOf(writeSetup("d1.yaml", ok_seeds + entry + "step: 0.0, lower: 0.0, upper: 10.0}\n")).find("step"),
            std::string::npos);
  EXPECT_NE(messageOf(writeSetup("d2.yaml", "  baseline_seed: 1\n  replicate_seeds: [2]\n" + entry +
                                                "step: 1.0, lower: 0.0, upper: 10.0}\n"))
                .find("replicate seeds"),
            std::string::npos);
  EXPECT_NE(messageOf(writeSetup("d3.yaml", "  baseline_seed: 1\n  replicate_seeds: [1, 2, 3]\n" + entry +
                                                "step: 1.0, lower: 0.0, upper: 10.0}\n"))
                .find("equals the baseline"),
            std::string::npos);
  EXPECT_NE(messageOf(writeSetup("d4.yaml", ok_seeds + entry + "step: 1.0, lower: 0.0, upper: 10.0, colour: red}\n"))
                .find("colour"),
            std::string::npos);
  EXPECT_NE(messageOf(writeSetup("d5.yaml", ok_seeds + entry + "step: 1.0, lower: 0.0, upper: 10.0}\n" +
                                                "  calibrator: {algorithm: GN_DIRECT}\n"))
                .find("GN_DIRECT"),
            std::string::npos);
  EXPECT_NE(messageOf(writeSetup("d6.yaml", ok_seeds + "  catalog: []\n")).find("no candidate effects"), std::string::npos);
  EXPECT_NE(messageOf(writeSetup("d7.yaml", ok_seeds + entry + "step: 1.0, lower: 0.0, upper: 10.0}\n" +
                                                "  selection: {criterion: hqc}\n"))
                .find("selection.criterion"),
            std::string::npos);
  for (int k = 1; k <= 7; ++k) fs::remove(fs::temp_directory_path() / ("d" + std::to_string(k) + ".yaml"));
}

TEST(ErrorTable, OneColumnPerVersionAndTheMeasuredValue) {
  ModelVersion v0, v1;
  v0.id = "v0";
  v0.description = "baseline";
  v0.metrics = {{"horizontal_cpr_rel_error", 1.0e6, 0.6e6, 40.0, "Pa", "steady"}, {"average_deviation", 0, 40.0, 40.0, "%", "whole"}};
  v1.id = "v1";
  v1.description = "+capillary_cohesion calibrated";
  v1.metrics = {{"horizontal_cpr_rel_error", 1.0e6, 0.95e6, 5.0, "Pa", "steady"}, {"average_deviation", 0, 5.0, 5.0, "%", "whole"}};
  const std::string t = errorTable({v0, v1});
  EXPECT_NE(t.find("horizontal_cpr_rel_error"), std::string::npos) << t;
  EXPECT_NE(t.find("1e+06 Pa"), std::string::npos) << t;
  EXPECT_NE(t.find("40.00"), std::string::npos) << t;
  EXPECT_NE(t.find("5.00"), std::string::npos) << t;
  EXPECT_NE(t.find("v1: +capillary_cohesion calibrated"), std::string::npos) << t;
  EXPECT_EQ(t.find("sweep_force_rel_error"), std::string::npos) << "rows without a metric are left out";
}

TEST(PassSignalsFile, HoldsEveryCurveForTheReport) {
  PassSignals s;
  s.hp_x_m = {1.2, 1.25};
  s.hp_cpr_pa = {1e5, 2e5};
  s.sweep_x_m = {1.2, 1.25};
  s.sweep_force_n = {100, 120};
  s.vp.push_back({1.25, 0.0, {0.01, 0.02}, {3e4, 5e4}});
  s.sensor_cart_x_m = {1.2, 1.3};
  s.sensor_position_m = {Eigen::Vector3d(1.26, 0, -0.05), Eigen::Vector3d(1.29, 0.001, -0.045)};
  const YAML::Node y = YAML::Load(s.toYaml("v0", "baseline"));
  EXPECT_EQ(y["format"].as<std::string>(), "soilbin_pass_signals");
  EXPECT_EQ(y["version"].as<int>(), 1);
  EXPECT_EQ(y["label"].as<std::string>(), "v0");
  EXPECT_DOUBLE_EQ(y["hp"]["cpr_pa"][1].as<double>(), 2e5);
  EXPECT_DOUBLE_EQ(y["sweep"]["force_n"][0].as<double>(), 100);
  EXPECT_DOUBLE_EQ(y["vp"][0]["depth_m"][1].as<double>(), 0.02);
  EXPECT_DOUBLE_EQ(y["trajectory"]["position_m"][1][1].as<double>(), 0.001);
  EXPECT_THROW(s.save("/nonexistent_dir/x.yaml", "v0", ""), std::runtime_error);
  // what the run directory's evaluation cache reads back: the same signals, to the bit
  s.trajectory_left_out = {"no final rest"};
  const PassSignals back = PassSignals::fromYaml(s.toYaml("v0", "baseline", 17), "test");
  EXPECT_EQ(back.hp_cpr_pa, s.hp_cpr_pa);
  EXPECT_EQ(back.sweep_force_n, s.sweep_force_n);
  EXPECT_EQ(back.vp[0].cpr_pa, s.vp[0].cpr_pa);
  EXPECT_EQ(back.sensor_position_m[1], s.sensor_position_m[1]);
  EXPECT_EQ(back.trajectory_left_out, s.trajectory_left_out);
  EXPECT_THROW(PassSignals::fromYaml("format: soilbin_truth_run\n", "other.yaml"), std::runtime_error);
}

}  // namespace
}  // namespace soilbin_twin::compare
