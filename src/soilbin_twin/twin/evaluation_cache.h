// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// DEM work of a diagnosis is never lost and never reused wrongly: every finished twin
/// evaluation is stored in the run directory under a key made of everything it depends on,
/// and a rerun answers from there only when that key matches.

#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "soilbin_twin/compare/diagnosis.h"
#include "soilbin_twin/twin/pass_set.h"

namespace soilbin_twin::twin {

/// Named content digests of everything a twin evaluation depends on: the measured bags (the
/// cart motion the twin replays), the pass set and every file it reads (scenarios, scenes,
/// materials, tool meshes), the comparison config (cone areas of the signals) and the engine
/// (the bytes of this program and its soilbin libraries).
struct EvaluationInputs {
  std::vector<std::pair<std::string, std::string>> parts;  ///< (what, digest), in a fixed order

  static EvaluationInputs of(const PassSetConfig& set, const std::vector<std::string>& bags,
                             const std::string& compare_file);
  /// One digest of all parts.
  std::string digest() const;
  /// The parts that differ from `before` (added, removed or changed), readable.
  std::vector<std::string> changedFrom(const EvaluationInputs& before) const;

  /// `inputs.yaml` of a run directory (format soilbin_evaluation_inputs, version 1).
  void save(const std::string& path) const;
  /// Throws std::runtime_error naming the file when it is not such a file.
  static EvaluationInputs load(const std::string& path);
};

/// Digest of the running program and the soilbin libraries it has loaded: a rebuilt engine
/// never reuses an older engine's evaluations.
std::string engineDigest();

/// The folder of finished evaluations: one YAML file per (effects, seed) under the inputs
/// digest, named by the hash of its key and holding the key (a hash collision is a miss).
/// Written to a temporary name and renamed, so an interrupted write leaves no partial entry
/// and several processes may share the folder. Copies share one lock (threads of a process).
class EvaluationCache {
 public:
  EvaluationCache(std::string dir, std::string inputs_digest);
  /// Everything the evaluation depends on, as text: the inputs digest, the seed, each effect
  /// with its parameters (17 significant digits).
  std::string key(const std::vector<compare::EnabledEffect>& effects, unsigned seed) const;
  /// The entry's file name without the folder and extension (16 hex digits).
  static std::string entryName(const std::string& key);
  std::string file(const std::string& key) const;
  std::optional<compare::PassSignals> find(const std::string& key) const;
  void store(const std::string& key, const compare::PassSignals& signals) const;
  const std::string& dir() const { return dir_; }

 private:
  std::string dir_, inputs_digest_;
  std::shared_ptr<std::mutex> mutex_;
};

/// A TwinRunner that answers (effects, seed) from `dir` when an evaluation with the same
/// inputs digest ran before, and stores every evaluation it runs there (one YAML file each,
/// written to a temporary name and renamed, so an interrupted write leaves no partial entry).
/// `hits` (optional) counts the answers given from the cache.
compare::TwinRunner cachedTwinRunner(compare::TwinRunner twin, const std::string& dir, const std::string& inputs_digest,
                                     int* hits = nullptr);

}  // namespace soilbin_twin::twin
