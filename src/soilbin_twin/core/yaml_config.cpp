// SPDX-License-Identifier: MIT
#include "soilbin_twin/core/yaml_config.h"

#include <cmath>
#include <fstream>
#include <sstream>

namespace soilbin_twin::core {
std::string formatNumber(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

namespace {

std::string scalarText(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "null";
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a map";
  return "?";
}

/// Line of a node in its file (1-based), as yaml-cpp marks it.
int lineOf(const YAML::Node& n) { return n.Mark().line + 1; }

/// yaml-cpp keeps every entry of a map with a repeated key but `node[key]` finds only the
/// first: a second value would be dropped without a word. Refuses any repeat, naming both
/// lines.
void refuseDuplicateKeys(const YAML::Node& node, const std::string& path, const std::string& file) {
  if (node.IsMap()) {
    std::vector<std::pair<std::string, int>> seen;
    for (const auto& kv : node) {
      const std::string k = kv.first.IsScalar() ? kv.first.Scalar() : "?";
      const std::string p = path.empty() ? k : path + "." + k;
      for (const auto& [other, line] : seen)
        if (other == k)
          throw ConfigError(file + ": key '" + p + "' appears twice (lines " + std::to_string(line) + " and " +
                            std::to_string(lineOf(kv.first)) + "); remove one of them");
      seen.emplace_back(k, lineOf(kv.first));
      refuseDuplicateKeys(kv.second, p, file);
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i)
      refuseDuplicateKeys(node[i], path + "[" + std::to_string(i) + "]", file);
  }
}

/// A scalar as a number into `v`; false when it is not one. Non-finite values (.inf, .nan) are
/// numbers to YAML but never a setting: reported by the callers as not finite.
bool toDouble(const YAML::Node& n, double& v) {
  if (!n.IsScalar()) return false;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    return false;
  }
  return true;
}

}  // namespace

bool Range::contains(double v) const {
  if (!std::isfinite(v)) return false;  // a setting is always a finite number
  if (min_exclusive ? !(v > min) : !(v >= min)) return false;
  if (max_exclusive ? !(v < max) : !(v <= max)) return false;
  return true;
}

std::string Range::describe() const {
  std::string lo = std::isinf(min) ? "-inf" : formatNumber(min);
  std::string hi = std::isinf(max) ? "inf" : formatNumber(max);
  return std::string(min_exclusive || std::isinf(min) ? "(" : "[") + lo + ", " + hi +
         (max_exclusive || std::isinf(max) ? ")" : "]");
}

ConfigNode::ConfigNode(YAML::Node node, std::shared_ptr<State> state, std::string path)
    : node_(std::move(node)), state_(std::move(state)), path_(std::move(path)) {}

ConfigNode ConfigNode::loadFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open config file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return loadString(buffer.str(), path);
}

ConfigNode ConfigNode::loadString(const std::string& yaml_text, const std::string& source_name) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source_name + ": not valid YAML: " + e.what());
  }
  if (!root.IsMap())
    throw ConfigError(source_name + ": the top level must be a map of keys, found " +
                      scalarText(root));
  refuseDuplicateKeys(root, "", source_name);
  auto state = std::make_shared<State>();
  state->file = source_name;
  return ConfigNode(root, state, "");
}

std::string ConfigNode::keyPath(const std::string& key) const {
  if (key.empty()) return path_;
  return path_.empty() ? key : path_ + "." + key;
}

ConfigError ConfigNode::error(const std::string& key, const std::string& what) const {
  return ConfigError(state_->file + ": key '" + keyPath(key) + "' " + what);
}

bool ConfigNode::has(const std::string& key) const {
  return node_[key].IsDefined() && !node_[key].IsNull();
}

YAML::Node ConfigNode::get(const std::string& key) const {
  YAML::Node n = node_[key];
  state_->used.insert(keyPath(key));
  if (!n.IsDefined() || n.IsNull()) throw error(key, "is missing (required)");
  return n;
}

double ConfigNode::number(const std::string& key, const Range& range) const {
  YAML::Node n = get(key);
  double v = 0.0;
  if (!toDouble(n, v))
    throw error(key, "= " + scalarText(n) + " is not a number; allowed range " + range.describe());
  if (!std::isfinite(v))
    throw error(key, "= " + scalarText(n) + " is not a finite number; allowed range " + range.describe());
  if (!range.contains(v))
    throw error(key, "= " + formatNumber(v) + " is out of the allowed range " + range.describe());
  return v;
}

double ConfigNode::number(const std::string& key, double fallback, const Range& range) const {
  state_->used.insert(keyPath(key));
  return has(key) ? number(key, range) : fallback;
}

int64_t ConfigNode::integer(const std::string& key, const Range& range) const {
  double v = number(key, range);
  if (std::floor(v) != v || std::fabs(v) > 9.0e15)
    throw error(key, "= " + formatNumber(v) + " is not a whole number");
  return static_cast<int64_t>(v);
}

int64_t ConfigNode::integer(const std::string& key, int64_t fallback, const Range& range) const {
  state_->used.insert(keyPath(key));
  return has(key) ? integer(key, range) : fallback;
}

