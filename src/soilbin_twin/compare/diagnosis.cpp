// SPDX-License-Identifier: MIT
#include "soilbin_twin/compare/diagnosis.h"

#include <Eigen/Cholesky>

#include <algorithm>
#include <stdexcept>

#include "soilbin_twin/compare/resolved_residuals.h"
#include "soilbin_twin/core/yaml_config.h"

namespace soilbin_twin::compare {

void DiagnosisPlan::validate(int min_replicates) const {
  if (candidates.empty()) throw std::invalid_argument("diagnosis: no candidate effects");
  if (static_cast<int>(replicate_seeds.size()) < min_replicates)
    throw std::invalid_argument("diagnosis: " + std::to_string(replicate_seeds.size()) + " replicate seeds, " +
                                std::to_string(min_replicates) + " needed");
  if (std::find(replicate_seeds.begin(), replicate_seeds.end(), baseline_seed) != replicate_seeds.end())
    throw std::invalid_argument("diagnosis: a replicate seed equals the baseline seed");
  for (const auto& [key, beds] : {std::pair<const char*, int>{"fingerprint_beds", fingerprint_beds}, {"calibration_beds", calibration_beds}})
    if (beds < 1 || beds > 1 + static_cast<int>(replicate_seeds.size()))
      throw std::invalid_argument(std::string("diagnosis: ") + key + " = " + std::to_string(beds) + " must lie in 1 .. " +
                                  std::to_string(1 + replicate_seeds.size()) + " (the baseline's bed and the replicates')");
  for (const auto& c : candidates) {
    if (!(c.step != 0.0) || !(c.lower < c.upper) || c.step < c.lower || c.step > c.upper)
      throw std::invalid_argument("diagnosis: candidate " + c.effect + "." + c.parameter +
                                  " needs a non-zero step inside lower < upper");
  }
}

std::vector<EnabledEffect> withEffect(std::vector<EnabledEffect> base, const CandidateEffect& c, double value) {
  for (auto& e : base)
    if (e.name == c.effect) {
      e.params[c.parameter] = value;
      return base;
    }
  base.push_back({c.effect, {{c.parameter, value}}});
  return base;
}

std::vector<Evaluation> screeningEvaluations(const DiagnosisPlan& plan) {
  std::vector<Evaluation> out{{plan.enabled, plan.baseline_seed}};
  for (unsigned s : plan.replicate_seeds) out.push_back({plan.enabled, s});
  std::vector<unsigned> beds{plan.baseline_seed};  // DiagnosisResult::beds() when no replicate failed
  beds.insert(beds.end(), plan.replicate_seeds.begin(), plan.replicate_seeds.end());
  beds.resize(std::min(beds.size(), static_cast<std::size_t>(std::max(plan.fingerprint_beds, 0))));
  for (const auto& c : plan.candidates)
    for (unsigned seed : beds) out.push_back({withEffect(plan.enabled, c, c.step), seed});
  return out;
}

std::vector<unsigned> DiagnosisResult::beds(int n) const {
  const std::size_t k = std::min(bed_seeds.size(), static_cast<std::size_t>(std::max(n, 0)));
  return {bed_seeds.begin(), bed_seeds.begin() + static_cast<std::ptrdiff_t>(k)};
}

ResidualVector meanResidual(const PassSignals& measured, const TwinRunner& twin, const std::vector<EnabledEffect>& effects,
                            const std::vector<unsigned>& seeds, const CompareConfig& config) {
  if (seeds.empty()) throw std::invalid_argument("meanResidual: no bed seed");
  ResidualVector mean;
  for (unsigned seed : seeds) {
    const ResidualVector r = resolveResiduals(measured, twin(effects, seed), config).residual;
    if (mean.names.empty()) {
      mean = r;
      continue;
    }
    if (r.names != mean.names) throw std::invalid_argument("meanResidual: bed " + std::to_string(seed) + " has another residual layout");
    mean.value += r.value;
    for (std::size_t i = 0; i < r.valid.size(); ++i) mean.valid[i] = mean.valid[i] && r.valid[i];
  }
  mean.value /= static_cast<double>(seeds.size());
  for (std::size_t i = 0; i < mean.valid.size(); ++i)
    if (!mean.valid[i]) mean.value[static_cast<Eigen::Index>(i)] = 0.0;
  return mean;
}

double whitenedChi2(const ResidualVector& d, const NoiseFloor& noise) {
  std::vector<Eigen::Index> use;
  for (std::size_t i = 0; i < d.size(); ++i)
    if (d.valid[i]) use.push_back(static_cast<Eigen::Index>(i));
  return whitenedChi2On(d, noise, use);
}

double whitenedChi2On(const ResidualVector& d, const NoiseFloor& noise, const std::vector<Eigen::Index>& use) {
  const auto m = static_cast<Eigen::Index>(use.size());
  if (m == 0) throw std::invalid_argument("whitenedChi2: no valid component");
  if (noise.covariance.rows() != static_cast<Eigen::Index>(d.size()))
    throw std::invalid_argument("whitenedChi2: noise floor and residual differ in size");
  Eigen::VectorXd r(m);
  Eigen::MatrixXd C(m, m);
  for (Eigen::Index a = 0; a < m; ++a) {
    r[a] = d.value[use[static_cast<std::size_t>(a)]];
    for (Eigen::Index b = 0; b < m; ++b)
      C(a, b) = noise.covariance(use[static_cast<std::size_t>(a)], use[static_cast<std::size_t>(b)]);
  }
  const Eigen::LLT<Eigen::MatrixXd> llt(C);
  if (llt.info() != Eigen::Success) throw std::invalid_argument("whitenedChi2: covariance not positive definite");
  return llt.matrixL().solve(r).squaredNorm();
}

DiagnosisResult diagnose(const PassSignals& measured, const TwinRunner& twin, const DiagnosisPlan& plan,
                         const CompareConfig& config, const std::function<void(const std::string&)>& progress) {
  if (!twin) throw std::invalid_argument("diagnosis: no twin runner");
  plan.validate(config.noise.min_replicates);
  auto say = [&](const std::string& s) {
    if (progress) progress(s);
  };
  DiagnosisResult out;
  const std::size_t total = 1 + plan.replicate_seeds.size() + plan.candidates.size() * static_cast<std::size_t>(plan.fingerprint_beds);
  auto tag = [&]() { return "[" + std::to_string(out.twin_runs + 1) + "/" + std::to_string(total) + "] "; };
  say(tag() + "baseline twin, seed " + std::to_string(plan.baseline_seed));
  out.baseline = resolveResiduals(measured, twin(plan.enabled, plan.baseline_seed), config).residual;
  ++out.twin_runs;
  std::vector<ResidualVector> reps;
  out.bed_seeds = {plan.baseline_seed};
  auto failed = [&](const std::string& what, const std::exception& e) {
    out.failures.push_back(what + ": " + e.what());
    say("  " + what + " FAILED, left out: " + e.what());
  };
  for (unsigned s : plan.replicate_seeds) {
    say(tag() + "replicate bed, seed " + std::to_string(s));
    ++out.twin_runs;
    try {
      reps.push_back(resolveResiduals(measured, twin(plan.enabled, s), config).residual);
      out.bed_seeds.push_back(s);
    } catch (const std::exception& e) {
      failed("replicate seed " + std::to_string(s), e);
    }
  }
  if (static_cast<int>(reps.size()) < config.noise.min_replicates)
    throw std::runtime_error("diagnosis: only " + std::to_string(reps.size()) + " replicate beds ran, " +
                             std::to_string(config.noise.min_replicates) + " needed for a noise floor");
  out.noise = NoiseFloor::fromReplicates(reps, config.noise);
  const std::vector<unsigned> beds = out.beds(plan.fingerprint_beds);
  for (const auto& c : plan.candidates) {
    std::vector<Fingerprint> per_bed;
    for (std::size_t k = 0; k < beds.size(); ++k) {
      const unsigned seed = beds[k];
      const ResidualVector& off = k == 0 ? out.baseline : reps[k - 1];  // bed_seeds: the baseline, then reps' seeds
      say(tag() + "fingerprint " + c.effect + " " + c.parameter + " = " + core::formatNumber(c.step) +
          (beds.size() > 1 ? ", bed seed " + std::to_string(seed) : ""));
      ++out.twin_runs;
      try {
        const auto on = resolveResiduals(measured, twin(withEffect(plan.enabled, c, c.step), seed), config);
        per_bed.push_back(Fingerprint::fromRuns(c.effect, c.parameter, c.step, off, on.residual));
      } catch (const std::exception& e) {
        failed("fingerprint " + c.effect + " on bed seed " + std::to_string(seed), e);
      }
    }
    if (!per_bed.empty()) out.fingerprints.push_back(Fingerprint::mean(per_bed));
  }
  if (out.fingerprints.empty()) throw std::runtime_error("diagnosis: every fingerprint run failed");
  out.attribution = attributeResidual(out.baseline, out.fingerprints, out.noise, config.attribution);
  say(out.attribution.summary);
  return out;
}

EffectCalibration calibrateEffect(const PassSignals& measured, const TwinRunner& twin,
                                  const CandidateEffect& candidate, const DiagnosisPlan& plan,
                                  const DiagnosisResult& diagnosis, const CompareConfig& config,
                                  const CalibratorConfig& calibrator, const std::string& log_path) {
  if (!twin) throw std::invalid_argument("calibrateEffect: no twin runner");
  // start at the fingerprint's step, or at minus it where a base candidate's score test found
  // that a decrease moves the twin towards the measurement
  double initial = candidate.step;
  for (const auto& c : diagnosis.attribution.ranking)
    if (c.effect == candidate.effect && c.parameter == candidate.parameter && c.direction < 0 && -candidate.step >= candidate.lower)
      initial = -candidate.step;
  Calibrator cal({{candidate.parameter, candidate.lower, candidate.upper, initial}}, calibrator);
  cal.setLogPath(log_path);
  EffectCalibration out;
  out.candidate = candidate;
  const std::vector<unsigned> seeds = diagnosis.beds(plan.calibration_beds);
  const NoiseFloor noise_of_mean = diagnosis.noise.forTwinMean(static_cast<int>(seeds.size()));
  out.calibration = cal.run([&](const std::vector<double>& x) -> std::optional<double> {
    return whitenedChi2(meanResidual(measured, twin, withEffect(plan.enabled, candidate, x[0]), seeds, config), noise_of_mean);
  });
  if (!out.calibration.found)
    throw std::runtime_error("calibrateEffect: every evaluation of " + candidate.effect + " failed");
  out.effects = withEffect(plan.enabled, candidate, out.calibration.best_x[0]);
  return out;
}

}  // namespace soilbin_twin::compare
