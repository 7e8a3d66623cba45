// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "soilbin_twin/drivers/daq_config.h"

namespace soilbin_twin::drivers {
namespace {

std::string path(const std::string& rel) { return std::string(SOILBIN_SOURCE_DIR) + "/" + rel; }

TEST(DaqConfig, ShippedFileLoadsWithThePapersValues) {
  const auto c = DaqConfig::loadFile(path("config/daq.yaml"));
  EXPECT_DOUBLE_EQ(c.gauge_rate_hz, 100.0);
  EXPECT_DOUBLE_EQ(c.imu.rate_hz, 150.0);
  EXPECT_DOUBLE_EQ(c.imu.accel_range_mps2, 19.62);
  EXPECT_DOUBLE_EQ(c.projected_area_m2[kHpCone], 3.33e-4);
  EXPECT_DOUBLE_EQ(c.cart.speed_std_mps, 0.043);
  EXPECT_FALSE(c.imu.mag_enabled);
}

TEST(DaqConfig, MinimalFixtureUsesDefaults) {
  const auto c = DaqConfig::loadFile(path("test/data/config/daq_minimal.yaml"));
  EXPECT_DOUBLE_EQ(c.imu.rate_hz, 150.0);
  EXPECT_DOUBLE_EQ(c.cart.max_speed_mps, 1.0);
}

TEST(DaqConfig, EveryInvalidFixtureIsRejectedNamingTheKey) {
  // Each test/data/config/daq_invalid_*.yaml starts with a comment "# expect: <text>".
  int checked = 0;
  for (const auto& e : std::filesystem::directory_iterator(path("test/data/config"))) {
    const std::string name = e.path().filename().string();
    if (name.rfind("daq_invalid_", 0) != 0) continue;
    std::ifstream in(e.path());
    std::string first;
    std::getline(in, first);
    ASSERT_EQ(first.rfind("# expect: ", 0), 0u) << name;
    const std::string expect = first.substr(10);
    try {
      DaqConfig::loadFile(e.path().string());
      ADD_FAILURE() << name << " was accepted";
    } catch (const core::ConfigError& err) {
      EXPECT_NE(std::string(err.what()).find(expect), std::string::npos) << name << ": " << err.what();
      EXPECT_NE(std::string(err.what()).find(name), std::string::npos) << err.what();
    }
    ++checked;
  }
  EXPECT_GE(checked, 4);
}

}  // namespace
}  // namespace soilbin_twin::drivers
