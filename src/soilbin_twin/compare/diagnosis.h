// SPDX-License-Identifier: MIT
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "soilbin_twin/compare/attribution.h"
#include "soilbin_twin/compare/calibrator.h"
#include "soilbin_twin/compare/model_ledger.h"
#include "soilbin_twin/compare/pass_signals.h"

namespace soilbin_twin::compare {

/// Runs the twin (the DEM, or any stand-in) with `effects` switched on (empty = baseline)
/// on the bed made from `seed`, and returns its signals. May throw for a failed run.
using TwinRunner = std::function<PassSignals(const std::vector<EnabledEffect>& effects, unsigned seed)>;

/// One twin evaluation: the effects switched on and the bed seed (a TwinRunner's arguments).
struct Evaluation {
  std::vector<EnabledEffect> effects;
  unsigned seed = 0;
};

/// One candidate of the effect catalog, probed through one parameter.
struct CandidateEffect {
  std::string effect;     ///< registry name, or kBaseCandidate
  std::string parameter;  ///< the parameter probed and calibrated
  double step = 0.0;      ///< small value used for the fingerprint [parameter unit]
  double lower = 0.0, upper = 1.0;  ///< calibration bounds [parameter unit]
};

/// Which runs a diagnosis makes: 1 baseline + replicates + `fingerprint_beds` per candidate,
/// all on `baseline_seed` except the replicates (common random numbers for the fingerprints).
struct DiagnosisPlan {
  unsigned baseline_seed = 1;
  std::vector<unsigned> replicate_seeds = {2, 3, 4, 5, 6, 7};
  /// Beds each fingerprint is measured on: the baseline's and the first replicates' that ran
  /// (DiagnosisResult::beds; their runs without the effect are made anyway); the fingerprint
  /// is the mean of the paired differences, so the scatter of its runs falls as 1/beds.
  /// 1 .. 1 + replicates.
  int fingerprint_beds = 1;
  /// Beds each calibration evaluation, and each model the calibrated fit compares, is the
  /// mean over (the same beds, in the same order): one chaotic run per evaluation makes the
  /// χ² of neighbouring parameter values differ by bed noise. 1 .. 1 + replicates.
  int calibration_beds = 1;
  std::vector<CandidateEffect> candidates;
  /// Effects already in the model (kept on in every run, e.g. after an earlier round).
  std::vector<EnabledEffect> enabled;
  /// Throws std::invalid_argument naming the problem (no candidates, zero step, a
  /// replicate seed equal to the baseline's, bounds not containing the step).
  void validate(int min_replicates) const;
};

struct DiagnosisResult {
  ResidualVector baseline;            ///< d of the baseline twin
  NoiseFloor noise;
  std::vector<Fingerprint> fingerprints;
  AttributionResult attribution;
  int twin_runs = 0;                  ///< twin (DEM) evaluations spent
  /// Runs that failed (a blown-up DEM, ...): "replicate seed 5: <why>", "fingerprint
  /// <effect>: <why>". A failed replicate is left out of the noise floor (the diagnosis
  /// stops if fewer than min_replicates remain); a failed candidate is left out of the
  /// attribution. A failed baseline stops the diagnosis.
  std::vector<std::string> failures;
  /// The beds whose runs without an effect finished: the baseline's seed, then the
  /// replicates' in plan order (a failed replicate is not among them).
  std::vector<unsigned> bed_seeds;
  /// The first `n` of bed_seeds (all of them when fewer ran): the beds of fingerprints and
  /// calibrations (DiagnosisPlan::fingerprint_beds, calibration_beds).
  std::vector<unsigned> beds(int n) const;
};

/// `base` with `c`'s parameter set to `value`: c's effect added, or its parameter changed where
/// `base` has the effect already.
std::vector<EnabledEffect> withEffect(std::vector<EnabledEffect> base, const CandidateEffect& c, double value);

/// The evaluations diagnose() makes, in its order, when every run finishes: the baseline, the
/// replicates, each candidate's fingerprint on the first fingerprint_beds beds. None depends on
/// another's result, so a farm (twin/evaluation_farm.h) may run them side by side.
std::vector<Evaluation> screeningEvaluations(const DiagnosisPlan& plan);

/// Baseline → replicates → fingerprints → attribution (attribution.h); failed replicate and
/// fingerprint runs are reported in `failures` and left out. Progress lines go to
/// `progress` when given.
DiagnosisResult diagnose(const PassSignals& measured, const TwinRunner& twin, const DiagnosisPlan& plan,
                         const CompareConfig& config,
                         const std::function<void(const std::string&)>& progress = {});

struct EffectCalibration {
  CandidateEffect candidate;
  CalibrationResult calibration;  ///< best_x[0] is the calibrated parameter
  std::vector<EnabledEffect> effects;  ///< plan.enabled plus the calibrated candidate
};

/// Switch `candidate` on and calibrate its parameter on the whitened residual χ²
/// (rᵀΣ⁻¹r over the valid components of the mean residual over the first
/// plan.calibration_beds beds of `diagnosis`, Σ its noise floor for that mean:
/// NoiseFloor::forTwinMean) with the Calibrator, starting from the candidate's step; a failed
/// twin run (exception) is a failed evaluation. `log_path` ("" = none) makes it resumable.
EffectCalibration calibrateEffect(const PassSignals& measured, const TwinRunner& twin,
                                  const CandidateEffect& candidate, const DiagnosisPlan& plan,
                                  const DiagnosisResult& diagnosis, const CompareConfig& config,
                                  const CalibratorConfig& calibrator, const std::string& log_path = "");

/// The mean of the resolved residual vectors of the twin with `effects` on the beds `seeds`
/// (valid where every one is).
ResidualVector meanResidual(const PassSignals& measured, const TwinRunner& twin, const std::vector<EnabledEffect>& effects,
                            const std::vector<unsigned>& seeds, const CompareConfig& config);

/// rᵀΣ⁻¹r of a residual vector over its valid components.
double whitenedChi2(const ResidualVector& d, const NoiseFloor& noise);
/// The same over the components `use` only (indices into d; model selection compares every
/// model on one common set). Throws std::invalid_argument when `use` is empty, the sizes
/// differ or the covariance is not positive definite.
double whitenedChi2On(const ResidualVector& d, const NoiseFloor& noise, const std::vector<Eigen::Index>& use);

}  // namespace soilbin_twin::compare
