// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Which effect is missing, decided by calibrated fit: each screened candidate's parameter is
/// calibrated, and the candidates (the baseline among them) are compared by their whitened
/// residuals after calibration, with a penalty per parameter, as probabilities.

#include <functional>
#include <string>
#include <vector>

#include "soilbin_twin/compare/calibrator.h"
#include "soilbin_twin/compare/diagnosis.h"

namespace soilbin_twin::compare {

/// config/diagnosis/*.yaml, `diagnosis.selection`.
struct SelectionConfig {
  /// Candidates calibrated: the `top_k` best score-test ranks among those that move the twin
  /// towards the measurement (CandidateScore::helps).
  int top_k = 3;
  /// Penalty per calibrated parameter in the information criterion IC = χ² + p·penalty:
  /// `significance` the screening's score threshold t² (Student-t with ν = replicates − 1
  /// at the attribution's significance_sigma: the noise floor is estimated from few beds, so
  /// a parameter fitted to bed noise alone lowers χ² by about that much at worst), `bic`
  /// ln(n) for n residual components (Schwarz 1978), `aic` 2 (Akaike 1974). With an
  /// estimated covariance the last two let one parameter fitted to bed noise win: on the
  /// tiny bed's clean control capillary cohesion lowered χ² from 29.4 to 12.7 (BIC penalty
  /// 3.3, threshold t² = 29.5).
  std::string criterion = "significance";
  /// An effect is added only when its probability is at least this many times the
  /// baseline's (odds; 20 ⇔ ΔIC ≥ 6).
  double min_odds = 20.0;
  /// The best two candidates are ambiguous when their odds are below this.
  double ambiguity_odds = 3.0;
  /// Add the best of an ambiguous pair anyway (the verdict still names both).
  bool add_when_ambiguous = false;
  /// Calibrations that run at once (each in its own thread; the twin must be thread-safe).
  int parallel = 1;
  /// When even the best model's χ² exceeds its degrees of freedom n − p, the noise floor
  /// understates the scatter the data show: divide every χ² by that ratio (the Birge ratio,
  /// only ever > 1) before the probabilities, so they are not overconfident.
  bool scale_by_misfit = true;
  std::vector<std::string> validate() const;
};

/// One model of the comparison: the baseline (no parameter) or a calibrated candidate.
struct SelectedModel {
  std::string effect;          ///< "" for the baseline
  std::string parameter;
  double value = 0.0;          ///< calibrated parameter [parameter unit]
  int parameters = 0;          ///< 0 for the baseline, 1 for an effect
  double chi2 = 0.0;           ///< whitened residual χ² after calibration
  double ic = 0.0;             ///< χ²/misfit_scale + parameters·penalty
  double probability = 0.0;    ///< exp(−IC/2) normalised over the models compared
  int evaluations = 0;         ///< DEM evaluations its calibration made
  bool failed = false;         ///< every evaluation failed (left out of the comparison)
  std::string failure;
  ResidualVector residual;     ///< d after calibration (valid: the components compared)
  std::vector<EnabledEffect> effects;  ///< the model's effects (plan.enabled + this one)
  CalibrationResult calibration;
  /// "baseline", the effect's name, or "base recalibration (<parameter>)" for the base
  /// candidate (isBaseCandidate): never named as a physical effect.
  std::string name() const { return effect.empty() ? "baseline" : candidateName(effect, parameter); }
};

/// A component where the two best models differ most (whitened by the noise floor).
struct ModelDifference {
  std::string component;
  double sigma = 0.0;  ///< (d_best − d_second)/σ_i on that component
};

struct SelectionResult {
  std::vector<SelectedModel> models;  ///< by probability, descending (failed ones last)
  int dof = 0;                        ///< residual components compared
  double penalty = 0.0;               ///< per parameter
  double misfit_scale = 1.0;          ///< χ² of the best model over its dof, when > 1 and used
  /// The best model is an effect whose odds against the baseline reach min_odds.
  bool effect_beats_baseline = false;
  /// The best two models are within ambiguity_odds of each other.
  bool ambiguous = false;
  std::vector<ModelDifference> differences;  ///< best vs second, largest first (at most 5)
  std::string chosen;                 ///< effect to add, or kBaseCandidate (recalibrate the base); "" = none
  std::string verdict;                ///< one readable paragraph
};

/// The candidates selectModel() calibrates, in its order: the best `selection.top_k` of the
/// score-test ranking among those that move the twin the right way and are detectable.
std::vector<const CandidateEffect*> screenedCandidates(const DiagnosisResult& diagnosis, const DiagnosisPlan& plan,
                                                       const SelectionConfig& selection);

/// Calibrates the screened candidates of `diagnosis` (their score-test ranking) and compares
/// them with the baseline as above. `twin` and `diagnosis` as in calibrateEffect(); the log of
/// candidate k goes to `log_dir`/calibration_log_<effect>.yaml, or
/// calibration_log_<effect>_beds<n>.yaml with plan.calibration_beds n > 1 ("" = none); a base
/// candidate's is calibration_log_base_<parameter>[_beds<n>].yaml.
SelectionResult selectModel(const PassSignals& measured, const TwinRunner& twin, const DiagnosisResult& diagnosis,
                            const DiagnosisPlan& plan, const CompareConfig& config, const CalibratorConfig& calibrator,
                            const SelectionConfig& selection, const std::string& log_dir = "",
                            const std::function<void(const std::string&)>& progress = {});

}  // namespace soilbin_twin::compare
