// SPDX-License-Identifier: MIT
// The active region of a twin scenario (twin.active_region, issue 14): what it refuses, and
// its accuracy check. On a bed small enough for a full run (test/data/twin/region/, 0.5 m
// long), the replay with the region agrees with the full replay: the mean HP cone force and
// the mean sweep draught within the bed-to-bed scatter of the full run, the sensor's end
// position within 10 mm.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <vector>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "soilbin_twin/core/yaml_config.h"
#include "soilbin_twin/dem/scene_config.h"
#include "soilbin_twin/twin/twin_config.h"
#include "soilbin_twin/twin/twin_replay.h"
#include "twin_test_passes.h"

namespace soilbin_twin::twin {
namespace {
namespace fs = std::filesystem;

std::string regionFile(const std::string& name) {
  return (fs::path(SOILBIN_SOURCE_DIR) / "test/data/twin/region" / name).string();
}

// A copy of a scenario of test/data/twin/region/ with `from` replaced by `to`, in /tmp, its
// relative paths made absolute.
std::string editedScenario(const std::string& name, const std::string& from, const std::string& to) {
  std::ifstream in(regionFile(name));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto replace = [&](const std::string& a, const std::string& b) {
    const auto at = text.find(a);
    EXPECT_NE(at, std::string::npos) << a;
    if (at != std::string::npos) text.replace(at, a.size(), b);
  };
  replace(from, to);
  replace("scene_file: region_scene.yaml", "scene_file: " + regionFile("region_scene.yaml"));
  for (std::string::size_type at; (at = text.find("../../../../config/")) != std::string::npos;)
    text.replace(at, 12, std::string(SOILBIN_SOURCE_DIR) + "/");
  const std::string out = "/tmp/twin_active_region_" + std::to_string(::getpid()) + "_" + name;
  std::ofstream(out) << text;
  return out;
}

std::string refusal(const TwinConfig& c, const core::PassRecord& pass) {
  try {
    TwinReplay r(c, pass, dem::loadSceneConfig(c.scene_file));
    r.prepare();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "accepted";
}

TEST(TwinActiveRegion, KeysAreReadAndBadValuesNamed) {
  const auto c = TwinConfig::loadFile(regionFile("region_hp.yaml"));
  EXPECT_TRUE(c.active_region.enabled);
  EXPECT_DOUBLE_EQ(c.active_region.behind_m, 0.34);
  EXPECT_DOUBLE_EQ(c.active_region.refreeze_below_speed_mps, 0.01);
  EXPECT_FALSE(TwinConfig::loadFile(regionFile("../tiny/tiny_hp.yaml")).active_region.enabled);
  const std::string bad = editedScenario("region_hp.yaml", "ahead_m: 0.12", "ahead_m: -0.1");
  try {
    TwinConfig::loadFile(bad);
    ADD_FAILURE() << "ahead_m -0.1 accepted";
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("active_region.ahead_m"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("(0, 10]"), std::string::npos) << e.what();
  }
  fs::remove(bad);
  const std::string unknown = editedScenario("region_hp.yaml", "below_m: 0.04", "below_m: 0.04\n    behind_tool_m: 0.3");
  EXPECT_THROW(TwinConfig::loadFile(unknown), core::ConfigError);
  fs::remove(unknown);
}

TEST(TwinActiveRegion, ARegionThatCutsTheToolOrCoversTheBedIsRefused) {
  const auto pass = test::horizontalPass("hp", 1.6);
  // The HP body reaches 0.328 m behind the cone tip: 0.2 m leaves its shank in frozen soil.
  const std::string short_behind = editedScenario("region_hp.yaml", "behind_m: 0.34", "behind_m: 0.2");
  std::string msg = refusal(TwinConfig::loadFile(short_behind), pass);
  fs::remove(short_behind);
  EXPECT_NE(msg.find("twin.active_region.behind_m = 0.2"), std::string::npos) << msg;
  EXPECT_NE(msg.find("hp_body.stl"), std::string::npos) << msg;
  EXPECT_NE(msg.find("0.328 m behind the tool tip"), std::string::npos) << msg;
  EXPECT_NE(msg.find("behind_m >= 0.335 "), std::string::npos) << msg;
  // The small sweep is 0.08 m wide: a region 0.06 m wide does not hold it.
  const std::string narrow = editedScenario("region_sweep.yaml", "half_width_m: 0.06", "half_width_m: 0.03");
  msg = refusal(TwinConfig::loadFile(narrow), test::horizontalPass("sweep", 1.6));
  fs::remove(narrow);
  EXPECT_NE(msg.find("half_width_m = 0.03"), std::string::npos) << msg;
  EXPECT_NE(msg.find("sweep_small.stl"), std::string::npos) << msg;
  EXPECT_NE(msg.find("0.080 m wide"), std::string::npos) << msg;
  // A region as long and as wide as the bed: the bed is too small for the approximation.
  const std::string covers = editedScenario("region_sweep.yaml", "ahead_m: 0.2", "ahead_m: 0.4");
  msg = refusal(TwinConfig::loadFile(covers), test::horizontalPass("sweep", 1.6));
  fs::remove(covers);
  EXPECT_NE(msg.find("covers the whole 0.5 x 0.12 m bed"), std::string::npos) << msg;
  EXPECT_NE(msg.find("region_scene.yaml"), std::string::npos) << msg;
}

// ---- the accuracy check --------------------------------------------------------------
struct ReplaySummary {
  double mean_force_n = 0.0;       // over box x 0.12 .. 0.35 m of tool travel
  Eigen::Vector3d sensor_end_m = Eigen::Vector3d::Zero(), sensor_start_m = Eigen::Vector3d::Zero();
  double mean_active_spheres = 0.0, spheres = 0.0;
};

ReplaySummary replay(const std::string& scenario, bool with_region, std::optional<uint64_t> bed_seed = {},
                     std::optional<TwinActiveRegion> region = {}, std::optional<int> threads = {},
                     double replay_time_step_s = 0.0) {
  TwinConfig c = TwinConfig::loadFile(regionFile(scenario));
  c.replay_time_step_s = replay_time_step_s;
  if (region) c.active_region = *region;
  c.active_region.enabled = with_region;
  TwinModel model;
  model.bed_seed = bed_seed;
  model.threads = threads;
  const auto run = replayPass(c, test::horizontalPass(c.tool, 1.6), {}, 5.0, model);
  const std::string column = c.tool == "hp" ? "hp_cone_force_n" : "sweep_force_n";
  ReplaySummary s;
  int n = 0;
  for (size_t k = 0; k < run.x().size(); ++k) {
    const double box_x = run.x()[k] - c.box_start_bin_x_m;
    if (box_x < 0.12 || box_x > 0.35) continue;
    s.mean_force_n += run.column(column)[k];
    ++n;
  }
  s.mean_force_n /= std::max(1, n);
  if (run.hasSensor()) {
    s.sensor_start_m = run.sensorPosition(run.x().front());
    s.sensor_end_m = run.sensorPosition(run.x().back());
  }
  s.mean_active_spheres = run.metadata.at("mean_active_spheres");
  s.spheres = run.metadata.at("simulated_spheres");
  return s;
}

// The check compares ensembles, not single runs: one run of this small bed is one
// realisation of a chaotic granular flow. The same full replay at 1 and at 2 threads (sums
// in another order) gave a mean HP cone force of 110.9 and 190.2 N and sensor end positions
// 27.8 mm apart (DISABLED_ThreadCountFloor, 2026-12-24), so no approximation can be held to
// 10 mm on one run here. Over the beds kBeds, the region's mean force must lie within the
// bed-to-bed scatter of one run (the sample standard deviations of the full and of the
// region's replays, pooled: three beds each give a rough estimate), and its mean
// sensor end position within 10 mm of theirs or within their spread (the rms distance of
// the full runs' end positions from their mean), whichever is larger.
const std::vector<uint64_t> kBeds = {1401, 1402, 1403};

struct Ensemble {
  std::vector<double> force_n;
  double mean_force_n = 0.0, force_scatter_n = 0.0;
  Eigen::Vector3d mean_sensor_end_m = Eigen::Vector3d::Zero();
  double sensor_end_spread_m = 0.0, mean_sensor_travel_m = 0.0, active_share = 0.0;
};

// (memoised: the full replays serve two checks)
Ensemble ensemble(const std::string& scenario, bool with_region, double replay_time_step_s = 0.0) {
  static std::map<std::string, Ensemble> done;
  const std::string key = scenario + (with_region ? " region " : " full ") + std::to_string(replay_time_step_s);
  if (done.count(key)) return done[key];
  std::vector<ReplaySummary> runs;
  for (uint64_t bed : kBeds) runs.push_back(replay(scenario, with_region, bed, {}, {}, replay_time_step_s));
  Ensemble e;
  const double n = static_cast<double>(runs.size());
  for (const auto& r : runs) {
    e.force_n.push_back(r.mean_force_n);
    e.mean_force_n += r.mean_force_n / n;
    e.mean_sensor_end_m += r.sensor_end_m / n;
    e.mean_sensor_travel_m += (r.sensor_end_m - r.sensor_start_m).norm() / n;
    e.active_share += r.mean_active_spheres / r.spheres / n;
  }
  for (const auto& r : runs) {
    e.force_scatter_n += std::pow(r.mean_force_n - e.mean_force_n, 2) / (n - 1);
    e.sensor_end_spread_m += (r.sensor_end_m - e.mean_sensor_end_m).squaredNorm() / n;
  }
  e.force_scatter_n = std::sqrt(e.force_scatter_n);
  e.sensor_end_spread_m = std::sqrt(e.sensor_end_spread_m);
  return done[key] = e;
}

double pooledScatter(const Ensemble& a, const Ensemble& b) {
  return std::sqrt((a.force_scatter_n * a.force_scatter_n + b.force_scatter_n * b.force_scatter_n) / 2);
}

std::string list(const std::vector<double>& v) {
  std::string s;
  char one[32];
  for (double x : v) {
    std::snprintf(one, sizeof(one), "%s%.1f", s.empty() ? "" : ", ", x);
    s += one;
  }
  return s;
}

void print(const char* what, const Ensemble& full, const Ensemble& active) {
  std::printf("%s over %zu beds: full %.2f N (%s; scatter %.2f N), with the region %.2f N (%s; scatter %.2f N), pooled "
              "scatter %.2f N; sensor travel %.1f / %.1f mm, mean end positions %.1f mm apart (full runs' spread %.1f mm); "
              "%.0f %% of the spheres active on average\n",
              what, kBeds.size(), full.mean_force_n, list(full.force_n).c_str(), full.force_scatter_n, active.mean_force_n,
              list(active.force_n).c_str(), active.force_scatter_n, pooledScatter(full, active),
              1e3 * full.mean_sensor_travel_m, 1e3 * active.mean_sensor_travel_m,
              1e3 * (active.mean_sensor_end_m - full.mean_sensor_end_m).norm(), 1e3 * full.sensor_end_spread_m,
              100.0 * active.active_share);
}

TEST(TwinActiveRegionAccuracy, HpPassWithTheSensorAgreesWithTheFullReplay) {
  const Ensemble full = ensemble("region_hp.yaml", false), active = ensemble("region_hp.yaml", true);
  print("HP", full, active);
  EXPECT_NEAR(active.mean_force_n, full.mean_force_n, pooledScatter(full, active));
  EXPECT_GT(full.mean_sensor_travel_m, 0.02);  // the sensor is carried by the soil
  EXPECT_LT((active.mean_sensor_end_m - full.mean_sensor_end_m).norm(), std::max(0.010, full.sensor_end_spread_m));
  EXPECT_LT(active.active_share, 0.9);  // the region does freeze a share
  EXPECT_DOUBLE_EQ(full.active_share, 1.0);
}

TEST(TwinActiveRegionAccuracy, SweepDraughtAgreesWithTheFullReplay) {
  const Ensemble full = ensemble("region_sweep.yaml", false), active = ensemble("region_sweep.yaml", true);
  print("sweep", full, active);
  EXPECT_NEAR(active.mean_force_n, full.mean_force_n, pooledScatter(full, active));
  EXPECT_LT(active.active_share, 0.75);
}

// The configuration of bench/paper: the region and a replay step of 1.8e-5 s, about twice the
// scenes' 20 % of the Rayleigh step (9.18e-6 s); the engine's stiffness check still sees 23
// steps per period of the stiffest spring, K2 = K1 / e^2 (docs: README "Replay time step").
constexpr double kFastStepS = 1.8e-5;

TEST(TwinActiveRegionAccuracy, RegionWithTwiceTheStepAgreesWithTheFullReplay) {
  for (const std::string scenario : {"region_hp.yaml", "region_sweep.yaml"}) {
    const Ensemble full = ensemble(scenario, false), fast = ensemble(scenario, true, kFastStepS);
    print((scenario + ", region and 1.8e-5 s").c_str(), full, fast);
    EXPECT_NEAR(fast.mean_force_n, full.mean_force_n, pooledScatter(full, fast)) << scenario;
    if (scenario == "region_hp.yaml") {
      EXPECT_LT((fast.mean_sensor_end_m - full.mean_sensor_end_m).norm(), std::max(0.010, full.sensor_end_spread_m));
    }
  }
}

// The floor of any comparison: the same full replay at 1 and at 2 threads (sums in another
// order, so rounding differs and the granular flow takes another path).
TEST(TwinActiveRegionAccuracy, DISABLED_ThreadCountFloor) {
  for (const std::string scenario : {"region_hp.yaml", "region_sweep.yaml"}) {
    const ReplaySummary one = replay(scenario, false, {}, {}, 1), two = replay(scenario, false, {}, {}, 2);
    std::printf("%s full replay, 1 against 2 threads: force %.2f / %.2f N, sensor end %.1f mm apart (moved %.1f / %.1f mm)\n",
                scenario.c_str(), one.mean_force_n, two.mean_force_n, 1e3 * (one.sensor_end_m - two.sensor_end_m).norm(),
                1e3 * (one.sensor_end_m - one.sensor_start_m).norm(), 1e3 * (two.sensor_end_m - two.sensor_start_m).norm());
  }
}

// How large the region must be (not run by ctest): the force and the sensor's end against the
// full replay for regions reaching further ahead and wider.
TEST(TwinActiveRegionAccuracy, DISABLED_RegionSizeSweep) {
  for (const std::string scenario : {"region_hp.yaml", "region_sweep.yaml"}) {
    const ReplaySummary full = replay(scenario, false);
    TwinActiveRegion r = TwinConfig::loadFile(regionFile(scenario)).active_region;
    for (double ahead : {0.12, 0.2}) {
      for (double half : {0.048, 0.06}) {
        for (double wake : {0.0, 0.02, 0.05}) {
          r.ahead_m = ahead;
          r.half_width_m = half;
          r.wake_neighbor_speed_mps = wake;
          try {
            const ReplaySummary a = replay(scenario, true, {}, r);
            std::printf("%s ahead %.2f half width %.3f wake %.2f: force %.2f N (full %.2f), sensor end %.1f mm from the "
                        "full run's, %.0f of %.0f active\n", scenario.c_str(), ahead, half, wake, a.mean_force_n,
                        full.mean_force_n, 1e3 * (a.sensor_end_m - full.sensor_end_m).norm(), a.mean_active_spheres, a.spheres);
          } catch (const std::exception& e) {
            std::printf("%s ahead %.2f half width %.3f wake %.2f: %s\n", scenario.c_str(), ahead, half, wake, e.what());
          }
          std::fflush(stdout);
        }
      }
    }
  }
}

}  // namespace
}  // namespace soilbin_twin::twin
