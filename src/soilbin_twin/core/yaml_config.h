// SPDX-License-Identifier: MIT
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <limits>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace soilbin_twin::core {

/// A number as config messages print it (up to 10 significant digits).
std::string formatNumber(double v);

/// Error raised for any bad configuration input. The message always names the file,
/// the full key path, the offending value and what is allowed.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Closed interval [min, max] used to validate numbers read from a config file. Only finite
/// numbers are ever contained: .inf and .nan are refused even where a bound is infinite.
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;  ///< true: value must be > min
  bool max_exclusive = false;  ///< true: value must be < max
  bool contains(double v) const;
  std::string describe() const;  ///< e.g. "(0, 1]"

  static Range closed(double lo, double hi) { return {lo, hi, false, false}; }
  static Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
  static Range nonNegative() { return {0.0, std::numeric_limits<double>::infinity(), false, false}; }
  static Range any() { return {}; }
};

/// One map node of a YAML config file, with strict key accounting: every key that is
/// present must be read exactly by the loader, otherwise `finish()` reports it as
/// unknown. Reading a key that is missing, of the wrong type or out of range throws
/// ConfigError immediately with file, key path, value and allowed range.
///
/// Usage:
/// ```
/// auto root = ConfigNode::loadFile("config/cart.yaml");
/// auto cart = root.child("cart");
/// double v = cart.number("speed_mps", Range::closed(0.0, 1.5));
/// root.finish();  // throws if any key was not used
/// ```
class ConfigNode {
 public:
  /// Parse a YAML file; throws ConfigError if it is missing or not valid YAML, if its
  /// root is not a map, or if a map repeats a key (naming the key and both lines).
  static ConfigNode loadFile(const std::string& path);
  /// Parse YAML text; `source_name` stands for the file name in messages.
  static ConfigNode loadString(const std::string& yaml_text, const std::string& source_name);

  bool has(const std::string& key) const;

  /// Required number within `range`.
  double number(const std::string& key, const Range& range) const;
  /// Optional number: `fallback` when the key is absent (a bad value still throws).
  double number(const std::string& key, double fallback, const Range& range) const;
  /// Required integer within `range`.
  int64_t integer(const std::string& key, const Range& range) const;
  int64_t integer(const std::string& key, int64_t fallback, const Range& range) const;
  bool boolean(const std::string& key) const;
  bool boolean(const std::string& key, bool fallback) const;
  std::string text(const std::string& key) const;
  std::string text(const std::string& key, const std::string& fallback) const;
  /// Required string that must be one of `allowed`.
  std::string choice(const std::string& key, const std::vector<std::string>& allowed) const;
  std::string choice(const std::string& key, const std::string& fallback,
                     const std::vector<std::string>& allowed) const;
  /// Required list of numbers; `size` < 0 accepts any length.
  std::vector<double> numbers(const std::string& key, int size, const Range& range) const;
  /// Required list of text values (a map or a nested list among them is an error naming
  /// the entry and its line).
  std::vector<std::string> texts(const std::string& key) const;

  /// Required child map.
  ConfigNode child(const std::string& key) const;
  /// Required list of maps.
  std::vector<ConfigNode> children(const std::string& key) const;
  /// The raw YAML value of a required key (marked used; the caller validates it and
  /// reports problems through error()). For tables such as a truth run's rows.
  YAML::Node raw(const std::string& key) const { return get(key); }
  /// Keys of this map in file order (marks none of them used).
  std::vector<std::string> keys() const;

  /// Throws ConfigError naming every key of this node and its children that no loader read.
  void finish() const;

  const std::string& file() const { return state_->file; }
  /// Full key path of this node ("" for the root), e.g. "dem.materials.sandy_soil".
  const std::string& path() const { return path_; }
  /// Build a ConfigError message for `key` of this node (for checks the loader does itself).
  ConfigError error(const std::string& key, const std::string& what) const;

 private:
  struct State {
    std::string file;
    std::set<std::string> used;  // full key paths that were read
    std::vector<std::string> known_maps;
  };
  ConfigNode(YAML::Node node, std::shared_ptr<State> state, std::string path);
  YAML::Node get(const std::string& key) const;  // marks used; throws if missing
  std::string keyPath(const std::string& key) const;
  void collectUnused(const YAML::Node& node, const std::string& path,
                     std::vector<std::string>& out) const;

  YAML::Node node_;
  std::shared_ptr<State> state_;
  std::string path_;
};

}  // namespace soilbin_twin::core
