// SPDX-License-Identifier: MIT
#include "soilbin_twin/twin/pass_set.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <future>
#include <set>
#include <stdexcept>
#include <tuple>

#include "soilbin_twin/core/yaml_config.h"
#include "soilbin_twin/dem/bed_builder.h"
#include "soilbin_twin/dem/scene_config.h"
#include "soilbin_twin/twin/base_parameters.h"

namespace soilbin_twin::twin {
namespace fs = std::filesystem;

PassSetConfig PassSetConfig::loadFile(const std::string& path) {
  auto root = core::ConfigNode::loadFile(path);
  const auto n = root.child("pass_set");
  PassSetConfig s;
  s.source = path;
  const fs::path base = fs::path(path).parent_path();
  auto scenario = [&](const std::string& key) -> std::optional<TwinConfig> {
    if (!n.has(key)) return std::nullopt;
    const std::string p = n.text(key);
    const fs::path full = fs::path(p).is_absolute() ? fs::path(p) : base / p;
    if (!fs::is_regular_file(full)) throw n.error(key, "= '" + p + "' is not a readable file (looked for " + full.string() + ")");
    TwinConfig c = TwinConfig::loadFile(full.lexically_normal().string());
    if (c.tool != key) throw n.error(key, "= '" + p + "' is a '" + c.tool + "' scenario, not '" + key + "'");
    return c;
  };
  s.hp = scenario("hp");
  s.sweep = scenario("sweep");
  s.vp = scenario("vp");
  root.finish();
  if (!s.hp && !s.sweep && !s.vp) throw n.error("hp", "is missing: a pass set needs at least one of hp, sweep, vp");
  return s;
}

core::TruthRun mergeRuns(const core::TruthRun* hp, const core::TruthRun* sweep, const core::TruthRun* vp) {
  core::TruthRun out;
  out.source = "dem_twin";
  const core::TruthRun* rows = hp ? hp : sweep;
  std::string description;
  for (auto [name, run] : {std::pair{"hp", hp}, std::pair{"sweep", sweep}, std::pair{"vp", vp}}) {
    if (!run) continue;
    for (const auto& [k, v] : run->metadata) out.metadata[std::string(name) + "." + k] = v;
    description += (description.empty() ? "" : "; ") + run->description;
    out.tool_depth_m = run == rows ? run->tool_depth_m : out.tool_depth_m;
  }
  out.description = description;
  if (rows) {
    out.setPassColumn("x_m", rows->x());
    if (hp) {
      out.setPassColumn("hp_cone_force_n", hp->column("hp_cone_force_n"));
      if (hp->hasSensor())
        for (const char* c : {"sensor_x_m", "sensor_y_m", "sensor_z_m", "sensor_qw", "sensor_qx", "sensor_qy", "sensor_qz"})
          out.setPassColumn(c, hp->column(c));
    }
    if (sweep) {
      std::vector<double> f;
      for (double x : rows->x()) f.push_back(sweep->at("sweep_force_n", x));
      out.setPassColumn("sweep_force_n", f);
    }
  }
  if (vp)
    for (const auto& p : vp->vpPoints()) out.addVpPoint(p);
  return out;
}

core::TruthRun replayPassSet(const PassSetConfig& set, const core::PassRecord* horizontal,
                             const core::PassRecord* vertical, const TwinModel& model,
                             const std::function<void(const std::string&, const TwinProgress&)>& progress) {
  struct Job {
    const char* name;
    const TwinConfig* config;
    const core::PassRecord* pass;
    std::optional<core::TruthRun> run;
  };
  std::vector<Job> jobs;
  for (auto [name, c, pass] : {std::tuple{"hp", &set.hp, horizontal}, std::tuple{"sweep", &set.sweep, horizontal},
                               std::tuple{"vp", &set.vp, vertical}}) {
    if (!*c) continue;
    if (!pass)
      throw std::runtime_error(set.source + ": scenario '" + name + "' needs a " +
                               (std::string(name) == "vp" ? "vertical" : "horizontal") + " pass, none was given");
    jobs.push_back({name, &**c, pass, std::nullopt});
  }
  // Deposit each bed once (all threads), then replay the scenarios side by side, one thread
  // each: on two cores that beats one scenario after the other on two threads.
  std::set<std::string> deposited;
  for (const auto& j : jobs) {
    dem::SceneConfig scene = dem::loadSceneConfig(j.config->scene_file);
    if (model.bed_seed) scene.bed.seed = *model.bed_seed;
    scene.effects.clear();
    const std::string path = dem::bedCachePath(scene, j.config->bed_cache_dir);
    if (!deposited.insert(path).second) continue;
    std::filesystem::create_directories(j.config->bed_cache_dir);
    dem::loadOrDepositBed(scene, j.config->bed_cache_dir);
  }
  TwinModel single = model;
  if (jobs.size() > 1 && !single.threads) single.threads = 1;
  std::vector<std::future<core::TruthRun>> futures;
  for (auto& j : jobs) {
    futures.push_back(std::async(std::launch::async, [&, name = j.name, config = j.config, pass = j.pass]() {
      std::function<void(const TwinProgress&)> report;
      if (progress) report = [&, name](const TwinProgress& p) { progress(name, p); };
      return replayPass(*config, *pass, report, 5.0, single);
    }));
  }
  for (size_t k = 0; k < jobs.size(); ++k) jobs[k].run = futures[k].get();  // rethrows a failed replay
  const core::TruthRun *hp = nullptr, *sweep = nullptr, *vp = nullptr;
  for (const auto& j : jobs) {
    const std::string n = j.name;
    (n == "hp" ? hp : n == "sweep" ? sweep : vp) = &*j.run;
  }
  return mergeRuns(hp, sweep, vp);
}

compare::DiagnosisSetup::EffectCheck effectRegistryCheck() {
  return [](const std::string& effect, const std::map<std::string, double>& params,
            compare::DiagnosisSetup::EffectRefusal& refusal) {
    if (compare::isBaseCandidate(effect)) {  // its parameter names a base parameter; its range is checked on the scenes
      for (const auto& [name, value] : params) {
        refusal.key = name;
        refusal.key_unknown = true;
        checkBaseParameterName(name);  // throws, naming the allowed ones
      }
      refusal = {};
      return;
    }
    try {
      dem::parseEffectSpec(effect, params);
    } catch (const dem::EffectSpecError& e) {
      refusal.key = e.key;
      if (!e.key.empty()) {
        const auto known = dem::makeContactEffect(effect)->parameters();
        refusal.key_unknown = std::none_of(known.begin(), known.end(), [&](const auto& p) { return p.name == e.key; });
      }
      throw;
    }
  };
}

compare::TwinRunner demTwinRunner(const PassSetConfig& set, const core::PassRecord* horizontal,
                                  const core::PassRecord* vertical, double hp_cone_area_m2, double vp_cone_area_m2,
                                  const std::function<void(const std::string&)>& progress) {
  return [=](const std::vector<compare::EnabledEffect>& effects, unsigned seed) {
    TwinModel model;
    model.bed_seed = seed;
    for (const auto& e : effects) {
      if (compare::isBaseCandidate(e.name)) model.base_changes.insert(e.params.begin(), e.params.end());
      else model.effects.push_back(dem::parseEffectSpec(e.name, e.params));
    }
    const auto t0 = std::chrono::steady_clock::now();
    const auto run = replayPassSet(set, horizontal, vertical, model);
    if (progress) {
      char buf[128];
      std::snprintf(buf, sizeof(buf), "    (DEM pass set on bed seed %u: %.1f s)", seed,
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      progress(buf);
    }
    return compare::PassSignals::fromTruthRun(run, hp_cone_area_m2, vp_cone_area_m2);
  };
}

}  // namespace soilbin_twin::twin
