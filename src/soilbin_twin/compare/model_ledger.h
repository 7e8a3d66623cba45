// SPDX-License-Identifier: MIT
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "soilbin_twin/compare/metric.h"

namespace soilbin_twin::compare {

/// One effect enabled in a model version, with its parameter values [units in the names].
struct EnabledEffect {
  std::string name;                       ///< registry name, e.g. "depth_compaction"
  std::map<std::string, double> params;   ///< e.g. {density_gradient_per_m: 0.8}
};

/// One model version: which effects, which parameters, every metric it scored.
struct ModelVersion {
  std::string id;           ///< unique, e.g. "v0", "v1"
  std::string parent;       ///< id of the version it was derived from ("" for the root)
  std::string description;  ///< e.g. "baseline", "+depth_compaction calibrated"
  std::vector<EnabledEffect> effects;
  std::map<std::string, double> base_params;  ///< base parameters changed by calibration
  std::vector<Metric> metrics;
  int dem_evaluations = 0;  ///< DEM runs spent to make this version
};

/// Append-only ledger of model versions, persisted as YAML next to a run.
///
/// File format `soilbin_model_ledger`, version 1:
/// ```yaml
/// format: soilbin_model_ledger
/// version: 1
/// versions:
///   - id: v0
///     parent: ""
///     description: baseline
///     dem_evaluations: 1
///     effects: []                       # or [{name: depth_compaction, params: {k: 0.5}}]
///     base_params: {}
///     metrics:
///       - {name: horizontal_cpr_rel_error, measured: 1.0e+6, simulated: 8.1e+5,
///          error: 19.0, unit: Pa, window: steady}
/// ```
/// Versions are never changed or removed: append() checks the id is new and the parent
/// exists, then rewrites the file atomically (write to `<path>.tmp`, rename).
class ModelLedger {
 public:
  /// Open `path`: load it when it exists (throws core::ConfigError on a bad file), else an
  /// empty ledger that append() will create.
  static ModelLedger open(const std::string& path);

  /// Add `v` and save. Throws std::invalid_argument when the id is empty or taken, the
  /// parent is unknown, or a metric value is not finite.
  void append(const ModelVersion& v);

  const std::vector<ModelVersion>& versions() const { return versions_; }
  /// The version with `id`, or nullptr.
  const ModelVersion* find(const std::string& id) const;
  /// Ids from the root to `id` (following parents); throws when `id` is unknown.
  std::vector<std::string> lineage(const std::string& id) const;
  /// (version id, error of metric `name` with `window`) in append order, for every version
  /// that has it: the error history drawn by the panel and the report.
  std::vector<std::pair<std::string, double>> errorHistory(const std::string& name,
                                                           const std::string& window = "") const;
  /// The id a new version should get: "v<number of versions>".
  std::string nextId() const;

  const std::string& path() const { return path_; }
  std::string toYaml() const;

 private:
  std::string path_;
  std::vector<ModelVersion> versions_;
};

}  // namespace soilbin_twin::compare
