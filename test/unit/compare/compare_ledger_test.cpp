// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "soilbin_twin/compare/model_ledger.h"
#include "soilbin_twin/core/yaml_config.h"

using namespace soilbin_twin::compare;

namespace {

std::string tmpPath(const std::string& name) {
  const std::string p = "/tmp/soilbin_compare_test_" + name;
  std::remove(p.c_str());
  return p;
}

ModelVersion version(const std::string& id, const std::string& parent, double avg) {
  ModelVersion v;
  v.id = id;
  v.parent = parent;
  v.description = id == "v0" ? "baseline" : "+depth_compaction calibrated";
  if (id != "v0") v.effects.push_back({"depth_compaction", {{"density_gradient_per_m", 0.8}}});
  v.metrics = {{"horizontal_cpr_rel_error", 1.2e6, 1.0e6, 16.7, "Pa", "steady"},
               {"average_deviation", 0.0, avg, avg, "%", "whole"}};
  v.dem_evaluations = id == "v0" ? 1 : 12;
  return v;
}

}  // namespace

TEST(ModelLedger, AppendPersistsAndReloads) {
  const std::string path = tmpPath("ledger.yaml");
  {
    auto l = ModelLedger::open(path);
    EXPECT_TRUE(l.versions().empty());
    EXPECT_EQ(l.nextId(), "v0");
    l.append(version("v0", "", 40.0));
    l.append(version("v1", "v0", 12.5));
  }
  const auto l = ModelLedger::open(path);
  ASSERT_EQ(l.versions().size(), 2u);
  const auto* v1 = l.find("v1");
  ASSERT_NE(v1, nullptr);
  EXPECT_EQ(v1->parent, "v0");
  ASSERT_EQ(v1->effects.size(), 1u);
  EXPECT_DOUBLE_EQ(v1->effects[0].params.at("density_gradient_per_m"), 0.8);
  EXPECT_EQ(v1->dem_evaluations, 12);
  EXPECT_EQ(v1->metrics[0].unit, "Pa");
  EXPECT_DOUBLE_EQ(v1->metrics[0].measured, 1.2e6);
  EXPECT_EQ(l.lineage("v1"), (std::vector<std::string>{"v0", "v1"}));
  const auto h = l.errorHistory("average_deviation");
  ASSERT_EQ(h.size(), 2u);
  EXPECT_DOUBLE_EQ(h[0].second, 40.0);
  EXPECT_DOUBLE_EQ(h[1].second, 12.5);
  EXPECT_TRUE(l.errorHistory("horizontal_cpr_rel_error", "ramp").empty());
  EXPECT_EQ(l.nextId(), "v2");
}

TEST(ModelLedger, IsAppendOnly) {
  auto l = ModelLedger::open(tmpPath("ledger_dup.yaml"));
  l.append(version("v0", "", 40.0));
  EXPECT_THROW(l.append(version("v0", "", 30.0)), std::invalid_argument);       // id taken
  EXPECT_THROW(l.append(version("v1", "v7", 30.0)), std::invalid_argument);     // parent unknown
  auto bad = version("v1", "v0", 30.0);
  bad.metrics[0].error = NAN;
  EXPECT_THROW(l.append(bad), std::invalid_argument);
  EXPECT_EQ(l.versions().size(), 1u);
  EXPECT_THROW(l.lineage("v9"), std::invalid_argument);
}

TEST(ModelLedger, BadFileIsRefusedWithItsName) {
  const std::string path = tmpPath("ledger_bad.yaml");
  std::ofstream(path) << "format: soilbin_model_ledger\nversion: 1\nversions:\n"
                         "  - {id: v1, parent: v0, effects: [], metrics: []}\n";
  try {
    ModelLedger::open(path);
    FAIL() << "expected ConfigError";
  } catch (const soilbin_twin::core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("ledger_bad.yaml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("unknown parent"), std::string::npos) << e.what();
  }
  std::ofstream(path) << "format: other\nversion: 1\nversions: []\n";
  EXPECT_THROW(ModelLedger::open(path), soilbin_twin::core::ConfigError);
}
