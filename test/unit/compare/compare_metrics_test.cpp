// SPDX-License-Identifier: MIT
// Every metric against hand-computed values.
#include <gtest/gtest.h>

#include <cmath>

#include "soilbin_twin/compare/curve_math.h"
#include "soilbin_twin/compare/paper_metrics.h"
#include "soilbin_twin/core/analytic_truth.h"

using namespace soilbin_twin::compare;
using Eigen::Vector3d;

TEST(CurveMath, PearsonHandValue) {
  // a = [1,2,3], b = [2,4,7]: Sab = 5, Saa = 2, Sbb = 114/9 -> r = 5/sqrt(2*114/9).
  EXPECT_NEAR(pearson({1, 2, 3}, {2, 4, 7}), 5.0 / std::sqrt(2.0 * 114.0 / 9.0), 1e-12);
  EXPECT_NEAR(pearson({1, 2, 3}, {6, 4, 2}), -1.0, 1e-12);
  EXPECT_THROW(pearson({1, 1, 1}, {1, 2, 3}), std::invalid_argument);
  EXPECT_THROW(pearson({1, 2}, {1, 2}), std::invalid_argument);
}

TEST(CurveMath, RelativeErrorsHandValues) {
  EXPECT_DOUBLE_EQ(relativeErrorPct(2.0, 2.5), 25.0);
  EXPECT_DOUBLE_EQ(relativeErrorPct(2.0, 1.5), 25.0);
  EXPECT_THROW(relativeErrorPct(0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(relativeErrorPct(NAN, 1.0), std::invalid_argument);
  // m = [3, 4], s = [3, 5]: ||s - m|| = 1, ||m|| = 5 -> 20 %.
  EXPECT_NEAR(relativeL2Pct({3, 4}, {3, 5}), 20.0, 1e-12);
  EXPECT_THROW(relativeL2Pct({0, 0}, {1, 1}), std::invalid_argument);
}

TEST(CurveMath, SortedCurveMergesDuplicatesAndInterpolates) {
  const Curve c = sortedCurve({2.0, 0.0, 1.0, 1.0}, {4.0, 0.0, 1.0, 3.0}, "t");
  ASSERT_EQ(c.x.size(), 3u);
  EXPECT_DOUBLE_EQ(c.y[1], 2.0);  // (1 + 3)/2
  EXPECT_DOUBLE_EQ(interpolate(c, 1.5), 3.0);
  EXPECT_TRUE(std::isnan(interpolate(c, 2.5)));
  EXPECT_THROW(sortedCurve({1.0}, {1.0}, "t"), std::invalid_argument);
  EXPECT_THROW(sortedCurve({1.0, 2.0}, {1.0}, "t"), std::invalid_argument);
  EXPECT_DOUBLE_EQ(windowMean(c, 0.0, 1.5, "t"), 1.0);  // (0 + 2)/2
  EXPECT_THROW(windowMean(c, 5.0, 6.0, "t"), std::invalid_argument);
}

TEST(CurveMath, DistanceToPolylineUsesSegments) {
  const std::vector<Vector3d> path = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}};
  EXPECT_NEAR(distanceToPolyline({0.5, 0.3, 0}, path), 0.3, 1e-12);
  EXPECT_NEAR(distanceToPolyline({2.0, 0.5, 0}, path), 1.0, 1e-12);
  EXPECT_NEAR(distanceToPolyline({-1.0, 0, 0}, path), 1.0, 1e-12);
  EXPECT_NEAR(pathLength(path), 2.0, 1e-12);
}

TEST(PaperMetrics, TrajectoryMeanDeviationHandValue) {
  // Measured (0,0,0)-(1,0,0), length 1 m; simulated points at distances 0.1, 0.2, 1.0 m.
  const std::vector<Vector3d> meas = {{0, 0, 0}, {1, 0, 0}};
  const std::vector<Vector3d> sim = {{0, 0.1, 0}, {0.5, 0.2, 0}, {2, 0, 0}};
  EXPECT_NEAR(trajectoryMeanDeviationPct(meas, sim), 100.0 * (0.1 + 0.2 + 1.0) / 3.0, 1e-10);
  EXPECT_THROW(trajectoryMeanDeviationPct({{0, 0, 0}, {0, 0, 0}}, sim), std::invalid_argument);
}

