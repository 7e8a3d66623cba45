// SPDX-License-Identifier: MIT
// The twin node's core functions without a ROS master: what a pass must hold (bags without
// /run/events, /cart/state or the gauge; a pass without START/END), a scenario that does
// not fit the pass or the bed, the comparison metrics while the replay covers the pass
// (too little overlap must not throw) and the error history of a model ledger.
#include <gtest/gtest.h>

#include <rosbag/bag.h>
#include <soilbin_twin/CartState.h>
#include <soilbin_twin/PenetrationResistance.h>
#include <soilbin_twin/RunEvent.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "soilbin_twin/bridge/twin_node.h"
#include "soilbin_twin/dem/scene_config.h"

namespace soilbin_twin::bridge {
namespace {
namespace fs = std::filesystem;

fs::path tempDir() {
  const fs::path d = fs::temp_directory_path() / ("soilbin_twin_core_test_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

/// Throws as `f` must, with every fragment of `what` in the message.
template <class F>
void expectError(F f, const std::vector<std::string>& what) {
  try {
    f();
    ADD_FAILURE() << "no exception; expected one naming " << what.front();
  } catch (const std::exception& e) {
    for (const auto& w : what) EXPECT_NE(std::string(e.what()).find(w), std::string::npos) << e.what();
  }
}

/// An HP pass like twin_rviz_test's: START at 100 s, cart from x = 0 at 0.5 m/s to 1.7 m,
/// cone force 30 N while moving, END at 106.5 s.
core::PassRecord hpPass() {
  core::PassRecord r;
  r.source = "test pass";
  r.events.push_back({100.0, RunEvent::START, 1, "hp", "", 0.5, 1.7, 0.25});
  for (int k = 0; k <= 650; ++k) {
    const double t = k * 0.01, x = 0.5 * std::clamp(t - 1.0, 0.0, 3.4);
    r.cart.push_back({100.0 + t, x, 0.0, 0.25, 0.0, -1});
    r.hp_cone.push_back({100.0 + t, 30.0, 0.25, x, 30.0 / 3.33e-4, true});
  }
  r.events.push_back({106.5, RunEvent::END, 1, "hp", "end_of_section", 0.5, 1.7, 0.25});
  return r;
}

/// The pass as a bag, leaving out the topics in `without`.
std::string writeBag(const std::string& name, const std::set<std::string>& without) {
  ros::Time::init();
  const auto path = (tempDir() / name).string();
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  const auto p = hpPass();
  for (const auto& e : p.events) {
    if (without.count("/run/events")) break;
    RunEvent m;
    m.header.stamp = ros::Time(e.time_s);
    m.type = e.type;
    m.pass_id = e.pass_id;
    m.tool = e.tool;
    m.depth_m = e.depth_m;
    bag.write("/run/events", m.header.stamp, m);
  }
  for (size_t i = 0; i < p.cart.size(); ++i) {
    const ros::Time t(p.cart[i].time_s);
    if (!without.count("/cart/state")) {
      CartState c;
      c.header.stamp = t;
      c.position_m = p.cart[i].position_m;
      c.tool = "hp";
      c.vp_point = -1;
      bag.write("/cart/state", t, c);
    }
    if (!without.count("/hp/cone/resistance")) {
      PenetrationResistance f;
      f.header.stamp = t;
      f.force_n = p.hp_cone[i].force_n;
      f.resistance_pa = p.hp_cone[i].resistance_pa;
      f.valid = true;
      bag.write("/hp/cone/resistance", t, f);
    }
  }
  bag.close();
  return path;
}

TEST(TwinNodeCore, CompletePassIsAccepted) {
  EXPECT_NO_THROW(checkPassForTwin(hpPass(), "hp"));
  const auto rec = readTwinPass(writeBag("complete.bag", {}), "hp");
  EXPECT_EQ(rec.cart.size(), 651u);
  EXPECT_EQ(rec.hp_cone.size(), 651u);
}

TEST(TwinNodeCore, PassWithoutRunEventsNamesThem) {
  auto p = hpPass();
  p.events.clear();
  expectError([&] { checkPassForTwin(p, "hp"); }, {"test pass", "START", "/run/events"});
  p = hpPass();
  p.events.pop_back();  // START without its END
  expectError([&] { checkPassForTwin(p, "hp"); }, {"END", "/run/events"});
  const auto bag = writeBag("no_events.bag", {"/run/events"});
  expectError([&] { readTwinPass(bag, "hp"); }, {bag, "no /run/events topic"});
}

TEST(TwinNodeCore, PassWithoutCartStateNamesTheTopic) {
  auto p = hpPass();
  p.cart.clear();
  expectError([&] { checkPassForTwin(p, "hp"); }, {"test pass", "no /cart/state samples in pass 1"});
  p = hpPass();
  for (auto& c : p.cart) c.time_s += 50.0;  // samples, but none inside the pass
  expectError([&] { checkPassForTwin(p, "hp"); }, {"/cart/state"});
  const auto bag = writeBag("no_cart.bag", {"/cart/state"});
  expectError([&] { readTwinPass(bag, "hp"); }, {bag, "no /cart/state samples"});
}

TEST(TwinNodeCore, PassWithoutTheToolsGaugeNamesTheTopic) {
  auto p = hpPass();
  p.hp_cone.clear();
  expectError([&] { checkPassForTwin(p, "hp"); }, {"no /hp/cone/resistance samples", "cone gauge"});
  expectError([&] { checkPassForTwin(hpPass(), "sweep"); }, {"no /sweep/force samples", "sweep gauge"});
  expectError([&] { checkPassForTwin(hpPass(), "vp"); }, {"no /vp/resistance samples", "vertical penetrometer"});
  const auto bag = writeBag("no_gauge.bag", {"/hp/cone/resistance"});
  expectError([&] { readTwinPass(bag, "hp"); }, {bag, "/hp/cone/resistance"});
}

/// The small HP scenario of twin_rviz_test (config/twin/hp_small.yaml with absolute paths),
/// with the keys in `set` replaced.
twin::TwinConfig scenario(const std::map<std::string, std::string>& set) {
  std::map<std::string, std::string> keys = {
      {"scene_file", std::string(SOILBIN_SOURCE_DIR) + "/config/twin/small_scene.yaml"},
      {"bed_cache_dir", std::string(SOILBIN_BINARY_DIR) + "/twin_bed_cache"},
      {"tool", "hp"},
      {"measured_meshes", "[" + std::string(SOILBIN_SOURCE_DIR) + "/config/tools/hp_cone.stl]"},
      {"other_meshes", "[" + std::string(SOILBIN_SOURCE_DIR) + "/config/tools/hp_body.stl]"},
      {"box_start_bin_x_m", "1.32"},
      {"tool_start_box_x_m", "0.02"},
      {"tool_end_margin_m", "0.08"},
      {"tool_depth_override_m", "0.09"},
      {"output_period_s", "0.01"},
      {"place_sensor", "true"}};
  for (const auto& [k, v] : set) keys[k] = v;
  const auto path = tempDir() / "scenario.yaml";
  std::ofstream f(path);
  f << "twin:\n";
  for (const auto& [k, v] : keys) f << "  " << k << ": " << v << "\n";
  f.close();
  return twin::TwinConfig::loadFile(path.string());
}

TEST(TwinNodeCore, ScenarioThatDoesNotFitThePassIsRefused) {
  // The box starts beyond the 1.7 m the cart travels.
  const auto far = scenario({{"box_start_bin_x_m", "2.5"}});
  expectError([&] { twin::TwinReplay(far, hpPass(), dem::loadSceneConfig(far.scene_file)); },
              {"test pass", "does not cross the DEM box", "2.52"});
  const auto sweep = scenario({{"tool", "sweep"}});
  expectError([&] { twin::TwinReplay(sweep, hpPass(), dem::loadSceneConfig(sweep.scene_file)); },
              {"used tool 'hp'", "replays 'sweep'"});
}

TEST(TwinNodeCore, ToolDeeperThanTheBedIsRefused) {
  // The small bed is filled to 0.15 m: a 0.2 m deep cone does not fit.
  // Refused before any deposition, against the scene's fill height.
  const auto deep = scenario({{"tool_depth_override_m", "0.2"}, {"place_sensor", "false"}});
  expectError([&] { twin::TwinReplay r(deep, hpPass(), dem::loadSceneConfig(deep.scene_file)); },
              {"tool depth 0.2", "does not fit the bed", "small_scene.yaml"});
}

/// A twin record: rows at cart x (plus the rest row at x = 0 the replay writes), cone force
/// `force_n`, sensor at (1.48 + 0.1·(x − x0), 0, −0.06).
core::TruthRun twinRun(const std::vector<double>& x, double force_n) {
  core::TruthRun run;
  run.source = "dem_twin";
  run.description = "test twin";
  std::vector<double> xs{0.0}, f{0.0};
  std::vector<Eigen::Vector3d> p{{1.48, 0, -0.06}};
  for (double xi : x) {
    xs.push_back(xi);
    f.push_back(force_n);
    p.emplace_back(1.48 + 0.1 * (xi - x.front()), 0.0, -0.06);
  }
  run.setPassColumn("x_m", xs);
  run.setPassColumn("hp_cone_force_n", f);
  run.setSensorPoses(p, std::vector<Eigen::Quaterniond>(p.size(), Eigen::Quaterniond::Identity()));
  return run;
}

std::vector<double> range(double from, double to, double step) {
  std::vector<double> v;
  for (double x = from; x <= to + 1e-12; x += step) v.push_back(x);
  return v;
}

const compare::Metric* find(const std::vector<compare::Metric>& ms, const std::string& name) {
  for (const auto& m : ms)
    if (m.name == name) return &m;
  return nullptr;
}

TEST(TwinNodeCore, ComparisonWithTooLittleOverlapPublishesNothingAndDoesNotThrow) {
  const compare::CompareConfig cfg;
  const auto measured = compare::PassSignals::fromPassRecord(hpPass(), cfg.hp_cone_area_m2, cfg.vp_cone_area_m2);
  std::vector<std::string> skipped;
  // Nothing replayed yet (the record holds only the rest row).
  core::TruthRun empty;
  empty.setPassColumn("x_m", {0.0});
  EXPECT_TRUE(comparisonSoFar(measured, empty, 0.1, 0.1, cfg, &skipped).empty());
  ASSERT_EQ(skipped.size(), 1u);
  // The twin covers only the ramp window [0, 0.5): the steady mean does not exist yet.
  skipped.clear();
  std::vector<compare::Metric> m;
  EXPECT_NO_THROW(m = comparisonSoFar(measured, twinRun(range(0.1, 0.3, 0.01), 20.0), 0.1, 0.3, cfg, &skipped));
  EXPECT_TRUE(m.empty());
  ASSERT_FALSE(skipped.empty());
  EXPECT_EQ(skipped.front().rfind("hp: ", 0), 0u) << skipped.front();
  EXPECT_NE(skipped.front().find("steady"), std::string::npos) << skipped.front();
  // One row inside the steady window: still too little for a curve, and no throw.
  skipped.clear();
  EXPECT_NO_THROW(comparisonSoFar(measured, twinRun({1.34}, 20.0), 1.34, 1.34, cfg, &skipped));
}

TEST(TwinNodeCore, ComparisonOnTheCoveredPartOfThePass) {
  const compare::CompareConfig cfg;
  auto rec = hpPass();
  for (auto& f : rec.hp_cone) {  // 30 N inside the twin's range, 60 N elsewhere: must not count
    const bool covered = f.displacement_m >= 1.34 && f.displacement_m <= 1.50;
    f.force_n = covered ? 30.0 : 60.0;
    f.resistance_pa = f.force_n / cfg.hp_cone_area_m2;
  }
  const auto measured = compare::PassSignals::fromPassRecord(rec, cfg.hp_cone_area_m2, cfg.vp_cone_area_m2);
  std::vector<std::string> skipped;
  // Twin rows off the measured 5 mm grid, as a DEM run's are (an overlap of exactly k grid
  // steps can make compare's pass grid overshoot its end by rounding: uniformGrid's 1e-9).
  const auto m = comparisonSoFar(measured, twinRun(range(1.3403, 1.4993, 0.003), 24.0), 1.3403, 1.4993, cfg,
                                 &skipped);
  const auto* rel = find(m, "horizontal_cpr_rel_error");
  std::string why;
  for (const auto& s : skipped) why += s + "; ";
  ASSERT_NE(rel, nullptr) << why;
  EXPECT_NEAR(rel->measured, 30.0 / cfg.hp_cone_area_m2, 1.0);
  EXPECT_NEAR(rel->simulated, 24.0 / cfg.hp_cone_area_m2, 1.0);
  EXPECT_NEAR(rel->error, 20.0, 1e-6);
  EXPECT_EQ(rel->unit, "Pa");
  EXPECT_EQ(rel->window, "steady");
  EXPECT_NE(find(m, "horizontal_cpr_l2"), nullptr);
  EXPECT_NE(find(m, "average_deviation"), nullptr);
  const auto* steady = find(m, "hp_cpr/steady");  // resolved residual: signed, per cent
  ASSERT_NE(steady, nullptr);
  EXPECT_NEAR(steady->error, -20.0, 1e-6);
  EXPECT_EQ(find(m, "hp_cpr/ramp"), nullptr);  // the twin has not been there
  EXPECT_EQ(find(m, "trajectory_mean_deviation"), nullptr);
  // The measurement has no trajectory (no fusion): named as skipped, the rest published.
  bool traj = false;
  for (const auto& s : skipped) traj |= s.rfind("trajectory: only the twin", 0) == 0;
  EXPECT_TRUE(traj);

  // Every compare::Metric goes 1:1 into soilbin_twin/Metric.
  const auto msg = toMetricMsg(*rel);
  EXPECT_EQ(msg.name, rel->name);
  EXPECT_DOUBLE_EQ(msg.measured, rel->measured);
  EXPECT_DOUBLE_EQ(msg.simulated, rel->simulated);
  EXPECT_DOUBLE_EQ(msg.error, rel->error);
  EXPECT_EQ(msg.unit, rel->unit);
  EXPECT_EQ(msg.window, rel->window);
}

// A VP pass has no horizontal rows: its comparison is the CPR-depth curve of the pushes the
// twin has finished, whatever the cart covered.
TEST(TwinNodeCore, VerticalPassIsComparedOnItsPushes) {
  const compare::CompareConfig cfg;
  compare::PassSignals measured;
  compare::PassSignals::VpCurve push;
  push.x_m = 1.25;
  for (double d = 0.0; d <= 0.5 + 1e-12; d += 0.01) {
    push.depth_m.push_back(d);
    push.cpr_pa.push_back(1e4 + 2e5 * d);
  }
  measured.vp = {push};
  std::vector<std::string> skipped;
  core::TruthRun twin;  // no pass rows yet: nothing to compare
  EXPECT_TRUE(comparisonSoFar(measured, twin, 0.0, 0.0, cfg, &skipped).empty());
  core::TruthRun::VpPoint p;
  p.x_m = 1.25;
  for (std::size_t i = 0; i < push.depth_m.size(); ++i) {  // twice the measured CPR
    p.depth_m.push_back(push.depth_m[i]);
    p.force_n.push_back(2.0 * push.cpr_pa[i] * cfg.vp_cone_area_m2);
  }
  twin.addVpPoint(p);
  skipped.clear();
  const auto m = comparisonSoFar(measured, twin, 0.0, 0.0, cfg, &skipped);
  std::string why;
  for (const auto& s : skipped) why += s + "; ";
  const auto* corr = find(m, "vertical_cpr_correlation_error");
  ASSERT_NE(corr, nullptr) << why;
  EXPECT_NEAR(corr->error, 0.0, 1e-9);  // proportional curves: r = 1
  const auto* l2 = find(m, "vertical_cpr_l2");
  ASSERT_NE(l2, nullptr);
  EXPECT_NEAR(l2->error, 100.0, 1e-6);  // ||2c - c|| / ||c||
  EXPECT_EQ(find(m, "horizontal_cpr_rel_error"), nullptr);
}

TEST(TwinNodeCore, ErrorHistoryOfALedger) {
  const auto path = (tempDir() / "ledger.yaml").string();
  fs::remove(path);
  auto ledger = compare::ModelLedger::open(path);
  compare::ModelVersion v0;
  v0.id = "v0";
  v0.description = "baseline";
  v0.metrics = {{"horizontal_cpr_rel_error", 1e6, 8e5, 20.0, "Pa", "steady"},
                {"average_deviation", 0, 0, 30.0, "%", "whole"},
                {"hp_cpr/bin_00", 1, 1, -5.0, "1", "bin_00"}};
  ledger.append(v0);
  compare::ModelVersion v1 = v0;
  v1.id = "v1";
  v1.parent = "v0";
  v1.description = "+depth_compaction calibrated";
  v1.effects = {{"depth_compaction", {{"density_gradient_per_m", 0.8}}}};
  v1.metrics = {{"horizontal_cpr_rel_error", 1e6, 9.5e5, 5.0, "Pa", "steady"},
                {"average_deviation", 0, 0, 12.0, "%", "whole"},
                {"average_deviation", 0, 0, 14.0, "%", "paper_rows"}};
  ledger.append(v1);

  // Read back from the file, as the node does with ~ledger.
  const auto h = errorHistoryMsg(compare::ModelLedger::open(path));
  EXPECT_EQ(h.model_version, 2);
  std::vector<std::string> rows;
  for (const auto& m : h.metrics) rows.push_back(m.name + " " + m.window + " " + std::to_string(int(m.error)));
  const std::vector<std::string> expected = {
      "horizontal_cpr_rel_error v0 20", "horizontal_cpr_rel_error v1 5",
      "average_deviation@whole v0 30",  "average_deviation@whole v1 12",  // held with 2 windows
      "hp_cpr/bin_00 v0 -5",            "average_deviation@paper_rows v1 14"};
  EXPECT_EQ(rows, expected);
  EXPECT_DOUBLE_EQ(h.metrics[1].simulated, 9.5e5);
  EXPECT_EQ(h.metrics[1].unit, "Pa");
  // An empty ledger: an empty history, not an error.
  fs::remove(path);
  EXPECT_TRUE(errorHistoryMsg(compare::ModelLedger::open(path)).metrics.empty());
}

}  // namespace
}  // namespace soilbin_twin::bridge
