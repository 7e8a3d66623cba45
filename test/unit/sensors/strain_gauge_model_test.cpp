// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include "soilbin_twin/sensors/strain_gauge_model.h"

namespace soilbin_twin::sensors {
namespace {

StrainGaugeConfig config(double noise = 0.0) {
  StrainGaugeConfig c;
  c.gain_n_per_count = 1e-3;
  c.offset_counts = 12000;
  c.adc_bits = 24;
  c.noise_std_n = noise;
  return c;
}

TEST(StrainGaugeModel, RoundTripWithinHalfACount) {
  StrainGaugeModel g(config(), 1);
  for (double f : {-250.0, 0.0, 0.0004, 399.9, 4000.0}) {
    const auto r = g.toSI(g.measure(f));
    EXPECT_NEAR(r.force_n, f, 0.5e-3 + 1e-12) << f;
    EXPECT_FALSE(r.saturated);
  }
}

TEST(StrainGaugeModel, TareRemovesTheZeroLoadReading) {
  StrainGaugeModel g(config(0.5), 2);
  std::vector<int32_t> at_rest;
  for (int k = 0; k < 400; ++k) at_rest.push_back(g.measure(7.0));  // preload before the pass
  g.tare(at_rest);
  EXPECT_NEAR(g.tareN(), 7.0, 0.1);
  double sum = 0;
  for (int k = 0; k < 400; ++k) sum += g.toSI(g.measure(107.0)).force_n;
  EXPECT_NEAR(sum / 400, 100.0, 0.1);
  EXPECT_THROW(g.tare({}), std::invalid_argument);
}

TEST(StrainGaugeModel, AdcLimitsSaturate) {
  StrainGaugeConfig c = config();
  c.adc_bits = 16;  // +-32768 counts = +-32.8 N around the offset... offset must fit
  c.offset_counts = 0;
  StrainGaugeModel g(c, 3);
  EXPECT_TRUE(g.toSI(g.measure(1000.0)).saturated);
  EXPECT_TRUE(g.toSI(g.measure(-1000.0)).saturated);
  EXPECT_TRUE(g.toSI(g.measure(std::nan(""))).saturated);
  EXPECT_FALSE(g.toSI(g.measure(10.0)).saturated);
}

TEST(StrainGaugeConfig, InvalidCalibrationIsRejectedWithTheKey) {
  auto n = core::ConfigNode::loadString("g: {gain_n_per_count: 0.0, offset_counts: 0}\n", "gauges.yaml");
  try {
    StrainGaugeConfig::load(n.child("g"));
    FAIL() << "zero gain accepted";
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("g.gain_n_per_count"), std::string::npos) << e.what();
  }
  auto off = core::ConfigNode::loadString("g: {gain_n_per_count: 1.0, offset_counts: 1.0e+9, adc_bits: 16}\n", "gauges.yaml");
  EXPECT_THROW(StrainGaugeConfig::load(off.child("g")), core::ConfigError);
}

}  // namespace
}  // namespace soilbin_twin::sensors
