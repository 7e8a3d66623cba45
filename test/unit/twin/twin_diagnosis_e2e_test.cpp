// SPDX-License-Identifier: MIT
// The diagnosis loop end to end on the real DEM twin (tiny bed, about 650 spheres): data
// made by a truth model = the baseline + one hidden effect on another bed seed; the loop
// must rank the hidden effect first, add and calibrate it with its parameter recovered,
// and the errors must fall. Second case: the effect of the worked example
// (particle_interlocking_effect.cpp, one new file) is listed by the catalog and found by
// the diagnosis. Negative control: data made by the baseline itself on another bed get no
// effect added.
// All cases share one memoised twin: the baseline, replicate and fingerprint runs do not
// depend on the measurement, so they are made once.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include "soilbin_twin/compare/diagnosis_loop.h"
#include "soilbin_twin/dem/effects/registry.h"
#include "soilbin_twin/twin/pass_set.h"
#include "twin_test_passes.h"

namespace soilbin_twin::twin {
namespace {
namespace fs = std::filesystem;
const std::string kData = std::string(SOILBIN_SOURCE_DIR) + "/test/data/twin/tiny/";

struct SharedTwin {
  compare::DiagnosisSetup setup = compare::DiagnosisSetup::loadFile(kData + "diagnosis_tiny.yaml");
  PassSetConfig set = PassSetConfig::loadFile(setup.pass_set_file);
  core::PassRecord horizontal = test::horizontalPass("hp_sweep", 1.45);
  core::PassRecord vertical = test::verticalPass(1.25, 0.08);
  compare::TwinRunner dem = demTwinRunner(set, &horizontal, &vertical, setup.compare.hp_cone_area_m2,
                                          setup.compare.vp_cone_area_m2);
  std::map<std::string, compare::PassSignals> memo;
  int runs = 0;

