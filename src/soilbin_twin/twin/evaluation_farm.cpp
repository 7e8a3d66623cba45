// SPDX-License-Identifier: MIT
#include "soilbin_twin/twin/evaluation_farm.h"

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>

#include "soilbin_twin/core/digest.h"

namespace soilbin_twin::twin {
namespace fs = std::filesystem;

namespace {

std::optional<std::string> env(const char* name) {
  const char* v = std::getenv(name);
  if (!v) return std::nullopt;
  return std::string(v);
}

int nonNegativeInteger(const char* name, const std::string& value) {
  std::size_t used = 0;
  long v = -1;
  try {
    v = std::stol(value, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != value.size() || value.empty() || v < 0 || v > 1000000)
    throw std::runtime_error(std::string("farm: ") + name + " = '" + value + "' is not an integer in 0 .. 1000000");
  return static_cast<int>(v);
}

/// Writes `content` to `path` under a temporary name, then renames it: a reader on any node
/// sees the whole file or none.
void writeWhole(const fs::path& path, const std::string& content) {
  fs::create_directories(path.parent_path());
  const fs::path tmp = path.string() + ".part." + std::to_string(::getpid());
  {
    std::ofstream f(tmp);
    f << content << "\n";
    if (!f) throw std::runtime_error(tmp.string() + ": cannot write");
  }
  fs::rename(tmp, path);
}

/// The file at `path` when it belongs to the farm run `run_id` (an earlier run's is not there).
std::optional<YAML::Node> ofThisRun(const fs::path& path, const std::string& run_id) {
  if (!fs::exists(path)) return std::nullopt;
  try {
    YAML::Node n = YAML::LoadFile(path.string());
    if (n["run"].as<std::string>("") == run_id) return n;
  } catch (const std::exception&) {  // being replaced right now: not there yet
  }
  return std::nullopt;
}

/// What a calibration changes and what it keeps: the effects and the parameters they set,
/// without the values.
std::string signature(const std::vector<compare::EnabledEffect>& effects) {
  std::string s;
  for (const auto& e : effects) {
    s += e.name + "(";
    for (const auto& [p, v] : e.params) s += p + ",";
    s += ")";
  }
  return s;
}

}  // namespace

FarmMember FarmMember::fromEnvironment() {
  struct Source {
    const char* rank;
    const char* size;
  };
  FarmMember m;
  for (const Source s : {Source{"SOILBIN_FARM_RANK", "SOILBIN_FARM_SIZE"}, Source{"OMPI_COMM_WORLD_RANK", "OMPI_COMM_WORLD_SIZE"},
                         Source{"PMI_RANK", "PMI_SIZE"}}) {
    const auto rank = env(s.rank);
    if (!rank) continue;
    const auto size = env(s.size);
    if (!size) throw std::runtime_error(std::string("farm: ") + s.rank + " is set but " + s.size + " is not");
    m.rank = nonNegativeInteger(s.rank, *rank);
    m.size = nonNegativeInteger(s.size, *size);
    m.source = std::string(s.rank) + "/" + s.size;
    if (m.size < 1 || m.rank >= m.size)
      throw std::runtime_error(std::string("farm: ") + s.rank + " = " + *rank + " must lie in 0 .. " + s.size +
                               " - 1 = " + std::to_string(m.size - 1));
    break;
  }
  if (const auto id = env("SOILBIN_FARM_RUN")) m.run_id = *id;
  else if (const auto ns = env("PMIX_NAMESPACE")) m.run_id = "pmix " + *ns;
  else if (const auto job = env("OMPI_MCA_ess_base_jobid")) m.run_id = "ompi " + *job;
  else if (const auto sj = env("SLURM_JOB_ID")) m.run_id = "slurm " + *sj + "." + env("SLURM_STEP_ID").value_or("");
  if (m.farmed() && m.run_id.empty())
    throw std::runtime_error("farm: " + std::to_string(m.size) + " processes (" + m.source +
                             ") but no run id: set SOILBIN_FARM_RUN to the same value in every process, another in the "
                             "next run (e.g. mpiexec -env SOILBIN_FARM_RUN $(date +%s) ...)");
  return m;
}

struct EvaluationFarm::State {
  FarmMember me;
  EvaluationCache cache;
  compare::TwinRunner dem;
  fs::path dir;
  std::function<void()> check_peers;
  std::mutex mutex;                          // guards the maps and the tally
  std::map<std::string, int> owner_of_key;   // the screening's evaluations
  std::map<std::string, int> owner_of_kind;  // the calibrations', by signature()
  Tally tally;