bool ConfigNode::boolean(const std::string& key) const {
  YAML::Node n = get(key);
  try {
    if (n.IsScalar()) return n.as<bool>();
  } catch (const YAML::Exception&) {
  }
  throw error(key, "= " + scalarText(n) + " is not a boolean; allowed: true or false");
}

bool ConfigNode::boolean(const std::string& key, bool fallback) const {
  state_->used.insert(keyPath(key));
  return has(key) ? boolean(key) : fallback;
}

std::string ConfigNode::text(const std::string& key) const {
  YAML::Node n = get(key);
  if (!n.IsScalar()) throw error(key, "= " + scalarText(n) + " is not a text value");
  return n.Scalar();
}

std::string ConfigNode::text(const std::string& key, const std::string& fallback) const {
  state_->used.insert(keyPath(key));
  return has(key) ? text(key) : fallback;
}

std::string ConfigNode::choice(const std::string& key,
                               const std::vector<std::string>& allowed) const {
  std::string v = text(key);
  for (const auto& a : allowed)
    if (a == v) return v;
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
  throw error(key, "= '" + v + "' is not one of the allowed values: " + list);
}

std::string ConfigNode::choice(const std::string& key, const std::string& fallback,
                               const std::vector<std::string>& allowed) const {
  state_->used.insert(keyPath(key));
  return has(key) ? choice(key, allowed) : fallback;
}

std::vector<double> ConfigNode::numbers(const std::string& key, int size,
                                        const Range& range) const {
  YAML::Node n = get(key);
  if (!n.IsSequence()) throw error(key, "= " + scalarText(n) + " is not a list of numbers");
  if (size >= 0 && static_cast<int>(n.size()) != size)
    throw error(key, "has " + std::to_string(n.size()) + " entries; exactly " +
                         std::to_string(size) + " are required");
  std::vector<double> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    double v = 0.0;
    if (!toDouble(n[i], v))
      throw error(key, "entry " + std::to_string(i) + " = " + scalarText(n[i]) +
                           " is not a number");
    if (!std::isfinite(v))
      throw error(key, "entry " + std::to_string(i) + " = " + scalarText(n[i]) +
                           " is not a finite number; allowed range " + range.describe());
    if (!range.contains(v))
      throw error(key, "entry " + std::to_string(i) + " = " + formatNumber(v) +
                           " is out of the allowed range " + range.describe());
    out.push_back(v);
  }
  return out;
}

std::vector<std::string> ConfigNode::texts(const std::string& key) const {
  YAML::Node n = get(key);
  if (!n.IsSequence()) throw error(key, "= " + scalarText(n) + " is not a list of text values");
  std::vector<std::string> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    if (!n[i].IsScalar())
      throw error(key, "entry " + std::to_string(i) + " = " + scalarText(n[i]) + " (line " +
                           std::to_string(lineOf(n[i])) + ") is not a text value");
    out.push_back(n[i].Scalar());
  }
  return out;
}

ConfigNode ConfigNode::child(const std::string& key) const {
  YAML::Node n = get(key);
  if (!n.IsMap()) throw error(key, "= " + scalarText(n) + " must be a map of keys");
  return ConfigNode(n, state_, keyPath(key));
}

std::vector<ConfigNode> ConfigNode::children(const std::string& key) const {
  YAML::Node n = get(key);
  if (!n.IsSequence()) throw error(key, "= " + scalarText(n) + " must be a list of maps");
  std::vector<ConfigNode> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    std::string p = keyPath(key) + "[" + std::to_string(i) + "]";
    if (!n[i].IsMap())
      throw ConfigError(state_->file + ": key '" + p + "' = " + scalarText(n[i]) +
                        " must be a map of keys");
    state_->used.insert(p);
    out.push_back(ConfigNode(n[i], state_, p));
  }
  return out;
}

std::vector<std::string> ConfigNode::keys() const {
  std::vector<std::string> out;
  for (const auto& kv : node_) out.push_back(kv.first.as<std::string>());
  return out;
}

void ConfigNode::collectUnused(const YAML::Node& node, const std::string& path,
                               std::vector<std::string>& out) const {
  if (node.IsMap()) {
    for (const auto& kv : node) {
      std::string k = kv.first.as<std::string>();
      std::string p = path.empty() ? k : path + "." + k;
      if (!state_->used.count(p)) {
        out.push_back(p);
        continue;
      }
      collectUnused(kv.second, p, out);
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      std::string p = path + "[" + std::to_string(i) + "]";
      if (node[i].IsMap() && state_->used.count(p)) collectUnused(node[i], p, out);
    }
  }
}

void ConfigNode::finish() const {
  std::vector<std::string> unused;
  collectUnused(node_, path_, unused);
  if (unused.empty()) return;
  std::string list;
  for (const auto& u : unused) list += (list.empty() ? "'" : ", '") + u + "'";
  throw ConfigError(state_->file + ": unknown key" + (unused.size() > 1 ? "s " : " ") + list +
                    " (not used by this program; check the spelling)");
}

}  // namespace soilbin_twin::core
