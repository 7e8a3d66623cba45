// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <cmath>

#include "soilbin_twin/compare/curve_math.h"
#include "soilbin_twin/compare/resolved_residuals.h"

using namespace soilbin_twin::compare;
using Eigen::Vector3d;

namespace {

double value(const ResolvedResiduals& r, const std::string& name) {
  const ResidualLayout layout(CompareConfig{});
  const std::size_t i = layout.index(name);
  EXPECT_TRUE(r.residual.valid[i]) << name;
  return r.residual.value[static_cast<Eigen::Index>(i)];
}

void addPass(PassSignals& m, PassSignals& s) {
  for (int i = 0; i <= 30; ++i) {
    m.hp_x_m.push_back(i / 10.0);
    m.hp_cpr_pa.push_back(1.0e6);
    s.hp_x_m.push_back(i / 10.0);
    s.hp_cpr_pa.push_back(i < 5 ? 1.2e6 : (i < 20 ? 1.1e6 : 1.5e6));
    m.sweep_x_m.push_back(i / 10.0);
    m.sweep_force_n.push_back(500.0);
    s.sweep_x_m.push_back(i / 10.0);
    s.sweep_force_n.push_back(400.0);
  }
}

/// Measured sensor: at rest to x = 1.0, dips forward-down to 1.2, pushed forward-up to
/// 1.8, carried forward and sideways to 2.2, settles down to 2.6, then rests.
Vector3d measuredSensor(double x) {
  const Vector3d p0(1.5, 0.0, -0.2);
  auto lerp = [](double a, double b, double t) { return a + (b - a) * std::clamp(t, 0.0, 1.0); };
  Vector3d d = Vector3d::Zero();
  if (x > 1.0) d = Vector3d(lerp(0, 0.05, (x - 1.0) / 0.2), 0, lerp(0, -0.02, (x - 1.0) / 0.2));
  if (x > 1.2) d = Vector3d(lerp(0.05, 0.40, (x - 1.2) / 0.6), 0, lerp(-0.02, 0.08, (x - 1.2) / 0.6));
  if (x > 1.8) d = Vector3d(lerp(0.40, 0.60, (x - 1.8) / 0.4), lerp(0, 0.05, (x - 1.8) / 0.4), 0.08);
  if (x > 2.2) d = Vector3d(0.60, 0.05, lerp(0.08, 0.05, (x - 2.2) / 0.4));
  return p0 + d;
}

}  // namespace

TEST(ResidualLayout, FixedOrderAndSize) {
  const ResidualLayout l(CompareConfig{});
  EXPECT_EQ(l.size(), 9u + 9u + 4u + 12u);
  EXPECT_EQ(l.names().front(), "hp_cpr/ramp");
  EXPECT_EQ(l.index("hp_cpr/bin_05"), 8u);
  EXPECT_EQ(l.index("sweep/ramp"), 9u);
  EXPECT_EQ(l.index("vp_cpr/band_00"), 18u);
  EXPECT_EQ(l.index("trajectory/approach/x"), 22u);
  EXPECT_EQ(l.names().back(), "trajectory/fall_back/z");
  EXPECT_THROW(l.index("nope"), std::out_of_range);
}

TEST(ResolvedResiduals, PassWindowsAndBinsHandValues) {
  PassSignals m, s;
  addPass(m, s);
  const auto r = resolveResiduals(m, s, CompareConfig{});
  EXPECT_NEAR(value(r, "hp_cpr/ramp"), 0.2, 1e-12);
  EXPECT_NEAR(value(r, "hp_cpr/steady"), 0.1, 1e-12);
  EXPECT_NEAR(value(r, "hp_cpr/end_wall"), 0.5, 1e-12);
  const double bins[6] = {0.2, 0.1, 0.1, 0.1, 0.5, 0.5};
  for (int b = 0; b < 6; ++b)
    EXPECT_NEAR(value(r, "hp_cpr/bin_0" + std::to_string(b)), bins[b], 1e-12) << b;
  EXPECT_NEAR(value(r, "sweep/steady"), -0.2, 1e-12);
  // No VP, no trajectory: those components are invalid.
  const ResidualLayout l(CompareConfig{});
  EXPECT_FALSE(r.residual.valid[l.index("vp_cpr/band_00")]);
  EXPECT_FALSE(r.residual.valid[l.index("trajectory/push/z")]);
  // Metrics: error in % of the measured steady mean.
  for (const auto& x : r.metrics)
    if (x.name == "hp_cpr/end_wall") {
      EXPECT_NEAR(x.error, 50.0, 1e-9);
    }
}

