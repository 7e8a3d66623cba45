// SPDX-License-Identifier: MIT
// Calibrator on analytic functions with a failing region.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "soilbin_twin/compare/calibrator.h"
#include "soilbin_twin/core/yaml_config.h"

using namespace soilbin_twin::compare;

namespace {

std::vector<CalibrationParameter> twoParams() {
  return {{"a", -3.0, 3.0, -2.0}, {"b", -3.0, 3.0, 2.0}};
}

/// Minimum at (1, −0.5); "blows up" (no value) where b > 2.3, i.e. next to the start.
std::optional<double> bowlWithHole(const std::vector<double>& x) {
  if (x[1] > 2.3) return std::nullopt;
  return (x[0] - 1.0) * (x[0] - 1.0) + 2.0 * (x[1] + 0.5) * (x[1] + 0.5);
}

std::string tmpPath(const std::string& name) {
  const std::string p = "/tmp/soilbin_compare_test_" + name;
  std::remove(p.c_str());
  return p;
}

}  // namespace

TEST(Calibrator, FindsMinimumDespiteFailedEvaluations) {
  CalibratorConfig cfg;
  cfg.max_evaluations = 80;
  cfg.xtol_rel = 1e-6;
  Calibrator c(twoParams(), cfg);
  int calls = 0;
  const auto r = c.run([&](const std::vector<double>& x) {
    ++calls;
    return bowlWithHole(x);
  });
  ASSERT_TRUE(r.found);
  EXPECT_NEAR(r.best_x[0], 1.0, 1e-2);
  EXPECT_NEAR(r.best_x[1], -0.5, 1e-2);
  EXPECT_GT(r.failed, 0) << "the start's neighbourhood must have hit the failing region";
  EXPECT_EQ(r.objective_calls, calls);
  EXPECT_LE(calls, cfg.max_evaluations);
  EXPECT_EQ(static_cast<int>(r.history.size()), calls);
}

TEST(Calibrator, ExceptionsAndNonFiniteValuesCountAsFailures) {
  CalibratorConfig cfg;
  cfg.algorithm = "LN_NELDERMEAD";
  cfg.max_evaluations = 150;
  cfg.xtol_rel = 1e-6;
  Calibrator c({{"a", -3.0, 3.0, -2.0}, {"b", -3.0, 3.0, 2.0}}, cfg);
  const auto r = c.run([](const std::vector<double>& x) -> std::optional<double> {
    if (x[0] < -2.2) throw std::runtime_error("DEM blew up");
    if (x[1] > 2.2) return NAN;
    return bowlWithHole(x);
  });
  ASSERT_TRUE(r.found);
  EXPECT_NEAR(r.best_x[0], 1.0, 2e-2);
  EXPECT_NEAR(r.best_x[1], -0.5, 2e-2);
  EXPECT_GT(r.failed, 0);
  bool saw_exception = false;
  for (const auto& e : r.history) saw_exception = saw_exception || e.failure.find("DEM blew up") != std::string::npos;
  EXPECT_TRUE(saw_exception);
}

TEST(Calibrator, ResumesFromItsLogWithoutRepeatingEvaluations) {
  const std::string log = tmpPath("calib_log.yaml");
  CalibratorConfig full;
  full.max_evaluations = 40;
  full.xtol_rel = 1e-8;
  // Uninterrupted reference run.
  int ref_calls = 0;
  const auto ref = Calibrator(twoParams(), full).run([&](const std::vector<double>& x) {
    ++ref_calls;
    return bowlWithHole(x);
  });
  // Interrupted after 12 evaluations, then resumed with the full budget.
  CalibratorConfig part = full;
  part.max_evaluations = 12;
  Calibrator first(twoParams(), part);
  first.setLogPath(log);
  int calls1 = 0;
  first.run([&](const std::vector<double>& x) {
    ++calls1;
    return bowlWithHole(x);
  });
  EXPECT_EQ(calls1, 12);
  EXPECT_EQ(first.loadLog(log).size(), 12u);
  Calibrator second(twoParams(), full);
  second.setLogPath(log);
  int calls2 = 0;
  const auto res = second.run([&](const std::vector<double>& x) {
    ++calls2;
    return bowlWithHole(x);
  });
  EXPECT_EQ(res.replayed, 12);
  EXPECT_EQ(calls1 + calls2, ref_calls);
  EXPECT_EQ(res.best_x, ref.best_x);
  EXPECT_DOUBLE_EQ(res.best_value, ref.best_value);
  EXPECT_EQ(second.loadLog(log).size(), static_cast<std::size_t>(ref_calls));
}

TEST(Calibrator, LogOfOtherParametersIsRefused) {
  const std::string log = tmpPath("calib_other.yaml");
  CalibratorConfig few;
  few.max_evaluations = 3;
  Calibrator w(twoParams(), few);
  w.setLogPath(log);
  w.run(bowlWithHole);
  Calibrator b({{"c", 0.0, 1.0, 0.5}, {"b", -3.0, 3.0, 2.0}}, few);
  b.setLogPath(log);
  EXPECT_THROW(b.run(bowlWithHole), soilbin_twin::core::ConfigError);
}

TEST(Calibrator, BadSetupIsRefused) {
  EXPECT_THROW(Calibrator({}, CalibratorConfig{}), std::invalid_argument);
  EXPECT_THROW(Calibrator({{"a", 1.0, 1.0, 1.0}}, CalibratorConfig{}), std::invalid_argument);
  EXPECT_THROW(Calibrator({{"a", 0.0, 1.0, 2.0}}, CalibratorConfig{}), std::invalid_argument);
  CalibratorConfig bad;
  bad.algorithm = "GN_DIRECT";
  bad.max_evaluations = 0;
  EXPECT_EQ(bad.validate().size(), 2u);
  EXPECT_THROW(Calibrator({{"a", 0.0, 1.0, 0.5}}, bad), std::invalid_argument);
}
