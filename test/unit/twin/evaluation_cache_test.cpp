// SPDX-License-Identifier: MIT
// A diagnosis resumed after an interruption: finished twin evaluations come back from the run
// directory only when everything they depend on is unchanged, and a change is named. The
// twin here is a closed-form stand-in: the cache does not look inside an evaluation, and a
// DEM resume through `soilbin diagnose` is not in the suite (minutes of DEM per run).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "soilbin_twin/twin/evaluation_cache.h"

namespace soilbin_twin::twin {
namespace {
namespace fs = std::filesystem;
const std::string kData = std::string(SOILBIN_SOURCE_DIR) + "/test/data/twin/tiny/";

fs::path freshDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

/// Signals that depend on the effects and the seed, and a count of the runs.
compare::TwinRunner countingTwin(int* runs) {
  return [runs](const std::vector<compare::EnabledEffect>& effects, unsigned seed) {
    ++*runs;
    compare::PassSignals s;
    double strength = 1.0;
    for (const auto& e : effects)
      for (const auto& [k, v] : e.params) strength += 1e-3 * v;
    for (int i = 0; i < 20; ++i) {
      s.hp_x_m.push_back(0.01 * i);
      s.hp_cpr_pa.push_back(1e5 * strength * (1.0 + 0.01 * std::sin(i + seed)));
    }
    return s;
  };
}

TEST(EvaluationCache, AResumedRunAnswersFromTheRunDirectoryAndNothingElse) {
  const auto dir = freshDir("soilbin_cache_test") / "evaluations";
  int runs = 0, hits = 0;
  const std::vector<compare::EnabledEffect> capillary{{"capillary_cohesion", {{"surface_tension_n_per_m", 50.0}}}};
  const auto first = cachedTwinRunner(countingTwin(&runs), dir.string(), "digest-A", &hits);
  const auto base = first({}, 1001);
  const auto with = first(capillary, 1001);
  EXPECT_EQ(runs, 2);
  // the run is interrupted while storing the baseline: its entry is half written under the
  // temporary name the cache renames from, so only the capillary run counts as finished
  std::vector<fs::path> entries;
  for (const auto& f : fs::directory_iterator(dir)) entries.push_back(f.path());
  ASSERT_EQ(entries.size(), 2u);
  fs::path baseline_entry;
  for (const auto& p : entries) {
    std::ifstream in(p);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (text.find("capillary") == std::string::npos) baseline_entry = p;
  }
  ASSERT_FALSE(baseline_entry.empty());
  {
    std::ifstream in(baseline_entry);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(baseline_entry.string() + ".part") << text.substr(0, text.size() / 2);
  }
  fs::remove(baseline_entry);
  // a new process with the same inputs resumes
  const auto resumed = cachedTwinRunner(countingTwin(&runs), dir.string(), "digest-A", &hits);
  EXPECT_EQ(resumed(capillary, 1001).hp_cpr_pa, with.hp_cpr_pa);
  EXPECT_EQ(runs, 2) << "a finished evaluation is not run again";
  EXPECT_EQ(hits, 1);
  EXPECT_EQ(resumed({}, 1001).hp_cpr_pa, base.hp_cpr_pa);
  EXPECT_EQ(runs, 3) << "the evaluation cut short is run again, not read half";
  EXPECT_TRUE(fs::exists(baseline_entry));
  EXPECT_EQ(resumed({}, 1001).hp_cpr_pa, base.hp_cpr_pa);
  EXPECT_EQ(hits, 2);
  resumed({}, 1002);  // another bed: a new evaluation
  EXPECT_EQ(runs, 4);
  // other inputs (another bag, config or engine): nothing is reused
  const auto other = cachedTwinRunner(countingTwin(&runs), dir.string(), "digest-B", &hits);
  other({}, 1001);
  other(capillary, 1001);
  EXPECT_EQ(runs, 6);
  EXPECT_EQ(hits, 2);
}

TEST(EvaluationCache, ChangedInputsAreNamed) {
  const auto dir = freshDir("soilbin_cache_inputs_test");
  const auto bag = dir / "hp.bag";
  std::ofstream(bag) << "pass one";
  const auto set = PassSetConfig::loadFile(kData + "pass_set_tiny.yaml");
  const auto before = EvaluationInputs::of(set, {bag.string()}, kData + "compare_tiny.yaml");
  before.save((dir / "inputs.yaml").string());
  const auto loaded = EvaluationInputs::load((dir / "inputs.yaml").string());
  EXPECT_TRUE(EvaluationInputs::of(set, {bag.string()}, kData + "compare_tiny.yaml").changedFrom(loaded).empty());
  EXPECT_EQ(loaded.digest(), before.digest());
  std::ofstream(bag) << "pass two";  // another recording under the same name
  const auto after = EvaluationInputs::of(set, {bag.string()}, kData + "compare_tiny.yaml");
  EXPECT_NE(after.digest(), before.digest());
  const auto changed = after.changedFrom(loaded);
  ASSERT_EQ(changed.size(), 1u);
  EXPECT_NE(changed[0].find("hp.bag"), std::string::npos) << changed[0];
  // a file that is not an inputs manifest is refused, named
  std::ofstream(dir / "bad.yaml") << "something: else\n";
  try {
    EvaluationInputs::load((dir / "bad.yaml").string());
    ADD_FAILURE() << "a foreign file was read as an inputs manifest";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("bad.yaml"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace soilbin_twin::twin
