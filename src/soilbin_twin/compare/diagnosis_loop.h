// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// The whole loop users come for, on any twin (TwinRunner): baseline twin → paper metrics →
/// where it fails → which effect is missing → add the top effect → calibrate → the error
/// table falls; every model version is kept in a ledger and written for the report.

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "soilbin_twin/compare/calibrator.h"
#include "soilbin_twin/compare/compare_config.h"
#include "soilbin_twin/compare/diagnosis.h"
#include "soilbin_twin/compare/model_ledger.h"
#include "soilbin_twin/compare/model_selection.h"
#include "soilbin_twin/compare/paper_metrics.h"
#include "soilbin_twin/compare/pass_signals.h"

namespace soilbin_twin::compare {

/// One catalog entry as the loop uses it: the candidate probed and calibrated, plus the
/// parameters it keeps fixed (e.g. depth_compaction's reference height at the bed surface).
struct CatalogEntry {
  CandidateEffect candidate;
  std::map<std::string, double> fixed_params;
};

/// config/diagnosis/*.yaml, section `diagnosis:`.
/// ```yaml
/// diagnosis:
///   compare_file: ../twin/compare_set_small.yaml   # CompareConfig (windows, noise, attribution)
///   pass_set_file: ../twin/pass_set_small.yaml     # the twin's scenarios (read by the twin)
///   baseline_seed: 101                             # bed seed of every model version
///   replicate_seeds: [102, 103, 104, 105, 106, 107]  # other beds: the noise floor
///   catalog:                                       # candidates (effects of dem/effects)
///     - {effect: depth_compaction, parameter: cohesion_gradient_j_per_m4, step: 2.0e+6,
///        lower: 0.0, upper: 4.0e+7, fixed: {reference_height_m: 0.11}}
///   calibrator: {algorithm: LN_BOBYQA, max_evaluations: 8, xtol_rel: 0.02}
///   selection: {top_k: 3, criterion: significance, min_odds: 20, ambiguity_odds: 3,
///               add_when_ambiguous: false, parallel: 1, scale_by_misfit: true}   # SelectionConfig
/// ```
/// The score test screens the catalog; the `top_k` screened candidates are calibrated and
/// the choice is made by calibrated fit (model_selection.h).
struct DiagnosisSetup {
  std::string source;
  std::string compare_file, pass_set_file;  ///< absolute after loading
  CompareConfig compare;
  DiagnosisPlan plan;
  std::vector<CatalogEntry> catalog;
  CalibratorConfig calibrator;
  SelectionConfig selection;

  /// What an EffectCheck refused: the parameter `key` (empty when the effect itself is
  /// unknown), and whether the key is not a parameter of the effect at all (otherwise its
  /// value is out of range).
  struct EffectRefusal {
    std::string key;
    bool key_unknown = false;
  };
  /// Checks one catalog effect with its parameters against the engine's effect registry
  /// (the compare layer does not know the engine): throws std::invalid_argument naming the
  /// effect, the key and the value, and fills `refusal`.
  using EffectCheck = std::function<void(const std::string& effect, const std::map<std::string, double>& params,
                                         EffectRefusal& refusal)>;
  /// Throws core::ConfigError naming file, key, value and allowed range. With `check`
  /// (twin::effectRegistryCheck()), every catalog entry is checked at its lower bound,
  /// step and upper bound, with its fixed parameters, before anything runs.
  static DiagnosisSetup loadFile(const std::string& path, const EffectCheck& check = {});
  /// Effect parameters of `e` with the catalog's fixed ones of the same effect added.
  std::vector<EnabledEffect> withFixed(const std::vector<EnabledEffect>& e) const;
};

/// What the loop produced (also written to the run directory).
struct LoopResult {
  std::vector<ModelVersion> versions;   ///< v0 baseline, v1 with the added effect (if any)
  DiagnosisResult diagnosis;
  SelectionResult selection;
  std::optional<EffectCalibration> calibration;  ///< the added effect's, when one was added
  std::vector<PaperMetrics> paper;      ///< per version
  int dem_evaluations = 0;              ///< twin runs made (memoised repeats not counted)
  std::string table;                    ///< the error table, as printed
};

/// What the loop tells a twin that spreads its evaluations over several processes
/// (twin/evaluation_farm.h) before each phase; both optional. The effects given are those the
/// twin will be called with (DiagnosisSetup::withFixed applied).
struct LoopSchedule {
  /// The screening's evaluations (screeningEvaluations()): independent, needed next.
  std::function<void(const std::vector<Evaluation>&)> screening;
  /// The calibrations about to run side by side, one per screened candidate, each as the
  /// effects of its first evaluation (the candidate at its step); the values change as the
  /// calibration goes, the effects and parameters named do not.
  std::function<void(const std::vector<std::vector<EnabledEffect>>&)> calibrations;
};

/// Runs the loop and writes `run_dir` (created): ledger.yaml, signals/measured.yaml,
/// signals/<id>.yaml, comparison/<id>.yaml (v0 with the attribution), selection.yaml (the
/// calibrated fits and their probabilities), calibration_log_<effect>.yaml (resumable).
/// `twin` is memoised: the same effects and seed are run once (thread-safe, so the
/// selection's calibrations may run side by side).
LoopResult runDiagnosisLoop(const DiagnosisSetup& setup, const PassSignals& measured, const TwinRunner& twin,
                            const std::string& run_dir, const std::function<void(const std::string&)>& progress = {},
                            const LoopSchedule& schedule = {});

/// The error table of the versions: metric | measured | one column per version (error %).
std::string errorTable(const std::vector<ModelVersion>& versions);

}  // namespace soilbin_twin::compare
