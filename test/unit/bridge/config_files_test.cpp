// SPDX-License-Identifier: MIT
// Every shipped file in config/ loads and validates with its loader (cartographer_ros
// style), and the node-config fixtures fail with the key named.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <map>

#include "soilbin_twin/bridge/params.h"
#include "soilbin_twin/core/truth_run.h"
#include "soilbin_twin/drivers/daq_config.h"

namespace soilbin_twin {
namespace {
namespace fs = std::filesystem;

const fs::path kConfig = fs::path(SOILBIN_SOURCE_DIR) / "config";

TEST(ConfigFiles, EveryShippedFileLoads) {
  const std::map<std::string, std::function<void(const std::string&)>> loaders = {
      {"daq.yaml", [](const std::string& p) { drivers::DaqConfig::loadFile(p); }},
      {"gauge_driver.yaml", [](const std::string& p) { bridge::GaugeDriverParams::loadFile(p); }},
      {"imu_driver.yaml", [](const std::string& p) { bridge::ImuDriverParams::loadFile(p); }},
      {"cart_driver.yaml", [](const std::string& p) { bridge::CartDriverParams::loadFile(p); }},
  };
  int loaded = 0;
  for (const auto& e : fs::recursive_directory_iterator(kConfig)) {
    if (e.path().extension() != ".yaml") continue;
    const auto rel = fs::relative(e.path(), kConfig).string();
    if (rel.rfind("truth/", 0) == 0) {
      EXPECT_NO_THROW(core::TruthRun::load(e.path().string())) << rel;
      ++loaded;
      continue;
    }
    auto it = loaders.find(rel);
    if (it == loaders.end()) continue;  // other areas test their own files (dem/, fusion.yaml)
    EXPECT_NO_THROW(it->second(e.path().string())) << rel;
    ++loaded;
  }
  EXPECT_GE(loaded, 5);
}

TEST(ConfigFiles, NodeConfigErrorsNameFileAndKey) {
  const fs::path dir = fs::path(SOILBIN_SOURCE_DIR) / "test/data/config";
  auto message = [](const std::function<void()>& f) -> std::string {
    try {
      f();
    } catch (const core::ConfigError& e) {
      return e.what();
    }
    return "";
  };
  const auto gauge = message([&] { bridge::GaugeDriverParams::loadFile((dir / "gauge_driver_invalid.yaml").string()); });
  EXPECT_NE(gauge.find("gauge_driver.tare_window_s"), std::string::npos) << gauge;
  EXPECT_NE(gauge.find("gauge_driver_invalid.yaml"), std::string::npos) << gauge;
  const auto cart = message([&] { bridge::CartDriverParams::loadFile((dir / "cart_driver_invalid.yaml").string()); });
  EXPECT_NE(cart.find("cart_driver.sweep_offset_m"), std::string::npos) << cart;
  const auto imu = message([&] { bridge::ImuDriverParams::loadFile((dir / "imu_driver_invalid.yaml").string()); });
  EXPECT_NE(imu.find("imu_driver.gyro_variance_diagonal_rad2_per_s2"), std::string::npos) << imu;
  EXPECT_NO_THROW(bridge::GaugeDriverParams::loadFile((dir / "gauge_driver_minimal.yaml").string()));
}

}  // namespace
}  // namespace soilbin_twin
