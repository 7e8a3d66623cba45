// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <limits>

#include "soilbin_twin/core/yaml_config.h"

namespace soilbin_twin::core {
namespace {

ConfigNode parse(const std::string& text) { return ConfigNode::loadString(text, "test.yaml"); }

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ConfigNode, ReadsValuesInRange) {
  auto root = parse("cart: {speed_mps: 0.5, name: hp, on: true, v: [1, 2, 3]}\n");
  auto cart = root.child("cart");
  EXPECT_DOUBLE_EQ(cart.number("speed_mps", Range::closed(0.0, 1.0)), 0.5);
  EXPECT_EQ(cart.choice("name", {"hp", "sweep"}), "hp");
  EXPECT_TRUE(cart.boolean("on"));
  EXPECT_EQ(cart.numbers("v", 3, Range::any()).size(), 3u);
  EXPECT_NO_THROW(root.finish());
}

TEST(ConfigNode, OutOfRangeNamesFileKeyValueAndRange) {
  auto root = parse("cart: {speed_mps: 3.5}\n");
  const auto msg = errorOf([&] { root.child("cart").number("speed_mps", Range::closed(0.0, 1.5)); });
  EXPECT_NE(msg.find("test.yaml"), std::string::npos) << msg;
  EXPECT_NE(msg.find("cart.speed_mps"), std::string::npos) << msg;
  EXPECT_NE(msg.find("3.5"), std::string::npos) << msg;
  EXPECT_NE(msg.find("[0, 1.5]"), std::string::npos) << msg;
}

TEST(ConfigNode, WrongTypeAndMissingKeyAreErrors) {
  auto root = parse("a: text\nb: [1, x]\n");
  EXPECT_NE(errorOf([&] { root.number("a", Range::any()); }).find("is not a number"), std::string::npos);
  EXPECT_NE(errorOf([&] { root.numbers("b", 2, Range::any()); }).find("entry 1"), std::string::npos);
  EXPECT_NE(errorOf([&] { root.number("missing", Range::any()); }).find("missing (required)"), std::string::npos);
  EXPECT_NE(errorOf([&] { root.choice("a", {"hp"}); }).find("allowed values: hp"), std::string::npos);
}

TEST(ConfigNode, UnknownKeysAreReportedWithTheirPath) {
  auto root = parse("cart: {speed_mps: 0.5, sped_mps: 0.4}\nextra: 1\n");
  root.child("cart").number("speed_mps", Range::any());
  const auto msg = errorOf([&] { root.finish(); });
  EXPECT_NE(msg.find("'cart.sped_mps'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'extra'"), std::string::npos) << msg;
}

TEST(ConfigNode, ListsOfMapsTrackTheirKeys) {
  auto root = parse("terms:\n  - {type: a, k: 1}\n  - {type: b, kk: 2}\n");
  auto terms = root.children("terms");
  ASSERT_EQ(terms.size(), 2u);
  terms[0].text("type");
  terms[0].number("k", Range::any());
  terms[1].text("type");
  const auto msg = errorOf([&] { root.finish(); });
  EXPECT_NE(msg.find("terms[1].kk"), std::string::npos) << msg;
}

TEST(ConfigNode, OptionalKeysUseTheirDefaultOnlyWhenAbsent) {
  auto root = parse("rate_hz: -1\n");
  EXPECT_DOUBLE_EQ(root.number("other_hz", 150.0, Range::positive()), 150.0);
  EXPECT_THROW(root.number("rate_hz", 150.0, Range::positive()), ConfigError);
}

TEST(ConfigNode, BadFilesAreClearErrors) {
  EXPECT_NE(errorOf([] { ConfigNode::loadFile("/nonexistent/x.yaml"); }).find("cannot open"), std::string::npos);
  EXPECT_NE(errorOf([] { parse("a: [1, 2\n"); }).find("not valid YAML"), std::string::npos);
  EXPECT_NE(errorOf([] { parse("- 1\n- 2\n"); }).find("must be a map"), std::string::npos);
}

TEST(ConfigNode, DuplicateKeysAreRefusedNamingTheKeyAndBothLines) {
  // yaml-cpp itself keeps both entries and node[key] finds the first: the second would be lost.
  const auto msg = errorOf([] { parse("cart:\n  speed_mps: 0.5\n  depth_m: 0.2\n  speed_mps: 0.9\n"); });
  EXPECT_NE(msg.find("test.yaml"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'cart.speed_mps' appears twice (lines 2 and 4)"), std::string::npos) << msg;
  EXPECT_NE(errorOf([] { parse("a: 1\nb: 2\na: 3\n"); }).find("'a' appears twice"), std::string::npos);
  EXPECT_NE(errorOf([] { parse("l:\n  - {k: 1, k: 2}\n"); }).find("'l[0].k' appears twice"), std::string::npos);
  EXPECT_NO_THROW(parse("a: {k: 1}\nb: {k: 1}\n"));  // the same key in two maps is no repeat
}

TEST(ConfigNode, NonFiniteNumbersAreRefusedWhereverANumberIsRead) {
  auto root = parse("a: .inf\nb: -.inf\nc: .nan\nd: [1, .inf]\ne: .Inf\n");
  for (const auto* key : {"a", "b", "c", "e"}) {
    const auto msg = errorOf([&] { root.number(key, Range::any()); });
    EXPECT_NE(msg.find(std::string("test.yaml: key '") + key + "'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("is not a finite number"), std::string::npos) << msg;
  }
  EXPECT_NE(errorOf([&] { root.number("a", Range::positive()); }).find("= '.inf' is not a finite number; allowed range (0, inf)"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { root.number("a", 1.0, Range::positive()); }).find("not a finite"), std::string::npos);
  EXPECT_NE(errorOf([&] { root.numbers("d", 2, Range::any()); }).find("entry 1 = '.inf' is not a finite number"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { root.integer("a", Range::any()); }).find("not a finite"), std::string::npos);
}

TEST(ConfigNode, AListOfTextsNamesAnEntryOfTheWrongType) {
  auto root = parse("m: [a.stl, b.stl]\nn: [a.stl, {file: b.stl}]\no: {file: a.stl}\n");
  EXPECT_EQ(root.texts("m"), (std::vector<std::string>{"a.stl", "b.stl"}));
  const auto msg = errorOf([&] { root.texts("n"); });
  EXPECT_NE(msg.find("test.yaml: key 'n' entry 1 = a map (line 2) is not a text value"), std::string::npos) << msg;
  EXPECT_NE(errorOf([&] { root.texts("o"); }).find("key 'o' = a map is not a list"), std::string::npos);
}

TEST(Range, DescribesOpenAndClosedEnds) {
  EXPECT_EQ(Range::closed(0, 1).describe(), "[0, 1]");
  EXPECT_EQ(Range::positive().describe(), "(0, inf)");
  EXPECT_FALSE(Range::positive().contains(0.0));
  EXPECT_FALSE(Range::any().contains(std::nan("")));
  EXPECT_FALSE(Range::positive().contains(std::numeric_limits<double>::infinity()));
  EXPECT_FALSE(Range::any().contains(-std::numeric_limits<double>::infinity()));
}

}  // namespace
}  // namespace soilbin_twin::core