  State(FarmMember m, EvaluationCache c, compare::TwinRunner d, fs::path f, std::function<void()> peers)
      : me(std::move(m)), cache(std::move(c)), dem(std::move(d)), dir(std::move(f)), check_peers(std::move(peers)) {}

  fs::path failureFile(const std::string& key) const { return dir / "failed" / (EvaluationCache::entryName(key) + ".yaml"); }
  fs::path rankFile(int rank, const char* what) const {
    return dir / ("rank_" + std::to_string(rank) + "." + what + ".yaml");
  }

  int owner(const std::string& key, const std::vector<compare::EnabledEffect>& effects) {
    std::lock_guard<std::mutex> lock(mutex);
    if (auto it = owner_of_key.find(key); it != owner_of_key.end()) return it->second;
    if (auto it = owner_of_kind.find(signature(effects)); it != owner_of_kind.end()) return it->second;
    return static_cast<int>(core::fnv1a64(key) % static_cast<uint64_t>(me.size));
  }

  /// The message of this run's failed evaluation `key`, if it failed.
  std::optional<std::string> failure(const std::string& key) const {
    const auto n = ofThisRun(failureFile(key), me.run_id);
    if (!n || (*n)["key"].as<std::string>("") != key) return std::nullopt;
    return (*n)["error"].as<std::string>("");
  }

  void stopIfAnotherFailed() const {
    for (int r = 0; r < me.size; ++r) {
      if (r == me.rank) continue;
      if (const auto n = ofThisRun(rankFile(r, "failed"), me.run_id))
        throw std::runtime_error("farm rank " + std::to_string(r) + " of " + std::to_string(me.size) +
                                 " stopped: " + (*n)["error"].as<std::string>("") +
                                 (r > 0 ? " (its log: " + EvaluationFarm::memberLogFile(dir.parent_path().string(), r) + ")" : ""));
    }
    if (check_peers) check_peers();
  }

  compare::PassSignals compute(const std::string& key, const std::vector<compare::EnabledEffect>& effects, unsigned seed) {
    compare::PassSignals signals;
    try {
      signals = dem(effects, seed);
    } catch (const std::exception& e) {
      YAML::Emitter out;
      out << YAML::BeginMap << YAML::Key << "run" << YAML::Value << me.run_id << YAML::Key << "rank" << YAML::Value
          << me.rank << YAML::Key << "key" << YAML::Value << YAML::DoubleQuoted << key << YAML::Key << "error"
          << YAML::Value << YAML::DoubleQuoted << e.what() << YAML::EndMap;
      writeWhole(failureFile(key), out.c_str());
      throw;
    }
    cache.store(key, signals);
    std::lock_guard<std::mutex> lock(mutex);
    ++tally.computed;
    return signals;
  }

