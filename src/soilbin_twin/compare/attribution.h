// SPDX-License-Identifier: MIT
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

#include "soilbin_twin/compare/compare_config.h"
#include "soilbin_twin/compare/metric.h"
#include "soilbin_twin/compare/resolved_residuals.h"

namespace soilbin_twin::compare {

/// Seed-to-seed noise of the observed residual vector r = measured − baseline.
/// Bed-to-bed variation is correlated across components (a denser packing raises every
/// force window at once), so the full covariance is kept, not only its diagonal.
struct NoiseFloor {
  Eigen::MatrixXd covariance;  ///< Σ of r, dimensionless², symmetric positive definite
  Eigen::VectorXd sigma;       ///< sqrt(diag Σ), > 0 everywhere
  int replicates = 0;
  /// The share of Σ that one twin bed's scatter makes, S = twin_bed_share·Σ (without the
  /// floor): 1/(1 + measurement_variance_ratio) from replicates. A fingerprint's two runs
  /// are two beds' worth of it where the contact network is chaotic. 0: the twin has no bed
  /// scatter (synthetic studies with exact fingerprints).
  double twin_bed_share = 0.0;
  double floor_variance = 0.0;  ///< min_sigma², the floor on every component of Σ

  /// The noise of the residual against the mean of `beds` twin beds (the measurement is still
  /// one bed): Σ − share·(1 − 1/beds)·(Σ − floor·I), i.e. (ratio + 1/beds)·S + floor·I.
  /// Unchanged when twin_bed_share is 0 or beds is 1.
  NoiseFloor forTwinMean(int beds) const;

  /// From replicate baseline runs on other bed seeds, all compared with the same
  /// measurement (same layout): sample covariance S (n − 1) over the components valid in
  /// every replicate; the measurement is one more bed, so
  /// Σ = (1 + measurement_variance_ratio)·S + min_sigma²·I (the floor keeps Σ positive
  /// definite with few replicates). Components invalid in any replicate get min_sigma
  /// only. Throws when fewer than config.min_replicates are given or the layouts differ.
  static NoiseFloor fromReplicates(const std::vector<ResidualVector>& replicates,
                                   const NoiseConfig& config);
  /// Independent components with the same sigma (synthetic studies): Σ = σ²·I.
  static NoiseFloor uniform(std::size_t size, double sigma);
};

/// The catalog's name for the base candidate (issue 15 item 6): not a physical effect but a
/// change of one of the base parameters the paper calibrates (the soil–soil sliding and
/// rolling friction, the cohesion energy density). Its parameter is the base parameter's
/// name, its value the change added to the scene's value (0: the baseline), so it may be
/// negative; the twin applies it to the scene's materials (twin/base_parameters.h). It is
/// fingerprinted, screened, calibrated and compared like an effect, and always reported as
/// a recalibration of the base model.
inline constexpr const char* kBaseCandidate = "base";
inline bool isBaseCandidate(const std::string& effect) { return effect == kBaseCandidate; }
/// How a candidate is named to the user: the effect, or "base recalibration (<parameter>)".
inline std::string candidateName(const std::string& effect, const std::string& parameter) {
  return isBaseCandidate(effect) ? "base recalibration (" + parameter + ")" : effect;
}

/// A candidate effect's fingerprint: s = (d_on − d_off)/φ, the change of the resolved
/// residual vector per unit of the effect's parameter φ, computed with common random
/// numbers (same bed, same seed) so the difference is the effect and not the packing.
struct Fingerprint {
  std::string effect;       ///< registry name of the effect, e.g. "depth_compaction"
  std::string parameter;    ///< its parameter, e.g. "density_gradient_per_m"
  double step = 0.0;        ///< φ used for the finite difference [parameter unit]
  Eigen::VectorXd s;        ///< per unit φ
  std::vector<bool> valid;
  int beds = 1;             ///< paired (on, off) runs averaged, each on its own bed

