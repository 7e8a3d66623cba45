// SPDX-License-Identifier: MIT
#include "soilbin_twin/compare/diagnosis_loop.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "soilbin_twin/compare/comparison_record.h"
#include "soilbin_twin/compare/resolved_residuals.h"
#include "soilbin_twin/core/yaml_config.h"

namespace soilbin_twin::compare {
namespace fs = std::filesystem;

DiagnosisSetup DiagnosisSetup::loadFile(const std::string& path, const EffectCheck& check) {
  using core::Range;
  auto root = core::ConfigNode::loadFile(path);
  const auto n = root.child("diagnosis");
  DiagnosisSetup s;
  s.source = path;
  const fs::path base = fs::path(path).parent_path();
  auto resolve = [&](const std::string& key) {
    const std::string p = n.text(key);
    const fs::path full = fs::path(p).is_absolute() ? fs::path(p) : base / p;
    if (!fs::is_regular_file(full)) throw n.error(key, "= '" + p + "' is not a readable file (looked for " + full.string() + ")");
    return full.lexically_normal().string();
  };
  s.compare_file = resolve("compare_file");
  s.pass_set_file = resolve("pass_set_file");
  s.compare = CompareConfig::loadFile(s.compare_file);
  s.plan.baseline_seed = static_cast<unsigned>(n.integer("baseline_seed", Range::closed(0, 4.0e9)));
  s.plan.replicate_seeds.clear();
  for (double v : n.numbers("replicate_seeds", -1, Range::closed(0, 4.0e9))) {
    if (v != static_cast<double>(static_cast<unsigned>(v))) throw n.error("replicate_seeds", "must hold whole numbers");
    s.plan.replicate_seeds.push_back(static_cast<unsigned>(v));
  }
  s.plan.fingerprint_beds = static_cast<int>(n.integer("fingerprint_beds", 1, Range::closed(1, 1.0 + s.plan.replicate_seeds.size())));
  s.plan.calibration_beds = static_cast<int>(n.integer("calibration_beds", 1, Range::closed(1, 1.0 + s.plan.replicate_seeds.size())));
  for (const auto& c : n.children("catalog")) {
    CatalogEntry e;
    e.candidate.effect = c.text("effect");
    e.candidate.parameter = c.text("parameter");
    e.candidate.step = c.number("step", Range::closed(-1e12, 1e12));
    e.candidate.lower = c.number("lower", Range::closed(-1e12, 1e12));
    e.candidate.upper = c.number("upper", Range::closed(-1e12, 1e12));
    if (!(e.candidate.lower < e.candidate.upper) || e.candidate.step <= e.candidate.lower || e.candidate.step > e.candidate.upper)
      throw c.error("step", "= " + core::formatNumber(e.candidate.step) + " must lie in (lower, upper] = (" +
                                core::formatNumber(e.candidate.lower) + ", " + core::formatNumber(e.candidate.upper) + "]");
    if (c.has("fixed")) {
      const auto f = c.child("fixed");
      for (const auto& k : f.keys()) e.fixed_params[k] = f.number(k, Range::closed(-1e12, 1e12));
    }
    if (check) {
      for (const char* bound : {"lower", "step", "upper"}) {
        auto params = e.fixed_params;
        params[e.candidate.parameter] = c.number(bound, Range::closed(-1e12, 1e12));
        EffectRefusal refusal;
        try {
          check(e.candidate.effect, params, refusal);
        } catch (const std::invalid_argument& err) {
          const bool fixed = e.fixed_params.count(refusal.key) > 0;
          const std::string key = refusal.key.empty() ? std::string("effect")
                                  : fixed            ? "fixed." + refusal.key
                                  : refusal.key_unknown ? std::string("parameter")
                                                        : std::string(bound);
          throw c.error(key, std::string("is refused by the effect registry: ") + err.what());
        }
      }
    }
    s.plan.candidates.push_back(e.candidate);
    s.catalog.push_back(e);
  }
  if (n.has("calibrator")) {
    const auto c = n.child("calibrator");
    s.calibrator.algorithm = c.choice("algorithm", s.calibrator.algorithm, {"LN_BOBYQA", "LN_NELDERMEAD", "LN_SBPLX", "LN_COBYLA"});
    s.calibrator.max_evaluations = static_cast<int>(c.integer("max_evaluations", s.calibrator.max_evaluations, Range::closed(1, 10000)));
    s.calibrator.xtol_rel = c.number("xtol_rel", s.calibrator.xtol_rel, Range::closed(0.0, 1.0));
    s.calibrator.initial_step_fraction =
        c.number("initial_step_fraction", s.calibrator.initial_step_fraction, Range::closed(1e-6, 1.0));
  }
  if (n.has("selection")) {
    const auto c = n.child("selection");
    auto& sel = s.selection;
    sel.top_k = static_cast<int>(c.integer("top_k", sel.top_k, Range::closed(1, 100)));
    sel.criterion = c.choice("criterion", sel.criterion, {"significance", "bic", "aic"});
    sel.min_odds = c.number("min_odds", sel.min_odds, Range::closed(1.0, 1e12));
    sel.ambiguity_odds = c.number("ambiguity_odds", sel.ambiguity_odds, Range::closed(1.0, 1e12));
    sel.add_when_ambiguous = c.boolean("add_when_ambiguous", sel.add_when_ambiguous);
    sel.parallel = static_cast<int>(c.integer("parallel", sel.parallel, Range::closed(1, 256)));
    sel.scale_by_misfit = c.boolean("scale_by_misfit", sel.scale_by_misfit);
  }
  root.finish();
  try {
    s.plan.validate(s.compare.noise.min_replicates);
  } catch (const std::invalid_argument& e) {
    throw core::ConfigError(path + ": " + e.what());
  }
  return s;
}

std::vector<EnabledEffect> DiagnosisSetup::withFixed(const std::vector<EnabledEffect>& effects) const {
  std::vector<EnabledEffect> out = effects;
  for (auto& e : out)
    for (const auto& c : catalog)
      if (c.candidate.effect == e.name)
        for (const auto& [k, v] : c.fixed_params) e.params.emplace(k, v);  // a given value wins
  return out;
}

std::string errorTable(const std::vector<ModelVersion>& versions) {
  static const char* const kRows[] = {"horizontal_cpr_rel_error", "sweep_force_rel_error",
                                      "vertical_cpr_correlation_error", "trajectory_mean_deviation",
                                      "max_deviation", "average_deviation", "horizontal_cpr_l2",
                                      "sweep_force_l2", "vertical_cpr_l2", "trajectory_reverse_deviation",
                                      "trajectory_end_error"};
  std::ostringstream t;
  char buf[256];
  std::snprintf(buf, sizeof(buf), "%-32s %14s", "error [%]", "measured");
  t << buf;
  for (const auto& v : versions) {
    std::snprintf(buf, sizeof(buf), " %10s", v.id.c_str());
    t << buf;
  }
  t << "\n";
  for (const char* row : kRows) {
    const Metric* first = nullptr;
    for (const auto& m : versions.front().metrics)
      if (m.name == row) first = &m;
    if (!first) continue;
    const bool has_measured = first->unit != "%";
    char measured[64] = "";
    if (has_measured) std::snprintf(measured, sizeof(measured), "%.4g %s", first->measured, first->unit.c_str());
    std::snprintf(buf, sizeof(buf), "%-32s %14s", row, measured);
    t << buf;
    for (const auto& v : versions) {
      double e = std::nan("");
      for (const auto& m : v.metrics)
        if (m.name == row) e = m.error;
      std::snprintf(buf, sizeof(buf), " %10.2f", e);
      t << buf;
    }
    t << "\n";
  }
  for (const auto& v : versions) t << "  " << v.id << ": " << v.description << "\n";
  return t.str();
}

namespace {

std::string effectsKey(const std::vector<EnabledEffect>& effects, unsigned seed) {
  std::ostringstream k;
  k << "seed " << seed;
  char buf[64];
  for (const auto& e : effects) {
    k << " | " << e.name;
    for (const auto& [p, v] : e.params) {
      std::snprintf(buf, sizeof(buf), "%.17g", v);
      k << " " << p << "=" << buf;
    }
  }
  return k.str();
}

std::string describeEffects(const std::vector<EnabledEffect>& effects) {
  std::string s;
  for (const auto& e : effects)
    for (const auto& [p, v] : e.params) s += (s.empty() ? "" : ", ") + e.name + "." + p + " = " + core::formatNumber(v);
  return s;
}

ModelVersion makeVersion(const std::string& id, const std::string& parent, const std::string& description,
                         const std::vector<EnabledEffect>& effects, const PaperMetrics& paper,
                         const ResolvedResiduals& resolved, int evaluations) {
  ModelVersion v;
  v.id = id;
  v.parent = parent;
  v.description = description;
  for (const auto& e : effects) {  // a base recalibration is not an effect: base_params hold its changes
    if (!isBaseCandidate(e.name)) v.effects.push_back(e);
    else v.base_params.insert(e.params.begin(), e.params.end());
  }
  v.metrics = paper.metrics;
  for (const auto& m : resolved.metrics)
    if (std::isfinite(m.measured) && std::isfinite(m.simulated) && std::isfinite(m.error)) v.metrics.push_back(m);
  v.dem_evaluations = evaluations;
  return v;
}

/// selection.yaml (format soilbin_selection, version 1): the calibrated fits of the report.
void saveSelection(const SelectionResult& s, const std::string& path) {
  YAML::Emitter e;
  e.SetDoublePrecision(9);
  e << YAML::BeginMap << YAML::Key << "format" << YAML::Value << "soilbin_selection" << YAML::Key << "version"
    << YAML::Value << 1 << YAML::Key << "components" << YAML::Value << s.dof << YAML::Key << "penalty_per_parameter"
    << YAML::Value << s.penalty << YAML::Key << "effect_beats_baseline" << YAML::Value << s.effect_beats_baseline
    << YAML::Key << "misfit_scale" << YAML::Value << s.misfit_scale << YAML::Key << "ambiguous" << YAML::Value
    << s.ambiguous << YAML::Key << "chosen" << YAML::Value << s.chosen
    << YAML::Key << "verdict" << YAML::Value << YAML::DoubleQuoted << s.verdict << YAML::Key << "models" << YAML::Value
    << YAML::BeginSeq;
  for (const auto& m : s.models) {
    e << YAML::Flow << YAML::BeginMap << YAML::Key << "model" << YAML::Value << m.name() << YAML::Key << "parameter"
      << YAML::Value << m.parameter << YAML::Key << "value" << YAML::Value << m.value << YAML::Key << "chi2"
      << YAML::Value << m.chi2 << YAML::Key << "ic" << YAML::Value << m.ic << YAML::Key << "probability" << YAML::Value
      << m.probability << YAML::Key << "evaluations" << YAML::Value << m.evaluations << YAML::Key << "failed"
      << YAML::Value << (m.failed ? m.failure : std::string()) << YAML::EndMap;
  }
  e << YAML::EndSeq << YAML::Key << "differences" << YAML::Value << YAML::BeginSeq;
  for (const auto& d : s.differences)
    e << YAML::Flow << YAML::BeginMap << YAML::Key << "component" << YAML::Value << d.component << YAML::Key << "sigma"
      << YAML::Value << d.sigma << YAML::EndMap;
  e << YAML::EndSeq << YAML::EndMap;
  std::ofstream f(path);
  f << e.c_str() << "\n";
  if (!f) throw std::runtime_error("cannot write the model selection to '" + path + "'");
}

}  // namespace

LoopResult runDiagnosisLoop(const DiagnosisSetup& setup, const PassSignals& measured, const TwinRunner& twin,
                            const std::string& run_dir, const std::function<void(const std::string&)>& progress,
                            const LoopSchedule& schedule) {
  auto say = [&](const std::string& s) {
    if (progress) progress(s);
  };
  measured.check("measured");
  const fs::path dir(run_dir);
  fs::create_directories(dir / "signals");
  fs::create_directories(dir / "comparison");
  const fs::path ledger_path = dir / "ledger.yaml";
  fs::remove(ledger_path);  // a run directory holds one loop; the calibration log is kept (resume)
  auto ledger = ModelLedger::open(ledger_path.string());
  LoopResult out;
  std::map<std::string, PassSignals> memo;
  std::mutex memo_mutex;
  const TwinRunner memo_twin = [&](const std::vector<EnabledEffect>& effects, unsigned seed) {
    const std::string key = effectsKey(setup.withFixed(effects), seed);
    {
      std::lock_guard<std::mutex> lock(memo_mutex);
      auto it = memo.find(key);
      if (it != memo.end()) return it->second;
      ++out.dem_evaluations;
    }
    const auto signals = twin(setup.withFixed(effects), seed);
    std::lock_guard<std::mutex> lock(memo_mutex);
    return memo.emplace(key, signals).first->second;
  };
  measured.save((dir / "signals" / "measured.yaml").string(), "measured", "the measured pass set");

  // v0: the baseline and the diagnosis.
  const auto& cfg = setup.compare;
  if (schedule.screening) {
    std::vector<Evaluation> screening = screeningEvaluations(setup.plan);
    for (auto& e : screening) e.effects = setup.withFixed(e.effects);
    schedule.screening(screening);
  }
  out.diagnosis = diagnose(measured, memo_twin, setup.plan, cfg, say);
  const PassSignals base = memo_twin(setup.plan.enabled, setup.plan.baseline_seed);
  out.paper.push_back(computePaperMetrics(measured, base, cfg));
  const auto resolved0 = resolveResiduals(measured, base, cfg);
  out.versions.push_back(makeVersion("v0", "", setup.plan.enabled.empty() ? "baseline" : "baseline: " + describeEffects(setup.plan.enabled),
                                     setup.plan.enabled, out.paper.back(), resolved0, out.diagnosis.twin_runs));
  ledger.append(out.versions.back());
  base.save((dir / "signals" / "v0.yaml").string(), "v0", out.versions.back().description);
  ComparisonRecord{"v0", out.paper.back(), resolved0, out.diagnosis.attribution}.save((dir / "comparison" / "v0.yaml").string());

  // v1: the effect chosen by calibrated fit, if any.
  if (schedule.calibrations) {
    std::vector<std::vector<EnabledEffect>> first;
    for (const CandidateEffect* c : screenedCandidates(out.diagnosis, setup.plan, setup.selection))
      first.push_back(setup.withFixed(withEffect(setup.plan.enabled, *c, c->step)));
    schedule.calibrations(first);
  }
  out.selection = selectModel(measured, memo_twin, out.diagnosis, setup.plan, cfg, setup.calibrator, setup.selection,
                              dir.string(), say);
  saveSelection(out.selection, (dir / "selection.yaml").string());
  // the chosen model is the best one (several base candidates share the name kBaseCandidate)
  const SelectedModel* chosen = out.selection.chosen.empty() ? nullptr : &out.selection.models.front();
  if (!chosen) {
    say("no effect added: " + out.selection.verdict);
  } else {
    const CandidateEffect* cand = nullptr;
    for (const auto& c : setup.plan.candidates)
      if (c.effect == chosen->effect && c.parameter == chosen->parameter) cand = &c;
    out.calibration = EffectCalibration{*cand, chosen->calibration, chosen->effects};
    const PassSignals best = memo_twin(chosen->effects, setup.plan.baseline_seed);
    out.paper.push_back(computePaperMetrics(measured, best, cfg));
    const auto resolved1 = resolveResiduals(measured, best, cfg);
    const std::string probability =
        " (probability " + core::formatNumber(std::round(1000.0 * chosen->probability) / 10.0) + " %)";
    const std::string desc =
        isBaseCandidate(cand->effect)
            ? "base recalibrated, no effect added: " + cand->parameter + " changed by " + core::formatNumber(chosen->value) + probability
            : "+" + cand->effect + " calibrated: " + cand->parameter + " = " + core::formatNumber(chosen->value) + probability;
    out.versions.push_back(makeVersion("v1", "v0", desc, chosen->effects, out.paper.back(), resolved1,
                                       chosen->evaluations));
    ledger.append(out.versions.back());
    best.save((dir / "signals" / "v1.yaml").string(), "v1", desc);
    ComparisonRecord{"v1", out.paper.back(), resolved1, std::nullopt}.save((dir / "comparison" / "v1.yaml").string());
  }
  out.table = errorTable(out.versions);
  return out;
}

}  // namespace soilbin_twin::compare
