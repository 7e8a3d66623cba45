// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "soilbin_twin/compare/compare_config.h"
#include "soilbin_twin/core/yaml_config.h"
#include "soilbin_twin/dem/scene_config.h"
#include "soilbin_twin/twin/twin_config.h"
#include "soilbin_twin/twin/twin_replay.h"

namespace soilbin_twin::twin {
namespace {
namespace fs = std::filesystem;

TEST(TwinConfig, ShippedScenariosLoadAndTheirScenesToo) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(fs::path(SOILBIN_SOURCE_DIR) / "config/twin")) {
    const std::string name = e.path().filename().string();
    if (name.find("scene") != std::string::npos) continue;  // DEM scenes: loaded below through their scenario
    if (name.rfind("pass_set_", 0) == 0) continue;  // pass sets: twin_pass_set_test
    if (name.rfind("compare_", 0) == 0) {                    // comparison windows of a scenario
      EXPECT_NO_THROW(compare::CompareConfig::loadFile(e.path().string())) << name;
      continue;
    }
    const auto c = TwinConfig::loadFile(e.path().string());
    EXPECT_NO_THROW(dem::loadSceneConfig(c.scene_file)) << name;
    EXPECT_FALSE(c.measured_meshes.empty());
    ++n;
  }
  EXPECT_GE(n, 1);
}

TEST(TwinConfig, InvalidFixturesNameTheKey) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(fs::path(SOILBIN_SOURCE_DIR) / "test/data/twin")) {
    if (e.path().filename().string().rfind("twin_invalid_", 0) != 0) continue;
    std::ifstream in(e.path());
    std::string first;
    std::getline(in, first);
    const std::string expect = first.substr(10);
    try {
      TwinConfig::loadFile(e.path().string());
      ADD_FAILURE() << e.path() << " accepted";
    } catch (const core::ConfigError& err) {
      EXPECT_NE(std::string(err.what()).find(expect), std::string::npos) << err.what();
    }
    ++n;
  }
  EXPECT_EQ(n, 4);
}

core::PassRecord syntheticPass(const std::string& tool, double to_x_m) {
  core::PassRecord p;
  p.source = "synthetic";
  p.events.push_back({0.0, 0, 1, tool, "", 0.5, to_x_m, 0.25});
  for (double t = 0; t <= to_x_m / 0.5 + 1e-9; t += 0.01) p.cart.push_back({t, 0.5 * t, 0.5, 0.25, 0.0, -1});
  p.events.push_back({to_x_m / 0.5, 1, 1, tool, "end_of_section", 0.5, to_x_m, 0.25});
  return p;
}

TEST(TwinReplay, BadPassesAreRefusedWithTheReason) {
  const auto c = TwinConfig::loadFile(std::string(SOILBIN_SOURCE_DIR) + "/config/twin/hp_small.yaml");
  const auto scene = dem::loadSceneConfig(c.scene_file);
  auto message = [&](const core::PassRecord& p) -> std::string {
    try {
      TwinReplay r(c, p, scene);
    } catch (const std::exception& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(message(syntheticPass("vp", 3.0)).find("used tool 'vp'"), std::string::npos);
  EXPECT_NE(message(syntheticPass("hp", 1.0)).find("does not cross the DEM box"), std::string::npos);
  core::PassRecord no_end = syntheticPass("hp", 3.0);
  no_end.events.pop_back();
  EXPECT_NE(message(no_end).find("no complete pass"), std::string::npos);
  EXPECT_EQ(message(syntheticPass("hp_sweep", 3.0)), "");
}

}  // namespace
}  // namespace soilbin_twin::twin
