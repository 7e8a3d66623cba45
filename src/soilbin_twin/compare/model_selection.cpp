// SPDX-License-Identifier: MIT
#include "soilbin_twin/compare/model_selection.h"


#include <algorithm>
#include <cmath>
#include <mutex>
#include <sstream>
#include <thread>

#include "soilbin_twin/compare/resolved_residuals.h"
#include "soilbin_twin/core/yaml_config.h"

namespace soilbin_twin::compare {

std::vector<std::string> SelectionConfig::validate() const {
  std::vector<std::string> e;
  if (top_k < 1) e.push_back("selection.top_k = " + std::to_string(top_k) + " must be >= 1");
  if (criterion != "significance" && criterion != "bic" && criterion != "aic")
    e.push_back("selection.criterion = '" + criterion + "' is not significance, bic or aic");
  if (!(min_odds >= 1.0) || !std::isfinite(min_odds))
    e.push_back("selection.min_odds = " + core::formatNumber(min_odds) + " must be a finite number >= 1");
  if (!(ambiguity_odds >= 1.0) || !std::isfinite(ambiguity_odds))
    e.push_back("selection.ambiguity_odds = " + core::formatNumber(ambiguity_odds) + " must be a finite number >= 1");
  if (parallel < 1) e.push_back("selection.parallel = " + std::to_string(parallel) + " must be >= 1");
  return e;
}

namespace {

std::string percent(double p) {
  char b[32];
  std::snprintf(b, sizeof(b), "%.1f %%", 100.0 * p);
  return b;
}

std::string oddsText(double o) {
  char b[32];
  if (!std::isfinite(o) || o > 1e6) return "> 1e6";
  std::snprintf(b, sizeof(b), "%.3g", o);
  return b;
}

}  // namespace

std::vector<const CandidateEffect*> screenedCandidates(const DiagnosisResult& diagnosis, const DiagnosisPlan& plan,
                                                       const SelectionConfig& selection) {
  // the best scores among those that move the twin the right way
  std::vector<const CandidateEffect*> screened;
  for (const auto& c : diagnosis.attribution.ranking) {
    if (!c.helps || !c.detectable || static_cast<int>(screened.size()) >= selection.top_k) continue;
    for (const auto& p : plan.candidates)
      if (p.effect == c.effect && p.parameter == c.parameter) screened.push_back(&p);
  }
  return screened;
}

SelectionResult selectModel(const PassSignals& measured, const TwinRunner& twin, const DiagnosisResult& diagnosis,
                            const DiagnosisPlan& plan, const CompareConfig& config, const CalibratorConfig& calibrator,
                            const SelectionConfig& selection, const std::string& log_dir,
                            const std::function<void(const std::string&)>& progress) {
  std::mutex say_mutex;
  auto say = [&](const std::string& s) {
    std::lock_guard<std::mutex> lock(say_mutex);
    if (progress) progress(s);
  };
  const auto problems = selection.validate();
  if (!problems.empty()) throw std::invalid_argument("model selection: " + problems.front());
  SelectionResult out;
  // every model on the mean of the same calibration beds, against that mean's noise
  const std::vector<unsigned> seeds = diagnosis.beds(plan.calibration_beds);
  const NoiseFloor noise = diagnosis.noise.forTwinMean(static_cast<int>(seeds.size()));
  SelectedModel base;
  base.residual = seeds.size() == 1 ? diagnosis.baseline : meanResidual(measured, twin, plan.enabled, seeds, config);
  base.effects = plan.enabled;
  out.models.push_back(base);

  const std::vector<const CandidateEffect*> screened = screenedCandidates(diagnosis, plan, selection);
  std::vector<SelectedModel> calibrated(screened.size());
  std::size_t next = 0;
  std::mutex next_mutex;
  const auto worker = [&] {
    for (;;) {
      std::size_t k;
      {
        std::lock_guard<std::mutex> lock(next_mutex);
        if (next >= screened.size()) return;
        k = next++;
      }
      const CandidateEffect& c = *screened[k];
      SelectedModel& m = calibrated[k];
      m.effect = c.effect;
      m.parameter = c.parameter;
      m.parameters = 1;
      say("calibrating " + c.effect + " " + c.parameter + " in [" + core::formatNumber(c.lower) + ", " +
          core::formatNumber(c.upper) + "] (" + calibrator.algorithm + ", at most " +
          std::to_string(calibrator.max_evaluations) + " DEM evaluations)");
      try {
        const auto cal = calibrateEffect(measured, twin, c, plan, diagnosis, config, calibrator,
                                         log_dir.empty() ? ""
                                         : log_dir + "/calibration_log_" + c.effect +
                                               (isBaseCandidate(c.effect) ? "_" + c.parameter : "") +
                                               // another bed count is another objective: never resume its log
                                               (seeds.size() > 1 ? "_beds" + std::to_string(seeds.size()) : "") + ".yaml");
        m.calibration = cal.calibration;
        m.value = cal.calibration.best_x[0];
        m.effects = cal.effects;
        m.evaluations = cal.calibration.objective_calls;
        m.residual = meanResidual(measured, twin, cal.effects, seeds, config);
        say("  " + c.effect + ": " + c.parameter + " = " + core::formatNumber(m.value) + ", whitened chi2 " +
            core::formatNumber(cal.calibration.best_value));
      } catch (const std::exception& e) {
        m.failed = true;
        m.failure = e.what();
        say("  " + c.effect + ": calibration failed, left out: " + m.failure);
      }
    }
  };
  std::vector<std::thread> pool;
  const int threads = std::min<int>(selection.parallel, static_cast<int>(screened.size()));
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  for (auto& m : calibrated) out.models.push_back(std::move(m));

  // Compare on the components valid in every model that did not fail.
  std::vector<Eigen::Index> use;
  for (std::size_t i = 0; i < diagnosis.baseline.size(); ++i) {
    bool ok = true;
    for (const auto& m : out.models) ok = ok && (m.failed || m.residual.valid[i]);
    if (ok) use.push_back(static_cast<Eigen::Index>(i));
  }
  if (use.empty()) throw std::runtime_error("model selection: no residual component is valid in every model");
  out.dof = static_cast<int>(use.size());
  if (selection.criterion == "significance") {
    const int nu = diagnosis.noise.replicates > 1 ? diagnosis.noise.replicates - 1 : 0;
    const double t = studentTQuantile(config.attribution.significance_sigma, nu);
    out.penalty = t * t;
  } else {
    out.penalty = selection.criterion == "bic" ? std::log(static_cast<double>(use.size())) : 2.0;
  }
  double best_ic = std::numeric_limits<double>::infinity();
  for (auto& m : out.models) {
    if (m.failed) continue;
    m.chi2 = whitenedChi2On(m.residual, noise, use);
    m.ic = m.chi2 + m.parameters * out.penalty;
    best_ic = std::min(best_ic, m.ic);
  }
  if (selection.scale_by_misfit) {
    for (const auto& m : out.models)
      if (!m.failed && m.ic == best_ic)
        out.misfit_scale = std::max(1.0, m.chi2 / std::max(1, out.dof - m.parameters));
    best_ic = std::numeric_limits<double>::infinity();
    for (auto& m : out.models) {
      if (m.failed) continue;
      m.ic = m.chi2 / out.misfit_scale + m.parameters * out.penalty;
      best_ic = std::min(best_ic, m.ic);
    }
  }
  double total = 0.0;
  for (auto& m : out.models)
    if (!m.failed) total += std::exp(-0.5 * (m.ic - best_ic));
  for (auto& m : out.models) m.probability = m.failed ? 0.0 : std::exp(-0.5 * (m.ic - best_ic)) / total;
  std::stable_sort(out.models.begin(), out.models.end(), [](const SelectedModel& a, const SelectedModel& b) {
    if (a.failed != b.failed) return !a.failed;
    return a.probability > b.probability;
  });

  const SelectedModel& best = out.models.front();
  const SelectedModel* baseline = nullptr;
  for (const auto& m : out.models)
    if (m.effect.empty()) baseline = &m;
  const double odds_vs_base = baseline->probability > 0.0 ? best.probability / baseline->probability
                                                          : std::numeric_limits<double>::infinity();
  out.effect_beats_baseline = !best.effect.empty() && odds_vs_base >= selection.min_odds;
  const SelectedModel* second = out.models.size() > 1 && !out.models[1].failed ? &out.models[1] : nullptr;
  const double odds_vs_second = second && second->probability > 0.0 ? best.probability / second->probability
                                                                    : std::numeric_limits<double>::infinity();
  out.ambiguous = second && !second->effect.empty() && !best.effect.empty() && odds_vs_second < selection.ambiguity_odds;
  if (second) {
    for (Eigen::Index i : use) {
      const double d = (best.residual.value[i] - second->residual.value[i]) / noise.sigma[i];
      out.differences.push_back({diagnosis.baseline.names[static_cast<std::size_t>(i)], d});
    }
    std::sort(out.differences.begin(), out.differences.end(),
              [](const ModelDifference& a, const ModelDifference& b) { return std::abs(a.sigma) > std::abs(b.sigma); });
    if (out.differences.size() > 5) out.differences.resize(5);
  }
  if (out.effect_beats_baseline && (!out.ambiguous || selection.add_when_ambiguous)) out.chosen = best.effect;

  std::ostringstream v;
  v << "calibrated fit (" << selection.criterion << ", " << out.dof << " components";
  if (out.misfit_scale > 1.0) v << ", chi2 scaled down by the best fit's misfit " << core::formatNumber(out.misfit_scale);
  v << "): ";
  for (std::size_t i = 0; i < out.models.size(); ++i) {
    const auto& m = out.models[i];
    v << (i ? "; " : "") << m.name();
    if (m.failed) {
      v << " failed";
      continue;
    }
    if (!m.effect.empty()) v << " (" << m.parameter << " = " << core::formatNumber(m.value) << ")";
    v << " " << percent(m.probability);
  }
  v << ". ";
  const auto& att = diagnosis.attribution;
  const bool above_noise = att.residual_above_noise;
  if (best.effect.empty() && !above_noise) {
    v << "No candidate beats the baseline and the residual is within the noise floor: no missing effect.";
  } else if (best.effect.empty()) {
    v << "Unexplained: the residual is above the noise floor (chi2 " << core::formatNumber(att.residual_chi2)
      << " over " << att.dof << " components) but no catalog effect fits better than the baseline";
    if (!att.unexplained.empty()) {
      v << "; the remainder sits in ";
      for (std::size_t i = 0; i < att.unexplained.size() && i < 2; ++i) {
        char b[160];
        std::snprintf(b, sizeof(b), "%s%s (%.0f %% of it, worst %s at %+.1f sigma)", i ? " and " : "",
                      att.unexplained[i].group.c_str(), 100.0 * att.unexplained[i].share,
                      att.unexplained[i].worst_component.c_str(), att.unexplained[i].worst_sigma);
        v << b;
      }
    }
    v << ".";
  } else if (!out.effect_beats_baseline) {
    v << best.name() << " is best but its odds against the baseline, " << oddsText(odds_vs_base) << ", are below "
      << oddsText(selection.min_odds) << ": nothing added.";
  } else if (out.ambiguous) {
    v << "Ambiguous: " << best.name() << " and " << second->name() << " fit alike (odds " << oddsText(odds_vs_second)
      << " < " << oddsText(selection.ambiguity_odds) << "); they differ most in ";
    for (std::size_t i = 0; i < out.differences.size() && i < 3; ++i) {
      char b[96];
      std::snprintf(b, sizeof(b), "%s%s (%+.1f sigma)", i ? ", " : "", out.differences[i].component.c_str(),
                    out.differences[i].sigma);
      v << b;
    }
    v << (selection.add_when_ambiguous ? ". Added " + best.name() + " as asked (add_when_ambiguous)."
                                       : ". Nothing added (set selection.add_when_ambiguous to add the best).");
  } else if (isBaseCandidate(best.effect)) {
    v << "No missing physical effect found: the base model is off. Changing the base parameter " << best.parameter
      << " by " << core::formatNumber(best.value) << " fits better than the baseline (odds " << oddsText(odds_vs_base)
      << (second && !second->effect.empty() ? ", " + oddsText(odds_vs_second) + " against " + second->name() : "")
      << ") and better than every catalog effect tested: recalibrate the base model (v1), do not add an effect.";
  } else {
    v << best.effect << " is added: odds " << oddsText(odds_vs_base) << " against the baseline"
      << (second && !second->effect.empty() ? ", " + oddsText(odds_vs_second) + " against " + second->name() : "")
      << ".";
  }
  if (!att.not_detectable.empty()) v << " " << notDetectableText(att) << ".";
  out.verdict = v.str();
  say(out.verdict);
  return out;
}

}  // namespace soilbin_twin::compare
