// SPDX-License-Identifier: MIT
#include "soilbin_twin/fusion/fusion_config.h"

#include <cmath>
#include <sstream>

namespace soilbin_twin::fusion {
namespace {

using core::ConfigNode;
using core::Range;

/// Adds "<key> = <value> is not in <range>" to `out` when the value is outside the range.
void check(std::vector<std::string>& out, const std::string& key, double value,
           const Range& range) {
  if (!range.contains(value)) {
    std::ostringstream s;
    s.precision(10);
    s << key << " = " << value << " is not in " << range.describe();
    out.push_back(s.str());
  }
}

void append(std::vector<std::string>& out, const std::vector<std::string>& more,
            const std::string& prefix) {
  for (const auto& m : more) out.push_back(prefix + m);
}

// Ranges shared by load() and validate() so both accept exactly the same values.
const Range kRangeFullScale = Range::nonNegative();
const Range kRangeSatFraction = {0.5, 1.0, false, false};
const Range kRangePositive = Range::positive();
const Range kRangeNonNegative = Range::nonNegative();

GyroBiasModel parseBias(const std::string& s) {
  if (s == "none") return GyroBiasModel::kNone;
  if (s == "initial_rest") return GyroBiasModel::kInitialRest;
  return GyroBiasModel::kPerRest;
}
std::string biasName(GyroBiasModel m) {
  switch (m) {
    case GyroBiasModel::kNone: return "none";
    case GyroBiasModel::kInitialRest: return "initial_rest";
    case GyroBiasModel::kPerRest: return "per_rest";
  }
  return "per_rest";
}
TiltCorrection parseTilt(const std::string& s) {
  if (s == "none") return TiltCorrection::kNone;
  if (s == "fit") return TiltCorrection::kFit;
  return TiltCorrection::kPerRest;
}
std::string tiltName(TiltCorrection t) {
  switch (t) {
    case TiltCorrection::kNone: return "none";
    case TiltCorrection::kPerRest: return "per_rest";
    case TiltCorrection::kFit: return "fit";
  }
  return "per_rest";
}
const Range kRangeTiltFitOrder = Range::closed(1.0, 4.0);
const Range kRangeFinalRest = Range::closed(0.1, 30.0);
const Range kRangeMaxWait = Range::closed(0.1, 120.0);

}  // namespace

std::vector<std::string> InputConfig::validate() const {
  std::vector<std::string> e;
  check(e, "accel_range_mps2", accel_range_mps2, kRangeFullScale);
  check(e, "gyro_range_radps", gyro_range_radps, kRangeFullScale);
  check(e, "saturation_fraction", saturation_fraction, kRangeSatFraction);
  check(e, "max_gap_s", max_gap_s, kRangePositive);
  check(e, "reorder_window_s", reorder_window_s, kRangeNonNegative);
  check(e, "max_plausible_accel_mps2", max_plausible_accel_mps2, kRangePositive);
  check(e, "max_plausible_gyro_radps", max_plausible_gyro_radps, kRangePositive);
  return e;
}

std::vector<std::string> RestDetectorConfig::validate() const {
  std::vector<std::string> e;
  check(e, "window_s", window_s, kRangePositive);
  check(e, "gyro_threshold_radps", gyro_threshold_radps, kRangePositive);
  check(e, "accel_std_threshold_mps2", accel_std_threshold_mps2, kRangePositive);
  check(e, "accel_magnitude_tolerance_mps2", accel_magnitude_tolerance_mps2, kRangePositive);
  check(e, "min_rest_s", min_rest_s, kRangePositive);
  check(e, "margin_s", margin_s, kRangeNonNegative);
  check(e, "min_initial_rest_s", min_initial_rest_s, kRangePositive);
  check(e, "min_motion_s", min_motion_s, kRangeNonNegative);
  check(e, "min_calibration_rest_s", min_calibration_rest_s, kRangePositive);
  check(e, "max_entry_speed_mps", max_entry_speed_mps, kRangePositive);
  check(e, "long_rest_s", long_rest_s, kRangePositive);
  check(e, "max_rest_tilt_rad", max_rest_tilt_rad, kRangePositive);
  check(e, "accel_deviation_threshold_mps2", accel_deviation_threshold_mps2, kRangePositive);
  check(e, "gyro_deviation_threshold_radps", gyro_deviation_threshold_radps, kRangePositive);
  check(e, "calibration_gyro_threshold_radps", calibration_gyro_threshold_radps, kRangePositive);
  if (e.empty() && 2.0 * margin_s >= min_rest_s + window_s)
    e.push_back("margin_s = " + std::to_string(margin_s) +
                " trims a whole shortest rest: need 2 * margin_s < min_rest_s + window_s");
  return e;
}

std::vector<std::string> AttitudeConfig::validate() const {
  std::vector<std::string> e;
  check(e, "min_bias_rest_s", min_bias_rest_s, kRangePositive);
  check(e, "min_level_rest_s", min_level_rest_s, kRangePositive);
  check(e, "level_time_constant_s", level_time_constant_s, kRangePositive);
  check(e, "tilt_fit_order", static_cast<double>(tilt_fit_order), kRangeTiltFitOrder);
  check(e, "long_rest_tilt_std_rad", long_rest_tilt_std_rad, kRangePositive);
  check(e, "short_rest_tilt_std_rad", short_rest_tilt_std_rad, kRangePositive);
  return e;
}

std::vector<std::string> SmootherConfig::validate() const {
  std::vector<std::string> e;
  check(e, "accel_error_density_mps2_per_sqrt_hz", accel_error_density_mps2_per_sqrt_hz,
        kRangePositive);
  check(e, "zupt_velocity_std_mps", zupt_velocity_std_mps, kRangePositive);
  check(e, "end_position_std_m", end_position_std_m, kRangePositive);
  return e;
}

std::vector<std::string> FrameConfig::validate() const {
  std::vector<std::string> e;
  if (!initial_position_m.allFinite()) e.push_back("initial_position_m is not finite");
  check(e, "initial_yaw_rad", initial_yaw_rad, Range::closed(-M_PI, M_PI));
  return e;
}

std::vector<std::string> PassEndConfig::validate() const {
  std::vector<std::string> e;
  check(e, "final_rest_s", final_rest_s, kRangeFinalRest);
  check(e, "max_wait_s", max_wait_s, kRangeMaxWait);
  if (e.empty() && max_wait_s < final_rest_s)
    e.push_back("max_wait_s = " + std::to_string(max_wait_s) + " is shorter than final_rest_s = " +
                std::to_string(final_rest_s) + ": the rest could never be waited for");
  return e;
}

std::vector<std::string> FusionConfig::validate() const {
  std::vector<std::string> e;
  check(e, "nominal_gravity_mps2", nominal_gravity_mps2, Range::closed(9.7, 9.9));
  check(e, "max_motion_s", max_motion_s, kRangePositive);
  append(e, input.validate(), "input.");
  append(e, rest.validate(), "rest_detector.");
  append(e, attitude.validate(), "attitude.");
  append(e, smoother.validate(), "smoother.");
  append(e, frame.validate(), "frame.");
  append(e, pass_end.validate(), "pass_end.");
  if (input.max_gap_s > 0 && rest.window_s > 0 && rest.window_s < input.max_gap_s)
    e.push_back("rest_detector.window_s = " + std::to_string(rest.window_s) +
                " is shorter than input.max_gap_s = " + std::to_string(input.max_gap_s));
  return e;
}

void FusionConfig::validateOrThrow(const std::string& source) const {
  auto problems = validate();
  if (problems.empty()) return;
  std::string msg = source + ": invalid fusion configuration:";
  for (const auto& p : problems) msg += "\n  fusion." + p;
  throw core::ConfigError(msg);
}

FusionConfig FusionConfig::load(const ConfigNode& n) {
  FusionConfig c;
  c.nominal_gravity_mps2 =
      n.number("nominal_gravity_mps2", c.nominal_gravity_mps2, Range::closed(9.7, 9.9));
  c.max_motion_s = n.number("max_motion_s", c.max_motion_s, kRangePositive);
  if (n.has("input")) {
    auto in = n.child("input");
    auto& i = c.input;
    i.accel_range_mps2 = in.number("accel_range_mps2", i.accel_range_mps2, kRangeFullScale);
    i.gyro_range_radps = in.number("gyro_range_radps", i.gyro_range_radps, kRangeFullScale);
    i.saturation_fraction =
        in.number("saturation_fraction", i.saturation_fraction, kRangeSatFraction);
    i.max_gap_s = in.number("max_gap_s", i.max_gap_s, kRangePositive);
    i.reorder_window_s = in.number("reorder_window_s", i.reorder_window_s, kRangeNonNegative);
    i.max_plausible_accel_mps2 =
        in.number("max_plausible_accel_mps2", i.max_plausible_accel_mps2, kRangePositive);
    i.max_plausible_gyro_radps =
        in.number("max_plausible_gyro_radps", i.max_plausible_gyro_radps, kRangePositive);
  }
  if (n.has("rest_detector")) {
    auto rn = n.child("rest_detector");
    auto& r = c.rest;
    r.window_s = rn.number("window_s", r.window_s, kRangePositive);
    r.gyro_threshold_radps =
        rn.number("gyro_threshold_radps", r.gyro_threshold_radps, kRangePositive);
    r.accel_std_threshold_mps2 =
        rn.number("accel_std_threshold_mps2", r.accel_std_threshold_mps2, kRangePositive);
    r.accel_magnitude_tolerance_mps2 = rn.number(
        "accel_magnitude_tolerance_mps2", r.accel_magnitude_tolerance_mps2, kRangePositive);
    r.min_rest_s = rn.number("min_rest_s", r.min_rest_s, kRangePositive);
    r.margin_s = rn.number("margin_s", r.margin_s, kRangeNonNegative);
    r.min_initial_rest_s = rn.number("min_initial_rest_s", r.min_initial_rest_s, kRangePositive);
    r.min_motion_s = rn.number("min_motion_s", r.min_motion_s, kRangeNonNegative);
    r.min_calibration_rest_s =
        rn.number("min_calibration_rest_s", r.min_calibration_rest_s, kRangePositive);
    r.max_entry_speed_mps =
        rn.number("max_entry_speed_mps", r.max_entry_speed_mps, kRangePositive);
    r.long_rest_s = rn.number("long_rest_s", r.long_rest_s, kRangePositive);
    r.max_rest_tilt_rad = rn.number("max_rest_tilt_rad", r.max_rest_tilt_rad, kRangePositive);
    r.accel_deviation_threshold_mps2 = rn.number(
        "accel_deviation_threshold_mps2", r.accel_deviation_threshold_mps2, kRangePositive);
    r.gyro_deviation_threshold_radps = rn.number(
        "gyro_deviation_threshold_radps", r.gyro_deviation_threshold_radps, kRangePositive);
    r.calibration_gyro_threshold_radps = rn.number(
        "calibration_gyro_threshold_radps", r.calibration_gyro_threshold_radps, kRangePositive);
  }
  if (n.has("attitude")) {
    auto an = n.child("attitude");
    auto& a = c.attitude;
    a.gyro_bias = parseBias(
        an.choice("gyro_bias", biasName(a.gyro_bias), {"none", "initial_rest", "per_rest"}));
    a.tilt_correction = parseTilt(
        an.choice("tilt_correction", tiltName(a.tilt_correction), {"none", "per_rest", "fit"}));
    a.min_bias_rest_s = an.number("min_bias_rest_s", a.min_bias_rest_s, kRangePositive);
    a.min_level_rest_s = an.number("min_level_rest_s", a.min_level_rest_s, kRangePositive);
    a.use_magnetometer = an.boolean("use_magnetometer", a.use_magnetometer);
    a.level_time_constant_s =
        an.number("level_time_constant_s", a.level_time_constant_s, kRangePositive);
    a.tilt_fit_order =
        static_cast<int>(an.integer("tilt_fit_order", a.tilt_fit_order, kRangeTiltFitOrder));
    a.long_rest_tilt_std_rad =
        an.number("long_rest_tilt_std_rad", a.long_rest_tilt_std_rad, kRangePositive);
    a.short_rest_tilt_std_rad =
        an.number("short_rest_tilt_std_rad", a.short_rest_tilt_std_rad, kRangePositive);
  }
  if (n.has("smoother")) {
    auto sn = n.child("smoother");
    auto& s = c.smoother;
    s.accel_error_density_mps2_per_sqrt_hz =
        sn.number("accel_error_density_mps2_per_sqrt_hz",
                  s.accel_error_density_mps2_per_sqrt_hz, kRangePositive);
    s.zupt_velocity_std_mps =
        sn.number("zupt_velocity_std_mps", s.zupt_velocity_std_mps, kRangePositive);
    s.end_position_std_m = sn.number("end_position_std_m", s.end_position_std_m, kRangePositive);
  }
  if (n.has("frame")) {
    auto fn = n.child("frame");
    auto& f = c.frame;
    if (fn.has("initial_position_m")) {
      auto p = fn.numbers("initial_position_m", 3, Range::closed(-100.0, 100.0));
      f.initial_position_m = Eigen::Vector3d(p[0], p[1], p[2]);
    }
    f.initial_yaw_rad =
        fn.number("initial_yaw_rad", f.initial_yaw_rad, Range::closed(-M_PI, M_PI));
  }
  if (n.has("pass_end")) {
    auto pn = n.child("pass_end");
    c.pass_end.final_rest_s = pn.number("final_rest_s", c.pass_end.final_rest_s, kRangeFinalRest);
    c.pass_end.max_wait_s = pn.number("max_wait_s", c.pass_end.max_wait_s, kRangeMaxWait);
  }
  return c;
}

FusionConfig FusionConfig::loadFile(const std::string& path) {
  auto root = ConfigNode::loadFile(path);
  FusionConfig c = load(root.child("fusion"));
  root.finish();
  c.validateOrThrow(path);
  return c;
}

}  // namespace soilbin_twin::fusion