  compare::PassSignals run(const std::vector<compare::EnabledEffect>& effects, unsigned seed) {
    std::ostringstream key;
    key.precision(17);
    key << seed;
    for (const auto& e : setup.withFixed(effects))
      for (const auto& [p, v] : e.params) key << " " << e.name << "." << p << "=" << v;
    auto it = memo.find(key.str());
    if (it != memo.end()) return it->second;
    ++runs;
    return memo.emplace(key.str(), dem(setup.withFixed(effects), seed)).first->second;
  }
  compare::TwinRunner runner() {
    return [this](const std::vector<compare::EnabledEffect>& e, unsigned s) { return run(e, s); };
  }
  static SharedTwin& get() {
    static SharedTwin t;
    return t;
  }
};

double metric(const compare::ModelVersion& v, const std::string& name) {
  for (const auto& m : v.metrics)
    if (m.name == name) return m.error;
  ADD_FAILURE() << v.id << " has no metric " << name;
  return std::nan("");
}

compare::LoopResult loop(const compare::PassSignals& measured, const std::string& name) {
  auto& t = SharedTwin::get();
  const std::string dir = (fs::temp_directory_path() / ("soilbin_e2e_" + name)).string();
  fs::remove_all(dir);
  auto r = compare::runDiagnosisLoop(t.setup, measured, t.runner(), dir,
                                     [](const std::string& s) { std::printf("    %s\n", s.c_str()); });
  for (const auto& c : r.diagnosis.attribution.ranking)
    std::printf("    rank %-24s score %8.1f (threshold %.1f) alone %5.1f %% joint %5.1f %% amplitude %.3g%s%s\n",
                c.effect.c_str(), c.score, c.threshold, 100 * c.fraction_alone, 100 * c.fraction_joint, c.amplitude,
                c.significant ? " significant" : "", c.detectable ? "" : " (not detectable)");
  std::printf("%s\n", r.table.c_str());
  std::fflush(stdout);
  EXPECT_TRUE(fs::exists(dir + "/ledger.yaml"));
  EXPECT_TRUE(fs::exists(dir + "/signals/v0.yaml"));
  EXPECT_TRUE(fs::exists(dir + "/comparison/v0.yaml"));
  return r;
}

const compare::CandidateScore& ranked(const compare::LoopResult& r, const std::string& effect) {
  for (const auto& c : r.diagnosis.attribution.ranking)
    if (c.effect == effect) return c;
  throw std::runtime_error(effect + " is not in the ranking");
}

// What the tiny bed shows and what it does not (README "Diagnosis", issue #6 note): the HP
// cone's steady-window mean is dominated by bed-to-bed noise here, so the HP error need not
// fall; the sweep, VP and trajectory errors carry the effect.
TEST(TwinDiagnosisEndToEnd, HiddenCapillaryCohesionIsFoundAddedAndCalibrated) {
  auto& t = SharedTwin::get();
  const double truth = 150.0;  // surface_tension_n_per_m of the truth model
  const auto r = loop(t.run({{"capillary_cohesion", {{"surface_tension_n_per_m", truth}}}}, 2001), "capillary");
  ASSERT_FALSE(r.diagnosis.attribution.ranking.empty());
  const auto& top = r.diagnosis.attribution.ranking.front();
  EXPECT_EQ(top.effect, "capillary_cohesion") << r.diagnosis.attribution.summary;
  EXPECT_TRUE(top.significant) << r.diagnosis.attribution.summary;
  ASSERT_EQ(r.versions.size(), 2u) << "no effect was added";
  ASSERT_TRUE(r.calibration.has_value());
  EXPECT_EQ(r.calibration->candidate.effect, "capillary_cohesion");
  EXPECT_NEAR(r.calibration->calibration.best_x[0], truth, 0.4 * truth) << "surface tension recovered";
  EXPECT_LT(metric(r.versions[1], "average_deviation"), metric(r.versions[0], "average_deviation"));
  EXPECT_LE(metric(r.versions[1], "sweep_force_rel_error"), 0.5 * metric(r.versions[0], "sweep_force_rel_error"));
  EXPECT_LT(metric(r.versions[1], "vertical_cpr_l2"), metric(r.versions[0], "vertical_cpr_l2"));
}

TEST(TwinDiagnosisEndToEnd, OneFileEffectIsInTheCatalogAndFound) {
  bool listed = false;
  for (const auto& r : dem::contactEffectRegistry()) listed |= std::string(r.type) == "particle_interlocking";
  ASSERT_TRUE(listed) << "the example effect file did not register itself";
  auto& t = SharedTwin::get();
  const auto r = loop(t.run({{"particle_interlocking", {{"friction_increase", 0.3}}}}, 2002), "interlocking");
  // Interlocking (friction between particles) and soil-tool friction leave nearly the same
  // fingerprint on the tiny bed: the one-file effect must be significant and tied with the
  // top candidate, and adding the top candidate must halve the average deviation.
  const auto& mine = ranked(r, "particle_interlocking");
  EXPECT_TRUE(mine.significant) << r.diagnosis.attribution.summary;
  EXPECT_GE(mine.score, 0.9 * r.diagnosis.attribution.ranking.front().score) << r.diagnosis.attribution.summary;
  ASSERT_EQ(r.versions.size(), 2u) << "no effect was added";
  EXPECT_LE(metric(r.versions[1], "average_deviation"), 0.5 * metric(r.versions[0], "average_deviation"));
}

TEST(TwinDiagnosisEndToEnd, BaselineDataGetNoEffectAdded) {
  auto& t = SharedTwin::get();
  const auto r = loop(t.run({}, 2003), "negative_control");
  for (const auto& c : r.diagnosis.attribution.ranking) EXPECT_FALSE(c.significant) << c.effect << " reported";
  EXPECT_EQ(r.versions.size(), 1u) << "an effect was added to a model that lacks none";
}

}  // namespace
}  // namespace soilbin_twin::twin