TEST(PaperMetrics, ReverseDeviationAndEndErrorSeeAShortSimulatedPath) {
  // Measured: 0.1 m straight along x; simulated: only its first 10 mm. The paper's metric
  // (simulated points to the measured path) is 0; the reverse (measured points to the
  // simulated path) is the mean of the distances 0..90 mm = 45 mm = 45 % of the 0.1 m; the end
  // error is 90 mm = 90 %.
  std::vector<Vector3d> meas, sim;
  for (int i = 0; i <= 100; ++i) meas.push_back({0.001 * i, 0, 0});
  for (int i = 0; i <= 10; ++i) sim.push_back({0.001 * i, 0, 0});
  EXPECT_NEAR(trajectoryMeanDeviationPct(meas, sim), 0.0, 1e-12);
  double expected = 0.0;
  for (int i = 0; i <= 100; ++i) expected += std::max(0.0, 0.001 * i - 0.01);
  EXPECT_NEAR(trajectoryReverseDeviationPct(meas, sim), 100.0 * expected / 101.0 / 0.1, 1e-9);
  EXPECT_NEAR(trajectoryEndErrorPct(meas, sim), 90.0, 1e-9);
  EXPECT_THROW(trajectoryReverseDeviationPct({{0, 0, 0}, {0, 0, 0}}, sim), std::invalid_argument);
  // The same through computePaperMetrics: both beside the paper's metric, outside Table 4.
  PassSignals m, s;
  for (std::size_t i = 0; i < meas.size(); ++i) {
    m.sensor_cart_x_m.push_back(0.01 * i);
    m.sensor_position_m.push_back(meas[i] + Vector3d(1.5, 0, -0.2));
  }
  for (std::size_t i = 0; i < sim.size(); ++i) {
    s.sensor_cart_x_m.push_back(0.1 * i);
    s.sensor_position_m.push_back(sim[i] + Vector3d(1.49, 0, -0.2));  // placed 10 mm off: aligned
  }
  const auto r = computePaperMetrics(m, s, CompareConfig{});
  EXPECT_NEAR(*r.trajectory_mean_deviation_pct, 0.0, 1e-9);
  EXPECT_NEAR(*r.trajectory_reverse_deviation_pct, 100.0 * expected / 101.0 / 0.1, 1e-9);
  EXPECT_NEAR(*r.trajectory_end_error_pct, 90.0, 1e-9);
  EXPECT_NEAR(r.average_deviation_pct, 0.0, 1e-9) << "Table 4 holds the paper's metric only";
}

TEST(PaperMetrics, Table4ReproducesThePaper) {
  // Paper Table 4, columns sphere 2900, clump 2900, clump 2000: the printed "average
  // deviation" equals the mean of the five rows above it (four metrics and the max).
  EXPECT_NEAR(table4MaxAndAverage({7.2, 94.6, 7.7, 5.2}, "paper_rows").second, 41.9, 0.05);
  EXPECT_NEAR(table4MaxAndAverage({26.2, 210.9, 13.2, 34.3}, "paper_rows").second, 99.1, 0.05);
  EXPECT_NEAR(table4MaxAndAverage({18.1, 99.8, 55.2, 29.9}, "paper_rows").second, 60.6, 0.05);
  EXPECT_DOUBLE_EQ(table4MaxAndAverage({7.2, 94.6, 7.7, 5.2}, "paper_rows").first, 94.6);
  EXPECT_NEAR(table4MaxAndAverage({21.2, 31.8, 8.7, 7.6}, "mean_of_metrics").second, 17.325, 1e-12);
  EXPECT_THROW(table4MaxAndAverage({}, "mean_of_metrics"), std::invalid_argument);
  EXPECT_THROW(table4MaxAndAverage({1.0}, "median"), std::invalid_argument);
}

