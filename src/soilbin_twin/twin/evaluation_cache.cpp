// SPDX-License-Identifier: MIT
#include "soilbin_twin/twin/evaluation_cache.h"

#include <link.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "soilbin_twin/core/digest.h"

namespace soilbin_twin::twin {
namespace fs = std::filesystem;

namespace {

int collectLibrary(struct dl_phdr_info* info, size_t, void* data) {
  const std::string name = info->dlpi_name ? info->dlpi_name : "";
  if (name.find("libsoilbin_") != std::string::npos) static_cast<std::vector<std::string>*>(data)->push_back(name);
  return 0;
}

}  // namespace

std::string engineDigest() {
  std::vector<std::string> files{"/proc/self/exe"};
  dl_iterate_phdr(collectLibrary, &files);
  uint64_t h = 1469598103934665603ull;
  for (const auto& f : files) h = core::fnv1a64(core::fileDigest(f), h);
  return core::hex16(h);
}

EvaluationInputs EvaluationInputs::of(const PassSetConfig& set, const std::vector<std::string>& bags,
                                      const std::string& compare_file) {
  EvaluationInputs in;
  const auto add = [&](const std::string& what, const std::string& file) {
    in.parts.emplace_back(what + " " + file, core::fileDigest(file));
  };
  for (const auto& b : bags) add("bag", b);
  add("pass set", set.source);
  for (const auto* t : {&set.hp, &set.sweep, &set.vp}) {
    if (!*t) continue;
    for (const auto& [what, file] : (**t).inputFiles()) add((**t).tool + " " + what, file);
  }
  add("comparison config", compare_file);
  in.parts.emplace_back("engine (this program and its soilbin libraries)", engineDigest());
  return in;
}

std::string EvaluationInputs::digest() const {
  uint64_t h = 1469598103934665603ull;
  for (const auto& [what, d] : parts) h = core::fnv1a64(what + "=" + d + "\n", h);
  return core::hex16(h);
}

std::vector<std::string> EvaluationInputs::changedFrom(const EvaluationInputs& before) const {
  std::vector<std::string> out;
  const auto find = [](const EvaluationInputs& in, const std::string& what) -> const std::string* {
    for (const auto& [w, d] : in.parts)
      if (w == what) return &d;
    return nullptr;
  };
  for (const auto& [what, d] : parts) {
    const std::string* old = find(before, what);
    if (!old) out.push_back(what + " (new)");
    else if (*old != d) out.push_back(what + " (changed)");
  }
  for (const auto& [what, d] : before.parts)
    if (!find(*this, what)) out.push_back(what + " (no longer used)");
  return out;
}

void EvaluationInputs::save(const std::string& path) const {
  YAML::Emitter e;
  e << YAML::BeginMap << YAML::Key << "format" << YAML::Value << "soilbin_evaluation_inputs" << YAML::Key << "version"
    << YAML::Value << 1 << YAML::Key << "digest" << YAML::Value << digest() << YAML::Key << "parts" << YAML::Value
    << YAML::BeginSeq;
  for (const auto& [what, d] : parts)
    e << YAML::Flow << YAML::BeginMap << YAML::Key << "what" << YAML::Value << what << YAML::Key << "digest"
      << YAML::Value << d << YAML::EndMap;
  e << YAML::EndSeq << YAML::EndMap;
  std::ofstream f(path);
  f << e.c_str() << "\n";
  if (!f) throw std::runtime_error(path + ": cannot write the evaluation inputs");
}

EvaluationInputs EvaluationInputs::load(const std::string& path) {
  EvaluationInputs in;
  try {
    const YAML::Node root = YAML::LoadFile(path);
    if (root["format"].as<std::string>("") != "soilbin_evaluation_inputs" || root["version"].as<int>(0) != 1)
      throw std::runtime_error("not a soilbin_evaluation_inputs version 1 file");
    for (const auto& p : root["parts"]) in.parts.emplace_back(p["what"].as<std::string>(), p["digest"].as<std::string>());
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  return in;
}

EvaluationCache::EvaluationCache(std::string dir, std::string inputs_digest)
    : dir_(std::move(dir)), inputs_digest_(std::move(inputs_digest)), mutex_(std::make_shared<std::mutex>()) {}

std::string EvaluationCache::key(const std::vector<compare::EnabledEffect>& effects, unsigned seed) const {
  std::ostringstream key;
  key << "inputs " << inputs_digest_ << " | seed " << seed;
  char buf[64];
  for (const auto& e : effects) {
    key << " | " << e.name;
    for (const auto& [p, v] : e.params) {
      std::snprintf(buf, sizeof(buf), "%.17g", v);
      key << " " << p << "=" << buf;
    }
  }
  return key.str();
}

std::string EvaluationCache::entryName(const std::string& key) { return core::hex16(core::fnv1a64(key)); }

std::string EvaluationCache::file(const std::string& key) const { return (fs::path(dir_) / (entryName(key) + ".yaml")).string(); }

std::optional<compare::PassSignals> EvaluationCache::find(const std::string& key) const {
  const std::string path = file(key);
  std::lock_guard<std::mutex> lock(*mutex_);
  if (!fs::exists(path)) return std::nullopt;
  const YAML::Node entry = YAML::LoadFile(path);
  if (entry["key"].as<std::string>("") != key) return std::nullopt;  // another key with the same hash
  return compare::PassSignals::fromYaml(YAML::Dump(entry["signals"]), path);
}

void EvaluationCache::store(const std::string& key, const compare::PassSignals& signals) const {
  YAML::Emitter e;
  e << YAML::BeginMap << YAML::Key << "key" << YAML::Value << YAML::DoubleQuoted << key << YAML::Key << "signals"
    << YAML::Value << YAML::Load(signals.toYaml("evaluation", key, 17)) << YAML::EndMap;
  const fs::path path = file(key);
  std::lock_guard<std::mutex> lock(*mutex_);
  fs::create_directories(dir_);
  // a unique temporary name per process: several processes of a farm store into one folder
  const fs::path tmp = path.string() + ".part." + std::to_string(::getpid());
  {
    std::ofstream f(tmp);
    f << e.c_str() << "\n";
    if (!f) throw std::runtime_error(tmp.string() + ": cannot store the evaluation");
  }
  fs::rename(tmp, path);
}

compare::TwinRunner cachedTwinRunner(compare::TwinRunner twin, const std::string& dir, const std::string& inputs_digest,
                                     int* hits) {
  const EvaluationCache cache(dir, inputs_digest);
  return [twin = std::move(twin), cache, hits](const std::vector<compare::EnabledEffect>& effects, unsigned seed) {
    const std::string key = cache.key(effects, seed);
    if (auto found = cache.find(key)) {
      if (hits) ++*hits;
      return *found;
    }
    const compare::PassSignals signals = twin(effects, seed);
    cache.store(key, signals);
    return signals;
  };
}

}  // namespace soilbin_twin::twin
