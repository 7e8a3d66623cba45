// SPDX-License-Identifier: MIT
#include "soilbin_twin/compare/model_ledger.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "soilbin_twin/core/yaml_config.h"

namespace soilbin_twin::compare {

using core::ConfigNode;
using core::Range;

namespace {

std::map<std::string, double> readParams(const ConfigNode& parent, const std::string& key) {
  std::map<std::string, double> out;
  if (!parent.has(key)) return out;
  const auto node = parent.child(key);
  for (const auto& k : node.keys()) out[k] = node.number(k, Range::any());
  return out;
}

void emitParams(YAML::Emitter& e, const std::map<std::string, double>& p) {
  e << YAML::Flow << YAML::BeginMap;
  for (const auto& [k, v] : p) e << YAML::Key << k << YAML::Value << v;
  e << YAML::EndMap;
}

}  // namespace

ModelLedger ModelLedger::open(const std::string& path) {
  ModelLedger l;
  l.path_ = path;
  if (!std::ifstream(path).good()) return l;
  auto root = ConfigNode::loadFile(path);
  if (root.text("format") != "soilbin_model_ledger")
    throw root.error("format", "must be soilbin_model_ledger");
  root.integer("version", Range::closed(1, 1));
  for (const auto& v : root.children("versions")) {
    ModelVersion m;
    m.id = v.text("id");
    m.parent = v.text("parent", "");
    m.description = v.text("description", "");
    m.dem_evaluations = static_cast<int>(v.integer("dem_evaluations", 0, Range::nonNegative()));
    for (const auto& e : v.children("effects")) m.effects.push_back({e.text("name"), readParams(e, "params")});
    m.base_params = readParams(v, "base_params");
    for (const auto& x : v.children("metrics"))
      m.metrics.push_back({x.text("name"), x.number("measured", Range::any()), x.number("simulated", Range::any()),
                           x.number("error", Range::any()), x.text("unit", ""), x.text("window", "")});
    if (l.find(m.id)) throw v.error("id", "duplicate version id '" + m.id + "'");
    if (!m.parent.empty() && !l.find(m.parent))
      throw v.error("parent", "unknown parent '" + m.parent + "' (parents come first)");
    l.versions_.push_back(std::move(m));
  }
  root.finish();
  return l;
}

void ModelLedger::append(const ModelVersion& v) {
  if (v.id.empty()) throw std::invalid_argument("ledger: version id is empty");
  if (find(v.id)) throw std::invalid_argument("ledger " + path_ + ": version id '" + v.id + "' exists already");
  if (!v.parent.empty() && !find(v.parent))
    throw std::invalid_argument("ledger " + path_ + ": parent '" + v.parent + "' of '" + v.id + "' is unknown");
  for (const auto& m : v.metrics)
    if (!std::isfinite(m.measured) || !std::isfinite(m.simulated) || !std::isfinite(m.error))
      throw std::invalid_argument("ledger: metric " + m.name + " of version " + v.id + " is not finite");
  versions_.push_back(v);
  if (path_.empty()) return;
  const std::string tmp = path_ + ".tmp";
  {
    std::ofstream out(tmp);
    out << toYaml();
    if (!out) {
      versions_.pop_back();
      throw std::runtime_error("ledger: cannot write " + tmp);
    }
  }
  if (std::rename(tmp.c_str(), path_.c_str()) != 0) {
    versions_.pop_back();
    throw std::runtime_error("ledger: cannot rename " + tmp + " to " + path_);
  }
}

const ModelVersion* ModelLedger::find(const std::string& id) const {
  for (const auto& v : versions_)
    if (v.id == id) return &v;
  return nullptr;
}

std::vector<std::string> ModelLedger::lineage(const std::string& id) const {
  std::vector<std::string> chain;
  const ModelVersion* v = find(id);
  if (!v) throw std::invalid_argument("ledger: unknown version '" + id + "'");
  while (v) {
    chain.insert(chain.begin(), v->id);
    v = v->parent.empty() ? nullptr : find(v->parent);
  }
  return chain;
}

std::vector<std::pair<std::string, double>> ModelLedger::errorHistory(const std::string& name,
                                                                     const std::string& window) const {
  std::vector<std::pair<std::string, double>> h;
  for (const auto& v : versions_)
    for (const auto& m : v.metrics)
      if (m.name == name && (window.empty() || m.window == window)) {
        h.emplace_back(v.id, m.error);
        break;
      }
  return h;
}

std::string ModelLedger::nextId() const { return "v" + std::to_string(versions_.size()); }

std::string ModelLedger::toYaml() const {
  YAML::Emitter e;
  e.SetDoublePrecision(12);
  e << YAML::BeginMap << YAML::Key << "format" << YAML::Value << "soilbin_model_ledger";
  e << YAML::Key << "version" << YAML::Value << 1;
  e << YAML::Key << "versions" << YAML::Value << YAML::BeginSeq;
  for (const auto& v : versions_) {
    e << YAML::BeginMap;
    e << YAML::Key << "id" << YAML::Value << v.id;
    e << YAML::Key << "parent" << YAML::Value << YAML::DoubleQuoted << v.parent;
    e << YAML::Key << "description" << YAML::Value << YAML::DoubleQuoted << v.description;
    e << YAML::Key << "dem_evaluations" << YAML::Value << v.dem_evaluations;
    e << YAML::Key << "effects" << YAML::Value << YAML::BeginSeq;
    for (const auto& f : v.effects) {
      e << YAML::Flow << YAML::BeginMap << YAML::Key << "name" << YAML::Value << f.name;
      e << YAML::Key << "params" << YAML::Value;
      emitParams(e, f.params);
      e << YAML::EndMap;
    }
    e << YAML::EndSeq;
    e << YAML::Key << "base_params" << YAML::Value;
    emitParams(e, v.base_params);
    e << YAML::Key << "metrics" << YAML::Value << YAML::BeginSeq;
    for (const auto& m : v.metrics) {
      e << YAML::Flow << YAML::BeginMap;
      e << YAML::Key << "name" << YAML::Value << m.name;
      e << YAML::Key << "measured" << YAML::Value << m.measured;
      e << YAML::Key << "simulated" << YAML::Value << m.simulated;
      e << YAML::Key << "error" << YAML::Value << m.error;
      e << YAML::Key << "unit" << YAML::Value << YAML::DoubleQuoted << m.unit;
      e << YAML::Key << "window" << YAML::Value << YAML::DoubleQuoted << m.window;
      e << YAML::EndMap;
    }
    e << YAML::EndSeq << YAML::EndMap;
  }
  e << YAML::EndSeq << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

}  // namespace soilbin_twin::compare
