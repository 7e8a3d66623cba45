// SPDX-License-Identifier: MIT
// The one recipe for the measured side of a comparison (twin/measured_pass.h): a trajectory
// the fusion cannot vouch for is left out of the comparison and said so, or stops the run.
#include <gtest/gtest.h>

#include <algorithm>

#include "soilbin_twin/compare/paper_metrics.h"
#include "soilbin_twin/compare/resolved_residuals.h"
#include "soilbin_twin/core/analytic_truth.h"
#include "soilbin_twin/twin/measured_pass.h"

namespace soilbin_twin::twin {
namespace {

constexpr double kG = 9.80665;

/// An HP pass at 0.5 m/s with a constant cone force, and the buried sensor's IMU at 150 Hz:
/// `rest_before_s` of rest, then for `motion_s` the sensor pushed along x at 0.4 m/s² (half the time, then
/// braked at −0.4 m/s², with `decelerate`; else at 0.6 m/s², after which it glides), then
/// `rest_after_s` (a rest only if it was braked).
core::PassRecord pass(double rest_before_s, double motion_s, double rest_after_s, bool decelerate) {
  core::PassRecord p;
  p.source = "synthetic.bag";
  const double end_s = rest_before_s + motion_s + rest_after_s;
  p.events.push_back({0.0, 0, 1, "hp", "", 0.5, 3.0, 0.25});
  p.events.push_back({end_s, 1, 1, "hp", "end_of_section", 0.5, 3.0, 0.25});
  for (double t = 0.0; t <= end_s + 1e-9; t += 0.01) {
    const double x = std::min(3.0, 0.5 * t);
    p.cart.push_back({t, x, 0.5, 0.25, 0.0, -1});
    p.hp_cone.push_back({t, 400.0, 0.25, x, 400.0 / 3.33e-4, true});
  }
  for (double t = 0.0; t <= end_s + 1e-9; t += 1.0 / 150.0) {
    core::PassRecord::ImuSample s;
    s.time_s = t;
    double a = 0.0;
    const double u = t - rest_before_s;
    if (u > 0.0 && u < motion_s) a = !decelerate ? 0.6 : u < 0.5 * motion_s ? 0.4 : -0.4;
    s.accel_mps2 = {a, 0.0, kG};
    p.imu.push_back(s);
  }
  return p;
}

TEST(MeasuredPass, ATrustedTrajectoryIsCompared) {
  const fusion::FusionConfig fusion;
  const auto m = measuredPass(pass(2.0, 1.0, 3.5, true), nullptr, compare::CompareConfig{}, &fusion);
  ASSERT_TRUE(m.fused.has_value());
  EXPECT_EQ(m.fused->quality(), fusion::FusionQuality::kGood);
  EXPECT_TRUE(m.signals.hasTrajectory());
  EXPECT_TRUE(m.signals.trajectory_left_out.empty());
  EXPECT_NEAR(m.fused->displacement().x(), 0.1, 0.005);  // 2 × ½ · 0.4 · 0.5²
}

TEST(MeasuredPass, AnUnconstrainedTrajectoryIsLeftOutAndReported) {
  const fusion::FusionConfig fusion;
  const compare::CompareConfig cfg;
  const auto rec = pass(5.0, 0.5, 1.0, false);  // accelerates, then glides at 0.3 m/s to the end
  const auto m = measuredPass(rec, nullptr, cfg, &fusion);
  ASSERT_TRUE(m.fused.has_value());
  EXPECT_NE(m.fused->quality(), fusion::FusionQuality::kGood);
  EXPECT_FALSE(m.signals.hasTrajectory()) << "an untrusted trajectory must not reach the comparison";
  ASSERT_FALSE(m.signals.trajectory_left_out.empty());
  const bool says_why = std::any_of(m.signals.trajectory_left_out.begin(), m.signals.trajectory_left_out.end(),
                                    [](const std::string& r) { return r.find("no final rest") != std::string::npos; });
  EXPECT_TRUE(says_why) << m.signals.trajectory_left_out.front();
  EXPECT_NE(m.signals.toYaml("measured", "").find("no final rest"), std::string::npos) << "the report must say it";
  // The comparison then has no trajectory metric and no valid trajectory component.
  const auto twin = compare::PassSignals::fromTruthRun(core::makeAnalyticTruthRun(), cfg.hp_cone_area_m2,
                                                       cfg.vp_cone_area_m2);
  ASSERT_TRUE(twin.hasTrajectory());
  const auto metrics = compare::computePaperMetrics(m.signals, twin, cfg);
  EXPECT_FALSE(metrics.trajectory_mean_deviation_pct.has_value());
  const auto resolved = compare::resolveResiduals(m.signals, twin, cfg);
  for (std::size_t i = 0; i < resolved.residual.size(); ++i)
    if (resolved.residual.groups[i] == "trajectory") {
      EXPECT_FALSE(resolved.residual.valid[i]) << resolved.residual.names[i];
    }
  // Asked for: the run stops, naming the bag and the reason.
  try {
    measuredPass(rec, nullptr, cfg, &fusion, TrajectoryUse::kRequired);
    FAIL() << "an untrusted trajectory was accepted although it was required";
  } catch (const UntrustedTrajectoryError& e) {
    EXPECT_NE(std::string(e.what()).find("synthetic.bag"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no final rest"), std::string::npos) << e.what();
  }
}

TEST(MeasuredPass, APassWithoutImuSaysSo) {
  const fusion::FusionConfig fusion;
  auto rec = pass(2.0, 1.0, 3.5, true);
  rec.imu.clear();
  const auto m = measuredPass(rec, nullptr, compare::CompareConfig{}, &fusion);
  EXPECT_FALSE(m.fused.has_value());
  ASSERT_EQ(m.signals.trajectory_left_out.size(), 1u);
  EXPECT_NE(m.signals.trajectory_left_out[0].find("no IMU samples"), std::string::npos);
  EXPECT_THROW(measuredPass(rec, nullptr, compare::CompareConfig{}, &fusion, TrajectoryUse::kRequired),
               UntrustedTrajectoryError);
}

}  // namespace
}  // namespace soilbin_twin::twin
