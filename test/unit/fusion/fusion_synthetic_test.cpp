// SPDX-License-Identifier: MIT
// Project-like passes (rest → drag → rest with the paper's 0.4-1.1 m forward, 20-140 mm up,
// 40-70 mm sideways) through the project's IMU model (BNO055-like: 150 Hz, 1 mg/LSB,
// noise, turn-on bias, bias random walk, scale error, quantisation), then fused (issue #3).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "soilbin_twin/fusion/trajectory_fusion.h"
#include "soilbin_twin/fusion/trajectory_metrics.h"
#include "soilbin_twin/sensors/imu_model.h"
#include "synthetic_pass.h"

namespace soilbin_twin::fusion {
namespace {

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const double x = p / 100.0 * static_cast<double>(v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(std::floor(x));
  const std::size_t j = std::min(i + 1, v.size() - 1);
  return v[i] + (x - static_cast<double>(i)) * (v[j] - v[i]);
}

/// Samples of the truth as the driver would deliver them after the sensor model.
std::vector<ImuMeasurement> throughSensorModel(const std::vector<testdata::TruthSample>& truth,
                                               uint64_t seed) {
  sensors::ImuModel model(sensors::ImuModelConfig{}, seed);
  std::vector<ImuMeasurement> out;
  for (const auto& t : truth) {
    const auto si = model.toSI(model.measure(t.time_s, t.specific_force_mps2, t.gyro_radps,
                                             Eigen::Vector3d::Zero()));
    ImuMeasurement m;
    m.time_s = si.time_s;
    m.accel_mps2 = si.accel_mps2;
    m.gyro_radps = si.gyro_radps;
    m.accel_saturated = si.accel_saturated;
    m.gyro_saturated = si.gyro_saturated;
    out.push_back(m);
  }
  return out;
}

struct PassErrors {
  std::vector<double> end_percent, end_mm, naive_mm, path_metric_percent, vertical_mm, lateral_mm;
  std::vector<double> known_end_miss_mm, known_end_rms_percent, rms_percent;
  int good = 0;
};

/// Errors over the motion part only (rests add nothing to the path and would dilute the RMS).
PassErrors runPasses(int count, double vibration_m = 0.0, uint32_t seed = 2024) {
  PassErrors pe;
  std::mt19937 rng(seed);
  const FusionConfig cfg;  // project defaults (config/fusion.yaml)
  for (int i = 0; i < count; ++i) {
    auto spec = testdata::randomPass(rng);
    spec.vibration_amplitude_m = vibration_m;
    const auto truth = testdata::generatePass(spec);
    const auto imu = throughSensorModel(truth, seed + 1000 + static_cast<uint64_t>(i));
    const auto tf = testdata::truthInFusionFrame(truth);
    const FusionResult r = TrajectoryFusion::fuse(imu, cfg);
    if (r.quality() == FusionQuality::kGood)
      ++pe.good;
    else
      for (const auto& note : r.notes) std::printf("pass %d: %s\n", i, note.c_str());
    if (r.points.size() != truth.size()) {
      ADD_FAILURE() << "pass " << i << ": " << r.points.size() << " points for " << truth.size()
                    << " samples, first at " << r.points.front().time_s << " s, flags " << r.flags;
      continue;
    }
    std::vector<Eigen::Vector3d> est;
    for (const auto& p : r.positions()) est.push_back(p - r.points.front().position_m);
    const auto e = compareTrajectories(est, tf);
    pe.end_percent.push_back(e.end_error_percent);
    pe.rms_percent.push_back(e.rms_percent);
    pe.end_mm.push_back(1e3 * e.end_error_norm_m);
    pe.path_metric_percent.push_back(meanPathDeviationPercent(est, tf));
    pe.vertical_mm.push_back(1e3 * std::abs(e.end_error_m.z()));
    pe.lateral_mm.push_back(1e3 * std::abs(e.end_error_m.y()));
    ComputeOptions naive;
    naive.use_rest_constraints = false;
    const FusionResult n = TrajectoryFusion::fuse(imu, cfg, naive);
    pe.naive_mm.push_back(1e3 * (n.displacement() - tf.back()).norm());
    // With the true end position given (the paper's manual end point).
    ComputeOptions known;
    known.end_position_m = cfg.frame.initial_position_m + tf.back();
    const FusionResult k = TrajectoryFusion::fuse(imu, cfg, known);
    std::vector<Eigen::Vector3d> ke, kt;
    const double t0 = spec.rest_before_s, t1 = spec.rest_before_s + spec.motion_s;
    for (std::size_t j = 0; j < k.points.size(); ++j) {
      if (truth[j].time_s < t0 || truth[j].time_s > t1) continue;
      ke.push_back(k.points[j].position_m - k.points.front().position_m);
      kt.push_back(tf[j]);
    }
    const auto ek = compareTrajectories(ke, kt);
    pe.known_end_miss_mm.push_back(
        1e3 * (k.points.back().position_m - *known.end_position_m).norm());
    pe.known_end_rms_percent.push_back(100.0 * ek.rms_m / e.truth_path_length_m);
  }
  return pe;
}

const PassErrors& passes() {
  static const PassErrors pe = runPasses(60);
  return pe;
}

TEST(FusionSynthetic, EndErrorMedianBelow3PercentP90Below5Percent) {
  const auto& pe = passes();
  std::printf("synthetic passes: %zu, good %d; end error median %.2f %% (%.1f mm), p90 %.2f %%; "
              "paper metric median %.2f %%; |vertical| median %.1f mm, |lateral| median %.1f mm; "
              "naive median %.1f mm\n",
              pe.end_percent.size(), pe.good, percentile(pe.end_percent, 50),
              percentile(pe.end_mm, 50), percentile(pe.end_percent, 90),
              percentile(pe.path_metric_percent, 50), percentile(pe.vertical_mm, 50),
              percentile(pe.lateral_mm, 50), percentile(pe.naive_mm, 50));
  EXPECT_EQ(pe.good, static_cast<int>(pe.end_percent.size()));
  EXPECT_LE(percentile(pe.end_percent, 50), 3.0);
  EXPECT_LE(percentile(pe.end_percent, 90), 5.0);
}

TEST(FusionSynthetic, PathRmsAndPerAxisEndErrorsWithinFusionMdGoals) {
  // docs/FUSION.md §6: path RMSE <= 2 % of the path; vertical <= 10 mm (resolve the 20-140 mm
  // lift), lateral <= 15 mm; checked at the 90th percentile.
  const auto& pe = passes();
  std::printf("path RMS median %.2f %%, p90 %.2f %%; |vertical| p90 %.1f mm; |lateral| p90 %.1f mm\n",
              percentile(pe.rms_percent, 50), percentile(pe.rms_percent, 90),
              percentile(pe.vertical_mm, 90), percentile(pe.lateral_mm, 90));
  EXPECT_LE(percentile(pe.rms_percent, 90), 2.0);
  EXPECT_LE(percentile(pe.vertical_mm, 90), 10.0);
  EXPECT_LE(percentile(pe.lateral_mm, 90), 15.0);
}

TEST(FusionSynthetic, AtLeastFiveTimesBetterThanNaive) {
  const auto& pe = passes();
  EXPECT_GE(percentile(pe.naive_mm, 50), 5.0 * percentile(pe.end_mm, 50));
}

TEST(FusionSynthetic, KnownEndPositionIsMetWithin1mmAndMidPathRmsBelow1p5Percent) {
  const auto& pe = passes();
  std::printf("known end: worst miss %.4f mm; mid-path RMS median %.2f %%, p90 %.2f %%\n",
              *std::max_element(pe.known_end_miss_mm.begin(), pe.known_end_miss_mm.end()),
              percentile(pe.known_end_rms_percent, 50), percentile(pe.known_end_rms_percent, 90));
  for (double m : pe.known_end_miss_mm) EXPECT_LE(m, 1.0);
  EXPECT_LE(percentile(pe.known_end_rms_percent, 50), 1.5);
}

TEST(FusionSynthetic, SoilVibrationOfHalfAMillimetreAt15HzKeepsTheAccuracy) {
  // 0.5 mm at 15 Hz adds up to 4.4 m/s² of acceleration while moving (soil jolts).
  const PassErrors pe = runPasses(30, 0.5e-3, 77);
  std::printf("vibrating passes: %zu, good %d; end error median %.2f %% (%.1f mm), p90 %.2f %%\n",
              pe.end_percent.size(), pe.good, percentile(pe.end_percent, 50),
              percentile(pe.end_mm, 50), percentile(pe.end_percent, 90));
  EXPECT_EQ(pe.good, static_cast<int>(pe.end_percent.size()));
  EXPECT_LE(percentile(pe.end_percent, 50), 3.0);
  EXPECT_LE(percentile(pe.end_percent, 90), 5.0);
}

}  // namespace
}  // namespace soilbin_twin::fusion