namespace {

/// Horizontal pass on x = i/10 m, i = 0..30: measured CPR 1 MPa, draught 500 N everywhere;
/// simulated 1.2 MPa on the ramp (i < 5), 1.1 MPa steady (5 <= i < 20), 1.5 MPa at the
/// end wall; draught 400 N steady.
PassSignals measuredPass() {
  PassSignals m;
  for (int i = 0; i <= 30; ++i) {
    m.hp_x_m.push_back(i / 10.0);
    m.hp_cpr_pa.push_back(1.0e6);
    m.sweep_x_m.push_back(i / 10.0);
    m.sweep_force_n.push_back(500.0);
  }
  return m;
}

PassSignals simulatedPass() {
  PassSignals s = measuredPass();
  for (int i = 0; i <= 30; ++i) {
    s.hp_cpr_pa[static_cast<std::size_t>(i)] = i < 5 ? 1.2e6 : (i < 20 ? 1.1e6 : 1.5e6);
    s.sweep_force_n[static_cast<std::size_t>(i)] = 400.0;
  }
  return s;
}

PassSignals::VpCurve vpLine(double a, double b) {
  PassSignals::VpCurve c;
  for (int i = 0; i <= 45; ++i) {
    c.depth_m.push_back(i / 100.0);
    c.cpr_pa.push_back(a + b * i / 100.0);
  }
  return c;
}

}  // namespace

TEST(PaperMetrics, SteadyMeansAndL2HandValues) {
  const auto m = computePaperMetrics(measuredPass(), simulatedPass(), CompareConfig{});
  ASSERT_TRUE(m.horizontal_cpr_rel_error_pct && m.sweep_force_rel_error_pct);
  EXPECT_NEAR(*m.horizontal_cpr_rel_error_pct, 10.0, 1e-9);
  EXPECT_NEAR(*m.sweep_force_rel_error_pct, 20.0, 1e-9);
  EXPECT_NEAR(*m.sweep_force_l2_pct, 20.0, 1e-9);  // constant 20 % everywhere
  EXPECT_FALSE(m.vertical_cpr_correlation_error_pct);
  EXPECT_FALSE(m.trajectory_mean_deviation_pct);
  EXPECT_NEAR(m.max_deviation_pct, 20.0, 1e-9);
  EXPECT_NEAR(m.average_deviation_pct, 15.0, 1e-9);
  // Named list carries the steady means.
  bool found = false;
  for (const auto& x : m.metrics)
    if (x.name == "horizontal_cpr_rel_error") {
      found = true;
      EXPECT_NEAR(x.measured, 1.0e6, 1e-6);
      EXPECT_NEAR(x.simulated, 1.1e6, 1e-6);
      EXPECT_EQ(x.window, "steady");
      EXPECT_EQ(x.unit, "Pa");
    }
  EXPECT_TRUE(found);
}

TEST(PaperMetrics, CorrelationErrorHidesBiasThatL2Sees) {
  PassSignals meas, sim, rev;
  for (int k = 0; k < 3; ++k) {
    meas.vp.push_back(vpLine(1.0e5, 2.0e6));
    sim.vp.push_back(vpLine(2.0e5, 4.0e6));  // exactly twice the measurement
    rev.vp.push_back(vpLine(1.0e6, -2.0e6));
  }
  const auto m = computePaperMetrics(meas, sim, CompareConfig{});
  EXPECT_NEAR(*m.vertical_cpr_correlation_error_pct, 0.0, 1e-9);  // r = 1
  EXPECT_NEAR(*m.vertical_cpr_l2_pct, 100.0, 1e-9);                // but twice too large
  const auto r = computePaperMetrics(meas, rev, CompareConfig{});
  EXPECT_NEAR(*r.vertical_cpr_correlation_error_pct, 200.0, 1e-9);  // r = -1
}