TEST(ResolvedResiduals, DepthBandsHandValues) {
  PassSignals m, s;
  for (int k = 0; k < 2; ++k) {
    PassSignals::VpCurve c;
    for (int i = 0; i <= 45; ++i) c.depth_m.push_back(i / 100.0);
    for (double d : c.depth_m) c.cpr_pa.push_back(1.0e5 + 2.0e6 * d);
    m.vp.push_back(c);
    for (auto& v : c.cpr_pa) v += 1.0e5;
    s.vp.push_back(c);
  }
  const auto r = resolveResiduals(m, s, CompareConfig{});
  // Scale: measured mean CPR over the grid 0.02..0.40 m = 1e5 + 2e6 * 0.21.
  const double expect = 1.0e5 / (1.0e5 + 2.0e6 * 0.21);
  for (int b = 0; b < 4; ++b) EXPECT_NEAR(value(r, "vp_cpr/band_0" + std::to_string(b)), expect, 1e-9);
}

TEST(ResolvedResiduals, TrajectoryPhasesFromTheMeasuredPath) {
  PassSignals m, s;
  for (int i = 0; i <= 600; ++i) {
    const double x = i * 0.005;
    m.sensor_cart_x_m.push_back(x);
    m.sensor_position_m.push_back(measuredSensor(x));
    s.sensor_cart_x_m.push_back(x);
    Vector3d p = measuredSensor(x) + Vector3d(0.01, 0.0, 0.0);  // 1 cm ahead everywhere
    if (x >= 1.3 && x <= 1.7) p.z() += 0.02;                    // higher during the push only
    s.sensor_position_m.push_back(p);
  }
  const auto r = resolveResiduals(m, s, CompareConfig{});
  EXPECT_NEAR(r.phases.approach_end_m, 1.2, 0.006);
  EXPECT_NEAR(r.phases.push_end_m, 1.8, 0.006);
  EXPECT_GT(r.phases.side_end_m, 1.8);
  EXPECT_LT(r.phases.side_end_m, 2.2);
  std::vector<Vector3d> grid_path;
  for (int i = 0; i <= 600; ++i) grid_path.push_back(measuredSensor(i * 0.005));
  const double L = pathLength(grid_path);
  for (const auto* ph : {"approach", "push", "side", "fall_back"}) {
    // the constant 1 cm is where the sensor was placed, not how it moved: displacements
    // from each path's start are compared
    EXPECT_NEAR(value(r, std::string("trajectory/") + ph + "/x"), 0.0, 1e-12) << ph;
    EXPECT_NEAR(value(r, std::string("trajectory/") + ph + "/y"), 0.0, 1e-12) << ph;
  }
  EXPECT_GT(value(r, "trajectory/push/z"), 0.01 / L);
  EXPECT_NEAR(value(r, "trajectory/approach/z"), 0.0, 1e-12);
  EXPECT_NEAR(value(r, "trajectory/side/z"), 0.0, 1e-12);
  EXPECT_NEAR(value(r, "trajectory/fall_back/z"), 0.0, 1e-12);
}

TEST(ResolvedResiduals, SensorThatNeverMovesIsAllApproach) {
  PassSignals m, s;
  for (int i = 0; i <= 10; ++i) {
    m.sensor_cart_x_m.push_back(i * 0.1);
    m.sensor_position_m.push_back(Vector3d(1.0, 0.0, -0.2 + 1e-4 * i));
    s.sensor_cart_x_m.push_back(i * 0.1);
    s.sensor_position_m.push_back(Vector3d(1.0, 0.0, -0.2));
  }
  CompareConfig cfg;
  cfg.trajectory.grid_step_m = 0.1;
  const auto r = resolveResiduals(m, s, cfg);
  const ResidualLayout l(cfg);
  EXPECT_TRUE(r.residual.valid[l.index("trajectory/approach/z")]);
  EXPECT_FALSE(r.residual.valid[l.index("trajectory/push/z")]);
}
