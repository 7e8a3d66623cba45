// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "soilbin_twin/core/device_clock_mapper.h"

namespace soilbin_twin::core {
namespace {

// Device clock: offset 1000 s and +40 ppm against the host; 100 Hz samples; transport
// delay 0.5 ms plus exponential jitter (mean 2 ms) and a 60 ms spike every 200 samples.
struct Stream {
  std::mt19937_64 rng{7};
  std::exponential_distribution<double> jitter{1.0 / 2e-3};
  double offset_s = 1000.0, drift = 40e-6;
  int64_t deviceUs(double host_s) const { return std::llround((offset_s + host_s * (1.0 + drift)) * 1e6); }
  double delay(int k) { return 0.5e-3 + jitter(rng) + (k % 200 == 199 ? 0.060 : 0.0); }
};

TEST(DeviceClockMapper, FollowsOffsetAndDriftUnderJitterWithoutJumps) {
  DeviceClockMapper mapper;
  Stream s;
  double worst_error = 0.0, worst_step_error = 0.0, previous_mapped = 0.0;
  for (int k = 0; k < 6000; ++k) {  // 60 s
    const double t_true = 100.0 + 0.01 * k;
    const double mapped = mapper.update(s.deviceUs(t_true), t_true + s.delay(k));
    if (t_true > 103.0) {
      worst_error = std::max(worst_error, std::fabs(mapped - t_true));
      worst_step_error = std::max(worst_step_error, std::fabs((mapped - previous_mapped) - 0.01));
    }
    previous_mapped = mapped;
  }
  EXPECT_LT(worst_error, 1.5e-3);       // the minimum-delay envelope, not the mean delay
  EXPECT_LT(worst_step_error, 1e-4);    // no jumps from jitter or spikes
  EXPECT_EQ(mapper.clockJumps(), 0);
}

TEST(DeviceClockMapper, RestartsAfterAConfirmedClockJump) {
  DeviceClockMapper mapper;
  Stream s;
  for (int k = 0; k < 500; ++k) mapper.update(s.deviceUs(0.01 * k), 0.01 * k + s.delay(k));
  s.offset_s = 5.0;  // DAQ rebooted: its counter starts again near zero
  double last_error = 1e9;
  for (int k = 500; k < 1000; ++k) {
    const double t = 0.01 * k;
    last_error = std::fabs(mapper.update(s.deviceUs(t), t + s.delay(k)) - t);
  }
  EXPECT_EQ(mapper.clockJumps(), 1);
  EXPECT_LT(last_error, 3e-3);
}

TEST(DeviceClockMapper, ARestartedDeviceIsMappedFromItsFirstSampleWithoutAJump) {
  DeviceClockMapper mapper;
  Stream s;
  for (int k = 0; k < 500; ++k) mapper.update(s.deviceUs(0.01 * k), 0.01 * k + s.delay(k));
  s.offset_s = 5.0;  // the DAQ restarted, and said so (a new boot id)
  mapper.restart();
  const double t = 5.0;
  EXPECT_NEAR(mapper.update(s.deviceUs(t), t + 1e-3), t, 2e-3);  // no samples held back
  EXPECT_EQ(mapper.clockJumps(), 0);
}

TEST(DeviceClockMapper, SingleOutlierIsNotAJump) {
  DeviceClockMapper mapper;
  Stream s;
  for (int k = 0; k < 400; ++k) {
    const double t = 0.01 * k;
    const double delay = k == 300 ? 2.0 : s.delay(k);  // one sample stuck in a buffer for 2 s
    mapper.update(s.deviceUs(t), t + delay);
  }
  EXPECT_EQ(mapper.clockJumps(), 0);
  EXPECT_NEAR(mapper.map(s.deviceUs(4.0)), 4.0, 2e-3);
}

TEST(ClockMapperConfig, RejectsNonPositiveSettings) {
  ClockMapperConfig c;
  c.max_slew = 0.0;
  EXPECT_FALSE(c.validate().empty());
  EXPECT_THROW(DeviceClockMapper{c}, ConfigError);
}

}  // namespace
}  // namespace soilbin_twin::core