  /// s = (on − off)/step; components valid where both are. Throws on layout mismatch or a
  /// zero step.
  static Fingerprint fromRuns(const std::string& effect, const std::string& parameter, double step,
                              const ResidualVector& off, const ResidualVector& on);
  /// The mean of fingerprints of one effect and step on several beds (beds add up; valid
  /// where every one is). Throws when `per_bed` is empty or they differ in effect, step or
  /// layout.
  static Fingerprint mean(const std::vector<Fingerprint>& per_bed);
};

/// One ranked candidate.
struct CandidateScore {
  std::string effect, parameter;
  /// Score statistic S_k = (s̃ᵀΣ⁻¹r)²/(s̃ᵀΣ⁻¹s̃), ≈ χ²₁ when the effect is absent.
  double score = 0.0;
  /// erf(√(S_k/2)) = 1 − p of the score test, in [0, 1).
  double confidence = 0.0;
  /// Fraction of the whitened residual norm² this effect explains alone: cos²(s̃_k, r̃).
  double fraction_alone = 0.0;
  /// Its share in the joint NNLS fit: a_k s̃_kᵀr̃ / ‖r̃‖² (shares sum to the joint fraction).
  double fraction_joint = 0.0;
  /// NNLS amplitude a_k ≥ 0 (a base candidate's may be negative, its direction): the
  /// parameter value that explains the residual [parameter unit].
  double amplitude = 0.0;
  /// s̃_kᵀr̃ > 0: switching the effect on moves the twin towards the measurement. A base
  /// candidate (isBaseCandidate) is two-sided: it helps in either direction, `direction`.
  bool helps = false;
  /// The sign of s̃_kᵀr̃: +1 when a positive parameter value moves the twin towards the
  /// measurement, −1 when a negative one does (only a base candidate may go there).
  int direction = 1;
  bool significant = false;  ///< S_k > threshold and helps
  double threshold = 0.0;    ///< score threshold used: t² (see attributeResidual)
  /// The fingerprint is resolved (resolution_z > significance_sigma) and the change of its
  /// step, ‖s̃_k·step‖², is at least min_fingerprint_chi2; else the effect is not testable here.
  bool detectable = true;
  /// How far the fingerprint stands out of the scatter its own runs carry: where the contact
  /// network is chaotic, the on and off runs of a fingerprint are two draws of the bed noise,
  /// so under "no effect" ‖s̃_k·step‖² ≈ (2·twin_bed_share/beds)·χ²_m over m components.
  /// The Wilson–Hilferty z of ‖s̃_k·step‖² against that; +inf when the twin has no bed
  /// scatter (NoiseFloor::twin_bed_share = 0).
  double resolution_z = 0.0;
  /// Smallest parameter value this diagnosis detects: t/√(‖s̃_k‖² − m·2·twin_bed_share/
  /// (beds·step²)), where the score of an effect of that amplitude reaches the threshold t²
  /// (half the time, with this noise floor), from the fingerprint's norm less what its runs'
  /// scatter adds to it in expectation [parameter unit]; infinite when not detectable.
  double detectable_amplitude = 0.0;
  std::vector<std::string> ambiguous_with;  ///< candidates with |cos| > degenerate_cosine
};

/// Where the remainder that no candidate explains sits.
struct UnexplainedShape {
  std::string group;      ///< hp_cpr, sweep, vp_cpr, trajectory
  double chi2 = 0.0;      ///< Σ of (remainder_i/σ_i)² over the group's components
  double share = 0.0;     ///< chi2 / total remainder χ²
  std::string worst_component;  ///< component with the largest |whitened remainder|
  double worst_sigma = 0.0;     ///< that remainder in noise standard deviations (signed)
};

enum class Verdict {
  kNoMissingEffect,   ///< residual within the noise floor, no candidate significant
  kExplained,         ///< significant candidate(s), remainder within the noise floor
  kPartlyExplained,   ///< significant candidate(s), remainder still above the noise floor
  kUnexplained,       ///< residual above the noise floor, no candidate significant
};
const char* verdictName(Verdict v);

struct AttributionResult {
  Verdict verdict = Verdict::kNoMissingEffect;
  std::vector<CandidateScore> ranking;  ///< by score, descending
  double residual_chi2 = 0.0;           ///< ‖r̃‖² over the valid components
  double remainder_chi2 = 0.0;          ///< ‖r̃ − S̃a‖² after the joint NNLS fit
  int dof = 0;                          ///< valid components (minus projected directions)
  bool residual_above_noise = false;    ///< global χ² test (Wilson–Hilferty) beyond sigma
  double explained_fraction = 0.0;      ///< 1 − remainder/residual
  Eigen::VectorXd remainder;            ///< r − S a in residual units (0 where invalid)
  std::vector<UnexplainedShape> unexplained;  ///< per group, largest share first
  std::vector<std::pair<std::string, std::string>> ambiguous_pairs;
  /// Candidates that are not detectable here (CandidateScore::detectable false), in ranking
  /// order: a missing one of them would not be seen, whatever the verdict.
  std::vector<std::string> not_detectable;
  std::string summary;                  ///< one readable paragraph
};

/// Attribute the observed residual to candidate effects (docs/PHYSICS.md §5.3).
///
/// Method. r = −d_baseline = (measured − baseline)/scale is what the twin lacks; a present
/// effect k with parameter a_k would add a_k·s_k. With Σ from the noise floor:
/// 1. whiten with the Cholesky factor Σ = LLᵀ: r̃ = L⁻¹r, s̃_k = L⁻¹s_k, on the components
///    valid in r and in every fingerprint;
/// 2. optionally project out what recalibrating base parameters absorbs (columns of
///    `base_jacobian`, same layout): P = I − J̃(J̃ᵀJ̃)⁻¹J̃ᵀ applied to r̃ and every s̃_k;
/// 3. score test per candidate S_k = (s̃_kᵀr̃)²/(s̃_kᵀs̃_k) (Rao/Lagrange multiplier, χ²₁
///    under "effect absent" when Σ is known); significant when s̃_kᵀr̃ > 0 and S_k > t², t
///    the Student-t quantile with ν = replicates − 1 degrees of freedom at the one-sided
///    tail probability of `significance_sigma` (Σ estimated from ν + 1 replicates makes
///    the statistic t-like, not normal; t → sigma as ν → ∞; known Σ: t = sigma). The
///    quantile is the Cornish–Fisher expansion of t in z (Abramowitz & Stegun 26.7.5);
///    confidence = erf(√(S_k/2)) is reported as if Σ were known;
/// 4. joint non-negative least squares min ‖S̃a − r̃‖, a ≥ 0 (Lawson & Hanson 1974,
///    active set), giving amplitudes, joint shares and the remainder;
/// 5. global test of r̃ and of the remainder: χ² with dof n through the Wilson–Hilferty
///    cube-root normal approximation, z = ((χ²/n)^{1/3} − (1 − 2/(9n)))/√(2/(9n)) > sigma;
/// 6. pairs with |cos(s̃_j, s̃_k)| > degenerate_cosine are ambiguous: the data cannot tell
///    them apart, whichever ranks first.
AttributionResult attributeResidual(const ResidualVector& baseline_residual,
                                    const std::vector<Fingerprint>& fingerprints,
                                    const NoiseFloor& noise, const AttributionConfig& config,
                                    const Eigen::MatrixXd& base_jacobian = Eigen::MatrixXd());

/// "Not detectable here, so not tested (...): a b" for result.not_detectable; "" when none.
std::string notDetectableText(const AttributionResult& result);

/// The ranking and the remainder as flat metrics for MetricArray / the report:
/// `attribution/<effect>` (measured = score S_k, simulated = NNLS amplitude, error =
/// 100·fraction_alone [%], unit "1", window = "rank_<n>" or "rank_<n>_ambiguous"), and
/// `unexplained/<group>` (measured = group χ², simulated = worst remainder in σ, error =
/// 100·share [%], unit "1", window = its worst component).
std::vector<Metric> attributionMetrics(const AttributionResult& result);

/// Non-negative least squares min ‖A x − b‖₂ subject to x ≥ 0 (Lawson–Hanson active set).
Eigen::VectorXd nnls(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, int max_iterations = 500);

/// Student-t quantile with `dof` degrees of freedom at the normal quantile `z`
/// (Cornish–Fisher expansion, Abramowitz & Stegun 26.7.5; dof <= 0 returns z).
double studentTQuantile(double z, int dof);

/// Wilson–Hilferty z-score of a χ² value with `dof` degrees of freedom.
double chi2ZScore(double chi2, int dof);

}  // namespace soilbin_twin::compare