TEST(PaperMetrics, TruthRunPipelineIsZeroAgainstItself) {
  const auto run = soilbin_twin::core::makeAnalyticTruthRun();
  const CompareConfig cfg;
  const auto s = PassSignals::fromTruthRun(run, cfg.hp_cone_area_m2, cfg.vp_cone_area_m2);
  ASSERT_TRUE(s.hasHp() && s.hasSweep() && s.hasVp() && s.hasTrajectory());
  const auto m = computePaperMetrics(s, s, cfg);
  EXPECT_NEAR(*m.horizontal_cpr_rel_error_pct, 0.0, 1e-9);
  EXPECT_NEAR(*m.sweep_force_rel_error_pct, 0.0, 1e-9);
  EXPECT_NEAR(*m.vertical_cpr_correlation_error_pct, 0.0, 1e-9);
  EXPECT_NEAR(*m.trajectory_mean_deviation_pct, 0.0, 1e-9);
  // Steady HP CPR of the analytic run: 400 N / 3.33 cm² = 1.2 MPa (within its fluctuation).
  for (const auto& x : m.metrics) {
    if (x.name == "horizontal_cpr_rel_error") {
      EXPECT_NEAR(x.measured, 400.0 / 3.33e-4, 0.05 * 1.2e6);
    }
  }
}

TEST(PaperMetrics, BadInputGivesClearErrors) {
  PassSignals a = measuredPass(), b;
  EXPECT_THROW(computePaperMetrics(a, b, CompareConfig{}), std::invalid_argument);  // nothing shared
  b = simulatedPass();
  b.hp_cpr_pa.pop_back();
  EXPECT_THROW(computePaperMetrics(a, b, CompareConfig{}), std::invalid_argument);  // lengths
  b = simulatedPass();
  b.hp_cpr_pa[3] = NAN;
  EXPECT_THROW(computePaperMetrics(a, b, CompareConfig{}), std::invalid_argument);
}

TEST(PassSignals, PassRecordGroupsVpByPushPoint) {
  soilbin_twin::core::PassRecord rec;
  rec.source = "test";
  for (int i = 0; i < 40; ++i) {
    soilbin_twin::core::PassRecord::CartSample c;
    c.time_s = i * 0.1;
    c.position_m = i < 20 ? 0.25 : 0.75;
    c.vp_point = (i % 20) < 15 ? (i < 20 ? 0 : 1) : -1;  // last 5 samples of each: lifting
    rec.cart.push_back(c);
    soilbin_twin::core::PassRecord::ForceSample f;
    f.time_s = i * 0.1 + 0.05;
    f.depth_m = (i % 20) * 0.02;
    f.force_n = 10.0 * (i % 20);
    rec.vp.push_back(f);
  }
  const auto s = PassSignals::fromPassRecord(rec, 3.33e-4, 1.0e-4);
  ASSERT_EQ(s.vp.size(), 2u);
  EXPECT_EQ(s.vp[0].depth_m.size(), 15u);
  EXPECT_DOUBLE_EQ(s.vp[1].x_m, 0.75);
  EXPECT_NEAR(s.vp[0].cpr_pa[2], 20.0 / 1.0e-4, 1e-6);  // force / VP area when resistance is 0
}

TEST(PassSignals, TrajectoryTimesMapToCartPosition) {
  soilbin_twin::core::PassRecord rec;
  rec.source = "test";
  for (int i = 0; i <= 10; ++i) {
    soilbin_twin::core::PassRecord::CartSample c;
    c.time_s = 100.0 + i;
    c.position_m = 0.5 * i;  // 0.5 m/s
    rec.cart.push_back(c);
  }
  PassSignals s;
  s.setTrajectory(rec, {100.0, 102.5, 120.0}, {{1, 0, 0}, {1.1, 0, 0}, {1.2, 0, 0}});
  ASSERT_EQ(s.sensor_cart_x_m.size(), 3u);
  EXPECT_DOUBLE_EQ(s.sensor_cart_x_m[0], 0.0);
  EXPECT_DOUBLE_EQ(s.sensor_cart_x_m[1], 1.25);
  EXPECT_DOUBLE_EQ(s.sensor_cart_x_m[2], 5.0);  // held after the last cart sample
  EXPECT_THROW(s.setTrajectory(rec, {100.0}, {}), std::invalid_argument);
}