  compare::PassSignals evaluate(const std::vector<compare::EnabledEffect>& effects, unsigned seed) {
    const std::string key = cache.key(effects, seed);
    const auto read = [&](compare::PassSignals s) {
      std::lock_guard<std::mutex> lock(mutex);
      ++tally.read;
      return s;
    };
    if (auto found = cache.find(key)) return read(std::move(*found));
    if (auto why = failure(key)) throw std::runtime_error(*why);
    const int owner_rank = owner(key, effects);
    if (owner_rank == me.rank) return compute(key, effects, seed);
    const auto t0 = std::chrono::steady_clock::now();
    const auto waited = [&] {
      std::lock_guard<std::mutex> lock(mutex);
      tally.waited_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    };
    for (;;) {
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
      if (auto found = cache.find(key)) {
        waited();
        return read(std::move(*found));
      }
      if (auto why = failure(key)) {
        waited();
        throw std::runtime_error(*why);
      }
      stopIfAnotherFailed();
      if (ofThisRun(rankFile(owner_rank, "done"), me.run_id) && !cache.find(key)) {
        waited();  // its owner finished without it (resumed from a calibration log)
        return compute(key, effects, seed);
      }
    }
  }
};

EvaluationFarm::EvaluationFarm(FarmMember me, EvaluationCache cache, compare::TwinRunner dem, std::string farm_dir,
                               std::function<void()> check_peers)
    : state_(std::make_shared<State>(std::move(me), std::move(cache), std::move(dem), fs::path(farm_dir),
                                     std::move(check_peers))) {
  if (!state_->dem) throw std::invalid_argument("EvaluationFarm: no twin");
}

compare::TwinRunner EvaluationFarm::runner() const {
  return [s = state_](const std::vector<compare::EnabledEffect>& effects, unsigned seed) { return s->evaluate(effects, seed); };
}

compare::LoopSchedule EvaluationFarm::schedule() const {
  compare::LoopSchedule l;
  l.screening = [s = state_](const std::vector<compare::Evaluation>& batch) {
    std::vector<std::size_t> mine;
    {
      std::lock_guard<std::mutex> lock(s->mutex);
      for (std::size_t i = 0; i < batch.size(); ++i) {
        const int owner = static_cast<int>(i % static_cast<std::size_t>(s->me.size));
        s->owner_of_key.emplace(s->cache.key(batch[i].effects, batch[i].seed), owner);
        if (owner == s->me.rank) mine.push_back(i);
      }
    }
    for (std::size_t i : mine) {
      try {
        s->evaluate(batch[i].effects, batch[i].seed);
      } catch (const std::exception&) {
        // recorded in failed/; the loop asks for it again and gets the same message
      }
    }
  };
  l.calibrations = [s = state_](const std::vector<std::vector<compare::EnabledEffect>>& first) {
    std::lock_guard<std::mutex> lock(s->mutex);
    for (std::size_t k = 0; k < first.size(); ++k)
      s->owner_of_kind.emplace(signature(first[k]), static_cast<int>(k % static_cast<std::size_t>(s->me.size)));
  };
  return l;
}

void EvaluationFarm::finished() const {
  const Tally t = tally();
  YAML::Emitter out;
  out << YAML::BeginMap << YAML::Key << "run" << YAML::Value << state_->me.run_id << YAML::Key << "rank" << YAML::Value
      << state_->me.rank << YAML::Key << "computed" << YAML::Value << t.computed << YAML::Key << "read" << YAML::Value
      << t.read << YAML::Key << "waited_s" << YAML::Value << t.waited_s << YAML::EndMap;
  writeWhole(state_->rankFile(state_->me.rank, "done"), out.c_str());
}

void EvaluationFarm::failed(const std::string& why) const {
  YAML::Emitter out;
  out << YAML::BeginMap << YAML::Key << "run" << YAML::Value << state_->me.run_id << YAML::Key << "rank" << YAML::Value
      << state_->me.rank << YAML::Key << "error" << YAML::Value << YAML::DoubleQuoted << why << YAML::EndMap;
  writeWhole(state_->rankFile(state_->me.rank, "failed"), out.c_str());
}

void EvaluationFarm::waitForOthers() const {
  for (int r = 0; r < state_->me.size; ++r) {
    if (r == state_->me.rank) continue;
    while (!ofThisRun(state_->rankFile(r, "done"), state_->me.run_id)) {
      state_->stopIfAnotherFailed();
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
  }
}

EvaluationFarm::Tally EvaluationFarm::tally() const {
  std::lock_guard<std::mutex> lock(state_->mutex);
  return state_->tally;
}

const FarmMember& EvaluationFarm::member() const { return state_->me; }

std::vector<std::string> EvaluationFarm::report() const {
  std::vector<std::string> lines;
  for (int r = 0; r < state_->me.size; ++r)
    if (const auto n = ofThisRun(state_->rankFile(r, "done"), state_->me.run_id)) {
      char line[160];
      std::snprintf(line, sizeof(line), "rank %d: %d evaluations computed, %d read from the run directory, %.0f s waiting",
                    r, (*n)["computed"].as<int>(0), (*n)["read"].as<int>(0), (*n)["waited_s"].as<double>(0.0));
      lines.emplace_back(line);
    }
  return lines;
}

std::string EvaluationFarm::memberRunDir(const std::string& run_dir, int rank) {
  return rank == 0 ? run_dir : (fs::path(run_dir) / "farm" / ("rank_" + std::to_string(rank))).string();
}

std::string EvaluationFarm::memberLogFile(const std::string& run_dir, int rank) {
  return (fs::path(run_dir) / "farm" / ("rank_" + std::to_string(rank) + ".log")).string();
}

}  // namespace soilbin_twin::twin
