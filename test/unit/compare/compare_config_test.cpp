// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <string>

#include "soilbin_twin/compare/compare_config.h"

using soilbin_twin::compare::CompareConfig;
using soilbin_twin::core::ConfigError;

namespace {

std::string fixture(const std::string& name) {
  return std::string(SOILBIN_SOURCE_DIR) + "/test/data/compare/" + name;
}

std::string loadError(const std::string& path) {
  try {
    CompareConfig::loadFile(path);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(CompareConfig, DefaultsAreValid) { EXPECT_TRUE(CompareConfig{}.validate().empty()); }

TEST(CompareConfig, ShippedFileLoadsAndEqualsDefaults) {
  const auto c = CompareConfig::loadFile(std::string(SOILBIN_SOURCE_DIR) + "/config/compare.yaml");
  const CompareConfig d;
  EXPECT_DOUBLE_EQ(c.hp_cone_area_m2, d.hp_cone_area_m2);
  EXPECT_DOUBLE_EQ(c.vp_cone_area_m2, d.vp_cone_area_m2);
  EXPECT_EQ(c.table4_average, d.table4_average);
  EXPECT_DOUBLE_EQ(c.pass.ramp_end_m, d.pass.ramp_end_m);
  EXPECT_DOUBLE_EQ(c.pass.end_wall_start_m, d.pass.end_wall_start_m);
  EXPECT_EQ(c.vertical.band_edges_m, d.vertical.band_edges_m);
  EXPECT_DOUBLE_EQ(c.attribution.degenerate_cosine, d.attribution.degenerate_cosine);
  EXPECT_EQ(c.noise.min_replicates, d.noise.min_replicates);
  EXPECT_DOUBLE_EQ(c.noise.covariance_shrinkage, d.noise.covariance_shrinkage);
  EXPECT_DOUBLE_EQ(c.noise.measurement_variance_ratio, d.noise.measurement_variance_ratio);
}

TEST(CompareConfig, FullFixtureSetsEveryKey) {
  const auto c = CompareConfig::loadFile(fixture("compare_full.yaml"));
  EXPECT_DOUBLE_EQ(c.hp_cone_area_m2, 3.0e-4);
  EXPECT_DOUBLE_EQ(c.vp_cone_area_m2, 2.0e-4);
  EXPECT_EQ(c.table4_average, "paper_rows");
  EXPECT_DOUBLE_EQ(c.pass.start_m, 0.1);
  EXPECT_DOUBLE_EQ(c.pass.ramp_end_m, 0.6);
  EXPECT_DOUBLE_EQ(c.pass.end_wall_start_m, 2.2);
  EXPECT_DOUBLE_EQ(c.pass.end_m, 2.9);
  EXPECT_DOUBLE_EQ(c.pass.bin_width_m, 0.4);
  EXPECT_EQ(c.pass.binCount(), 7);  // 2.8 m / 0.4 m
  EXPECT_DOUBLE_EQ(c.pass.grid_step_m, 0.01);
  EXPECT_DOUBLE_EQ(c.vertical.depth_min_m, 0.05);
  EXPECT_DOUBLE_EQ(c.vertical.depth_max_m, 0.35);
  EXPECT_DOUBLE_EQ(c.vertical.grid_step_m, 0.01);
  EXPECT_EQ(c.vertical.band_edges_m.size(), 4u);
  EXPECT_DOUBLE_EQ(c.trajectory.motion_threshold_m, 0.01);
  EXPECT_DOUBLE_EQ(c.trajectory.grid_step_m, 0.01);
  EXPECT_EQ(c.noise.min_replicates, 4);
  EXPECT_DOUBLE_EQ(c.noise.min_sigma, 0.01);
  EXPECT_DOUBLE_EQ(c.noise.measurement_variance_ratio, 0.5);
  EXPECT_DOUBLE_EQ(c.noise.covariance_shrinkage, 0.1);
  EXPECT_DOUBLE_EQ(c.attribution.significance_sigma, 2.5);
  EXPECT_DOUBLE_EQ(c.attribution.degenerate_cosine, 0.95);
  EXPECT_DOUBLE_EQ(c.attribution.min_fingerprint_chi2, 2.0);
}

TEST(CompareConfig, MinimalFixtureGivesDefaults) {
  const auto c = CompareConfig::loadFile(fixture("compare_minimal.yaml"));
  EXPECT_DOUBLE_EQ(c.pass.end_m, CompareConfig{}.pass.end_m);
  EXPECT_EQ(c.pass.binCount(), 6);
}

TEST(CompareConfig, InvalidValueNamesFileKeyValueAndRange) {
  const std::string msg = loadError(fixture("compare_invalid.yaml"));
  ASSERT_FALSE(msg.empty());
  EXPECT_NE(msg.find("compare_invalid.yaml"), std::string::npos) << msg;
  EXPECT_NE(msg.find("compare.attribution.degenerate_cosine"), std::string::npos) << msg;
  EXPECT_NE(msg.find("1.5"), std::string::npos) << msg;
  EXPECT_NE(msg.find("[0.5, 1)"), std::string::npos) << msg;
}

TEST(CompareConfig, UnknownKeyIsRefused) {
  const std::string msg = loadError(fixture("compare_unknown_key.yaml"));
  EXPECT_NE(msg.find("steady_start_m"), std::string::npos) << msg;
}

TEST(CompareConfig, InconsistentWindowsAndBandsReportEveryProblem) {
  const std::string msg = loadError(fixture("compare_inconsistent.yaml"));
  EXPECT_NE(msg.find("ramp_end_m < end_wall_start_m"), std::string::npos) << msg;
  EXPECT_NE(msg.find("strictly increasing"), std::string::npos) << msg;
}

TEST(CompareConfig, BadChoiceIsRefused) {
  auto root = soilbin_twin::core::ConfigNode::loadString("compare: {table4_average: median}\n", "inline.yaml");
  EXPECT_THROW(CompareConfig::load(root.child("compare")), ConfigError);
}

TEST(CompareConfig, ValidateReportsEveryProblem) {
  CompareConfig c;
  c.hp_cone_area_m2 = 0.0;
  c.noise.min_replicates = 1;
  c.attribution.significance_sigma = -1.0;
  EXPECT_EQ(c.validate().size(), 3u);
}
