// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <string>

#include "soilbin_twin/fusion/fusion_config.h"
#include "soilbin_twin/fusion/trajectory_fusion.h"

namespace soilbin_twin::fusion {
namespace {

std::string fixture(const std::string& name) {
  return std::string(SOILBIN_SOURCE_DIR) + "/test/data/fusion/" + name;
}

std::string loadError(const std::string& path) {
  try {
    FusionConfig::loadFile(path);
  } catch (const core::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(FusionConfig, DefaultsAreValid) { EXPECT_TRUE(FusionConfig{}.validate().empty()); }

TEST(FusionConfig, ShippedFileLoadsAndEqualsDefaults) {
  const auto c = FusionConfig::loadFile(std::string(SOILBIN_SOURCE_DIR) + "/config/fusion.yaml");
  const FusionConfig d;
  EXPECT_DOUBLE_EQ(c.rest.window_s, d.rest.window_s);
  EXPECT_NEAR(c.rest.gyro_threshold_radps, d.rest.gyro_threshold_radps, 1e-9);
  EXPECT_NEAR(c.input.gyro_range_radps, d.input.gyro_range_radps, 1e-8);
  EXPECT_DOUBLE_EQ(c.smoother.zupt_velocity_std_mps, d.smoother.zupt_velocity_std_mps);
  EXPECT_EQ(c.attitude.gyro_bias, d.attitude.gyro_bias);
  EXPECT_EQ(c.attitude.tilt_correction, d.attitude.tilt_correction);
  EXPECT_TRUE(c.frame.initial_position_m.isApprox(d.frame.initial_position_m));
  EXPECT_DOUBLE_EQ(c.attitude.min_level_rest_s, d.attitude.min_level_rest_s);
  EXPECT_EQ(c.attitude.tilt_fit_order, d.attitude.tilt_fit_order);
  EXPECT_NEAR(c.attitude.long_rest_tilt_std_rad, d.attitude.long_rest_tilt_std_rad, 1e-12);
  EXPECT_NEAR(c.attitude.short_rest_tilt_std_rad, d.attitude.short_rest_tilt_std_rad, 1e-12);
  EXPECT_DOUBLE_EQ(c.rest.accel_deviation_threshold_mps2, d.rest.accel_deviation_threshold_mps2);
  EXPECT_DOUBLE_EQ(c.rest.gyro_deviation_threshold_radps, d.rest.gyro_deviation_threshold_radps);
  EXPECT_NEAR(c.rest.max_rest_tilt_rad, d.rest.max_rest_tilt_rad, 1e-10);
  EXPECT_DOUBLE_EQ(c.rest.long_rest_s, d.rest.long_rest_s);
  EXPECT_DOUBLE_EQ(c.max_motion_s, d.max_motion_s);
  EXPECT_FALSE(c.attitude.use_magnetometer);
}

TEST(FusionConfig, FullFixtureSetsEveryKey) {
  const auto c = FusionConfig::loadFile(fixture("fusion_full.yaml"));
  EXPECT_DOUBLE_EQ(c.nominal_gravity_mps2, 9.81);
  EXPECT_DOUBLE_EQ(c.max_motion_s, 8.0);
  EXPECT_DOUBLE_EQ(c.input.accel_range_mps2, 39.24);
  EXPECT_DOUBLE_EQ(c.input.gyro_range_radps, 4.36);
  EXPECT_DOUBLE_EQ(c.input.saturation_fraction, 0.95);
  EXPECT_DOUBLE_EQ(c.input.max_gap_s, 0.04);
  EXPECT_DOUBLE_EQ(c.input.reorder_window_s, 0.25);
  EXPECT_DOUBLE_EQ(c.input.max_plausible_accel_mps2, 500.0);
  EXPECT_DOUBLE_EQ(c.input.max_plausible_gyro_radps, 50.0);
  EXPECT_DOUBLE_EQ(c.rest.window_s, 0.2);
  EXPECT_DOUBLE_EQ(c.rest.gyro_threshold_radps, 0.04);
  EXPECT_DOUBLE_EQ(c.rest.accel_std_threshold_mps2, 0.1);
  EXPECT_DOUBLE_EQ(c.rest.accel_magnitude_tolerance_mps2, 0.4);
  EXPECT_DOUBLE_EQ(c.rest.min_rest_s, 0.2);
  EXPECT_DOUBLE_EQ(c.rest.margin_s, 0.04);
  EXPECT_DOUBLE_EQ(c.rest.min_initial_rest_s, 1.0);
  EXPECT_DOUBLE_EQ(c.rest.max_entry_speed_mps, 0.3);
  EXPECT_DOUBLE_EQ(c.rest.long_rest_s, 3.0);
  EXPECT_DOUBLE_EQ(c.rest.max_rest_tilt_rad, 0.05);
  EXPECT_DOUBLE_EQ(c.rest.accel_deviation_threshold_mps2, 0.08);
  EXPECT_DOUBLE_EQ(c.rest.gyro_deviation_threshold_radps, 0.02);
  EXPECT_DOUBLE_EQ(c.rest.calibration_gyro_threshold_radps, 0.03);
  EXPECT_EQ(c.attitude.gyro_bias, GyroBiasModel::kInitialRest);
  EXPECT_EQ(c.attitude.tilt_correction, TiltCorrection::kNone);
  EXPECT_DOUBLE_EQ(c.attitude.min_bias_rest_s, 0.8);
  EXPECT_DOUBLE_EQ(c.attitude.min_level_rest_s, 0.6);
  EXPECT_DOUBLE_EQ(c.attitude.level_time_constant_s, 2.0);
  EXPECT_TRUE(c.attitude.use_magnetometer);
  EXPECT_DOUBLE_EQ(c.smoother.accel_error_density_mps2_per_sqrt_hz, 0.03);
  EXPECT_DOUBLE_EQ(c.smoother.zupt_velocity_std_mps, 2.0e-4);
  EXPECT_DOUBLE_EQ(c.smoother.end_position_std_m, 1.0e-5);
  EXPECT_TRUE(c.frame.initial_position_m.isApprox(Eigen::Vector3d(0.5, 0.1, -0.25)));
  EXPECT_DOUBLE_EQ(c.frame.initial_yaw_rad, 0.1);
}

TEST(FusionConfig, MinimalFixtureGivesDefaults) {
  const auto c = FusionConfig::loadFile(fixture("fusion_minimal.yaml"));
  EXPECT_DOUBLE_EQ(c.rest.min_initial_rest_s, FusionConfig{}.rest.min_initial_rest_s);
  EXPECT_DOUBLE_EQ(c.max_motion_s, FusionConfig{}.max_motion_s);
}

TEST(FusionConfig, InvalidValueNamesFileKeyValueAndRange) {
  const std::string msg = loadError(fixture("fusion_invalid.yaml"));
  ASSERT_FALSE(msg.empty());
  EXPECT_NE(msg.find("fusion_invalid.yaml"), std::string::npos) << msg;
  EXPECT_NE(msg.find("fusion.rest_detector.window_s"), std::string::npos) << msg;
  EXPECT_NE(msg.find("-0.1"), std::string::npos) << msg;
  EXPECT_NE(msg.find("(0, inf)"), std::string::npos) << msg;
}

TEST(FusionConfig, UnknownKeyIsRefused) {
  const std::string msg = loadError(fixture("fusion_unknown_key.yaml"));
  EXPECT_NE(msg.find("window_sec"), std::string::npos) << msg;
}

TEST(FusionConfig, InconsistentMarginsAreRefused) {
  const std::string msg = loadError(fixture("fusion_inconsistent.yaml"));
  EXPECT_NE(msg.find("margin_s"), std::string::npos) << msg;
}

TEST(FusionConfig, BadChoiceIsRefused) {
  auto root = core::ConfigNode::loadString("fusion:\n  attitude:\n    gyro_bias: magic\n", "inline");
  EXPECT_THROW(FusionConfig::load(root.child("fusion")), core::ConfigError);
}

TEST(FusionConfig, TiltFitKeysLoadAndAreChecked) {
  auto root = core::ConfigNode::loadString(
      "fusion:\n  attitude:\n    tilt_correction: fit\n    tilt_fit_order: 3\n"
      "    long_rest_tilt_std_rad: 0.001\n    short_rest_tilt_std_rad: 0.02\n",
      "inline");
  const auto c = FusionConfig::load(root.child("fusion"));
  EXPECT_EQ(c.attitude.tilt_correction, TiltCorrection::kFit);
  EXPECT_EQ(c.attitude.tilt_fit_order, 3);
  EXPECT_DOUBLE_EQ(c.attitude.long_rest_tilt_std_rad, 0.001);
  EXPECT_DOUBLE_EQ(c.attitude.short_rest_tilt_std_rad, 0.02);
  auto bad = core::ConfigNode::loadString("fusion:\n  attitude:\n    tilt_fit_order: 7\n", "inline");
  EXPECT_THROW(FusionConfig::load(bad.child("fusion")), core::ConfigError);
  FusionConfig d;
  d.attitude.tilt_fit_order = 0;
  d.attitude.short_rest_tilt_std_rad = 0.0;
  const auto problems = d.validate();
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_NE(problems[0].find("attitude.tilt_fit_order = 0 is not in"), std::string::npos) << problems[0];
  EXPECT_NE(problems[1].find("attitude.short_rest_tilt_std_rad = 0 is not in"), std::string::npos)
      << problems[1];
}

TEST(FusionConfig, ValidateReportsEveryProblem) {
  FusionConfig c;
  c.rest.window_s = 0.0;
  c.smoother.zupt_velocity_std_mps = -1.0;
  c.frame.initial_position_m.x() = std::nan("");
  const auto problems = c.validate();
  ASSERT_EQ(problems.size(), 3u);
  EXPECT_NE(problems[0].find("rest_detector.window_s"), std::string::npos);
  EXPECT_NE(problems[1].find("smoother.zupt_velocity_std_mps"), std::string::npos);
  EXPECT_NE(problems[2].find("frame.initial_position_m"), std::string::npos);
  EXPECT_THROW(TrajectoryFusion{c}, core::ConfigError);
}

}  // namespace
}  // namespace soilbin_twin::fusion
