// SPDX-License-Identifier: MIT
// End-to-end of the comparison chain on data with a hidden effect, with a cheap analytic
// stand-in for the DEM twin (the DEM itself is tested in test/unit/dem): metrics → resolved
// residuals → seed-to-seed noise floor → fingerprints with common random numbers →
// attribution → calibration of the top effect → ledger shows the error fall.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <random>

#include <yaml-cpp/yaml.h>

#include "soilbin_twin/compare/attribution.h"
#include "soilbin_twin/compare/calibrator.h"
#include "soilbin_twin/compare/comparison_record.h"
#include "soilbin_twin/compare/diagnosis.h"
#include "soilbin_twin/compare/diagnosis_loop.h"
#include "soilbin_twin/compare/model_ledger.h"
#include "soilbin_twin/compare/model_selection.h"
#include "soilbin_twin/compare/paper_metrics.h"
#include "soilbin_twin/compare/resolved_residuals.h"
#include "soilbin_twin/core/analytic_truth.h"

using namespace soilbin_twin::compare;

namespace {

const CompareConfig kCfg;
const char* kEffects[] = {"depth_compaction", "soil_tool_adhesion", "capillary_cohesion", "rate_damping"};

/// Analytic stand-in for a twin run. Effect parameters (0 = off):
/// depth_compaction φ_d [1/m]: strength × (1 + φ_d z) (VP curve steepens; HP and sweep at
/// z = 0.25 m grow by 1 + 0.25 φ_d); soil_tool_adhesion φ_a: draught × (1 + 0.5 φ_a), HP
/// shaft × (1 + 0.05 φ_a); capillary_cohesion φ_c: VP + φ_c·1.5e5 Pa, HP and sweep
/// × (1 + 0.4 φ_c), sensor travel × (1 + 0.3 φ_c); rate_damping φ_r: ramp overshoot
/// × (1 + φ_r (0.5 − x)/0.5) for x < 0.5 m; the base candidate (kBaseCandidate, a change
/// φ_b of a base parameter, may be negative): HP × (1 + φ_b), sweep × (1 + 0.6 φ_b), VP
/// × (1 + 0.8 φ_b), sensor travel × (1 − 0.5 φ_b). Seed: the bed — a packing factor N(1, 1 %) on
/// all forces, sensor travel N(1, 2 %), 3 % white noise per force sample.
PassSignals toyTwin(const std::map<std::string, double>& phi, unsigned seed) {
  auto p = [&](const char* k) { return phi.count(k) ? phi.at(k) : 0.0; };
  soilbin_twin::core::AnalyticTruthSpec spec;
  spec.row_spacing_m = 0.01;
  const double pd = p("depth_compaction"), pa = p("soil_tool_adhesion"), pc = p("capillary_cohesion"),
               pr = p("rate_damping"), pb = p(kBaseCandidate);
  std::mt19937 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  const double g = 1.0 + 0.01 * n01(rng), travel = 1.0 + 0.02 * n01(rng);
  spec.sensor_travel_m *= travel * (1.0 + 0.3 * pc) * (1.0 - 0.5 * pb);
  auto s = PassSignals::fromTruthRun(soilbin_twin::core::makeAnalyticTruthRun(spec), kCfg.hp_cone_area_m2,
                                     kCfg.vp_cone_area_m2);
  auto ramp = [&](double x) { return x < 0.5 ? 1.0 + pr * (0.5 - x) / 0.5 : 1.0; };
  for (std::size_t i = 0; i < s.hp_x_m.size(); ++i)
    s.hp_cpr_pa[i] *= g * (1.0 + 0.25 * pd) * (1.0 + 0.4 * pc) * (1.0 + 0.05 * pa) * (1.0 + pb) * ramp(s.hp_x_m[i]) *
                      (1.0 + 0.03 * n01(rng));
  for (std::size_t i = 0; i < s.sweep_x_m.size(); ++i)
    s.sweep_force_n[i] *= g * (1.0 + 0.25 * pd) * (1.0 + 0.4 * pc) * (1.0 + 0.5 * pa) * (1.0 + 0.6 * pb) *
                          ramp(s.sweep_x_m[i]) * (1.0 + 0.03 * n01(rng));
  for (auto& c : s.vp)
    for (std::size_t i = 0; i < c.depth_m.size(); ++i)
      c.cpr_pa[i] = c.cpr_pa[i] * g * (1.0 + pd * c.depth_m[i]) * (1.0 + 0.8 * pb) * (1.0 + 0.03 * n01(rng)) + pc * 1.5e5;
  return s;
}

/// The toy twin behind the library's TwinRunner interface (one parameter per effect).
PassSignals runToy(const std::vector<EnabledEffect>& effects, unsigned seed) {
  std::map<std::string, double> phi;
  for (const auto& e : effects) phi[e.name] = isBaseCandidate(e.name) ? e.params.at("strength_change") : e.params.at("phi");
  return toyTwin(phi, seed);
}

/// Baseline twin on seed 1, replicates on seeds 2..7, fingerprints with step 0.5 on seed 1.
DiagnosisPlan plan() {
  DiagnosisPlan p;
  for (const char* e : kEffects) p.candidates.push_back({e, "phi", 0.5, 0.0, 5.0});
  return p;
}

/// Diagnose, calibrate the top effect's parameter on the whitened residual χ² (starting
/// from the fingerprint step, not from the NNLS estimate) and record v0 and v1 in a ledger.
void addCalibrateAndCheck(const PassSignals& measured, const std::string& expected, double true_phi,
                          const std::string& ledger_name) {
  std::vector<std::string> progress;
  const auto d = diagnose(measured, runToy, plan(), kCfg, [&](const std::string& s) { progress.push_back(s); });
  EXPECT_EQ(d.twin_runs, 1 + 6 + 4);
  EXPECT_EQ(progress.size(), 12u);
  ASSERT_EQ(d.attribution.ranking.front().effect, expected) << d.attribution.summary;
  ASSERT_TRUE(d.attribution.ranking.front().significant) << d.attribution.summary;
  EXPECT_NE(d.attribution.verdict, Verdict::kNoMissingEffect);

  CandidateEffect top;
  for (const auto& c : plan().candidates)
    if (c.effect == expected) top = c;
  CalibratorConfig cc;
  cc.max_evaluations = 30;
  cc.xtol_rel = 1e-4;
  const auto cal = calibrateEffect(measured, runToy, top, plan(), d, kCfg, cc);
  const auto& res = cal.calibration;
  ASSERT_TRUE(res.found);
  // Stated tolerance: the parameter is recovered within 10 %.
  EXPECT_NEAR(res.best_x[0], true_phi, 0.10 * true_phi) << expected;
  ASSERT_EQ(cal.effects.size(), 1u);
  EXPECT_EQ(cal.effects[0].name, expected);
  EXPECT_LT(res.best_value, whitenedChi2(d.baseline, d.noise));

  const auto before = computePaperMetrics(measured, runToy({}, 1), kCfg);
  const auto after = computePaperMetrics(measured, runToy(cal.effects, 1), kCfg);
  EXPECT_LE(after.average_deviation_pct, 0.5 * before.average_deviation_pct)
      << "before " << before.average_deviation_pct << " %, after " << after.average_deviation_pct << " %";

  const std::string path = "/tmp/soilbin_compare_test_" + ledger_name;
  std::remove(path.c_str());
  auto ledger = ModelLedger::open(path);
  ledger.append({"v0", "", "baseline", {}, {}, before.metrics, d.twin_runs});
  ledger.append({"v1", "v0", "+" + expected + " calibrated", cal.effects, {}, after.metrics, res.objective_calls});
  const auto h = ModelLedger::open(path).errorHistory("average_deviation");
  ASSERT_EQ(h.size(), 2u);
  EXPECT_LT(h[1].second, h[0].second);
}

}  // namespace

TEST(ComparePipeline, HiddenDepthCompactionIsFoundCalibratedAndTheErrorFalls) {
  addCalibrateAndCheck(toyTwin({{"depth_compaction", 2.0}}, 99), "depth_compaction", 2.0, "ledger_compaction.yaml");
}

TEST(ComparePipeline, HiddenSoilToolAdhesionIsFoundCalibratedAndTheErrorFalls) {
  addCalibrateAndCheck(toyTwin({{"soil_tool_adhesion", 0.6}}, 98), "soil_tool_adhesion", 0.6, "ledger_adhesion.yaml");
}

TEST(ComparePipeline, NegativeControlBaselineOnAnotherSeedShowsNoMissingEffect) {
  const auto d = diagnose(toyTwin({}, 77), runToy, plan(), kCfg);
  EXPECT_EQ(d.attribution.verdict, Verdict::kNoMissingEffect) << d.attribution.summary;
  for (const auto& c : d.attribution.ranking) EXPECT_FALSE(c.significant) << c.effect << " " << c.score;
}

TEST(ComparePipeline, FailedTwinRunsAreHandledAndBadPlansRefused) {
  const auto measured = toyTwin({{"depth_compaction", 2.0}}, 99);
  const auto d = diagnose(measured, runToy, plan(), kCfg);
  // Every third twin run "blows up": the calibration penalises them and still converges.
  int runs = 0;
  auto fragile = [&runs](const std::vector<EnabledEffect>& e, unsigned seed) {
    if (++runs % 3 == 0) throw std::runtime_error("DEM blew up: particles left the bin");
    return runToy(e, seed);
  };
  CalibratorConfig cc;
  cc.max_evaluations = 30;
  const auto cal = calibrateEffect(measured, fragile, plan().candidates[0], plan(), d, kCfg, cc);
  EXPECT_GT(cal.calibration.failed, 0);
  EXPECT_NEAR(cal.calibration.best_x[0], 2.0, 0.2);
  EXPECT_EQ(cal.calibration.failed, runs / 3);
  auto bad = plan();
  bad.replicate_seeds = {1, 2, 3};
  EXPECT_THROW(diagnose(measured, runToy, bad, kCfg), std::invalid_argument);
  bad = plan();
  bad.candidates[0].step = 0.0;
  EXPECT_THROW(diagnose(measured, runToy, bad, kCfg), std::invalid_argument);
}

TEST(ComparePipeline, ComparisonRecordIsReadableYaml) {
  const auto measured = toyTwin({{"depth_compaction", 2.0}}, 99);
  const auto twin = toyTwin({}, 1);
  ComparisonRecord rec{"v0", computePaperMetrics(measured, twin, kCfg), resolveResiduals(measured, twin, kCfg),
                       diagnose(measured, runToy, plan(), kCfg).attribution};
  const std::string path = "/tmp/soilbin_compare_test_record.yaml";
  rec.save(path);
  const YAML::Node y = YAML::LoadFile(path);
  EXPECT_EQ(y["format"].as<std::string>(), "soilbin_comparison");
  EXPECT_EQ(y["residual"]["names"].size(), ResidualLayout(kCfg).size());
  EXPECT_EQ(y["residual"]["value"].size(), ResidualLayout(kCfg).size());
  EXPECT_EQ(y["metrics"].size(), rec.paper.metrics.size() + rec.resolved.metrics.size());
  EXPECT_EQ(y["attribution"]["ranking"][0]["effect"].as<std::string>(), "depth_compaction");
  EXPECT_TRUE(y["attribution"]["ranking"][0]["significant"].as<bool>());
  EXPECT_NEAR(y["phases_m"]["push_end"].as<double>(), rec.resolved.phases.push_end_m, 1e-9);
}

// ------------------------------------------------------------------ selection by calibrated fit

namespace {

CalibratorConfig selectionCalibrator() {
  CalibratorConfig cc;
  cc.max_evaluations = 20;
  cc.xtol_rel = 1e-3;
  return cc;
}

/// The toy twin with an extra catalog name, `capillary_twin`, that acts exactly like
/// capillary_cohesion: two candidates the data cannot tell apart.
PassSignals runToyWithTwinEffect(const std::vector<EnabledEffect>& effects, unsigned seed) {
  std::vector<EnabledEffect> e = effects;
  for (auto& x : e)
    if (x.name == "capillary_twin") x.name = "capillary_cohesion";
  return runToy(e, seed);
}

}  // namespace

TEST(ModelSelection, TheHiddenEffectWinsByCalibratedFitWithAProbabilityThatMeansIt) {
  const auto measured = toyTwin({{"soil_tool_adhesion", 0.6}}, 98);
  const auto d = diagnose(measured, runToy, plan(), kCfg);
  SelectionConfig sel;
  const auto r = selectModel(measured, runToy, d, plan(), kCfg, selectionCalibrator(), sel);
  ASSERT_GE(r.models.size(), 2u);
  EXPECT_EQ(r.chosen, "soil_tool_adhesion") << r.verdict;
  EXPECT_EQ(r.models.front().effect, "soil_tool_adhesion");
  EXPECT_GT(r.models.front().probability, 0.9) << r.verdict;
  EXPECT_NEAR(r.models.front().value, 0.6, 0.06);
  EXPECT_TRUE(r.effect_beats_baseline);
  EXPECT_FALSE(r.ambiguous);
  double sum = 0.0;
  for (const auto& m : r.models) sum += m.probability;
  EXPECT_NEAR(sum, 1.0, 1e-12);
  const double t = studentTQuantile(kCfg.attribution.significance_sigma, d.noise.replicates - 1);
  EXPECT_NEAR(r.penalty, t * t, 1e-9) << "criterion significance: the screening's threshold";
  sel.criterion = "bic";
  EXPECT_NEAR(selectModel(measured, runToy, d, plan(), kCfg, selectionCalibrator(), sel).penalty,
              std::log(static_cast<double>(r.dof)), 1e-12);
  EXPECT_GE(r.misfit_scale, 1.0);
  for (const auto& m : r.models) EXPECT_NEAR(m.ic, m.chi2 / r.misfit_scale + m.parameters * r.penalty, 1e-9);
  // the best model's scaled χ² is at most its degrees of freedom
  EXPECT_LE(r.models.front().chi2 / r.misfit_scale, r.dof - 1 + 1e-9);
}

TEST(ModelSelection, TheBaselineWinsOnAControlAndNothingIsAdded) {
  const auto measured = toyTwin({}, 77);
  const auto d = diagnose(measured, runToy, plan(), kCfg);
  SelectionConfig sel;
  sel.top_k = 4;
  const auto r = selectModel(measured, runToy, d, plan(), kCfg, selectionCalibrator(), sel);
  EXPECT_EQ(r.chosen, "") << r.verdict;
  EXPECT_FALSE(r.effect_beats_baseline) << r.verdict;
}

TEST(ModelSelection, TwoCandidatesTheDataCannotTellApartAreNamedAndNotAdded) {
  auto p = plan();
  p.candidates.push_back({"capillary_twin", "phi", 0.5, 0.0, 5.0});
  const auto measured = toyTwin({{"capillary_cohesion", 0.5}}, 97);
  const auto d = diagnose(measured, runToyWithTwinEffect, p, kCfg);
  SelectionConfig sel;
  const auto r = selectModel(measured, runToyWithTwinEffect, d, p, kCfg, selectionCalibrator(), sel);
  EXPECT_TRUE(r.ambiguous) << r.verdict;
  EXPECT_EQ(r.chosen, "") << "an ambiguous pair is added only when asked";
  EXPECT_NE(r.verdict.find("capillary_cohesion"), std::string::npos) << r.verdict;
  EXPECT_NE(r.verdict.find("capillary_twin"), std::string::npos) << r.verdict;
  EXPECT_NE(r.verdict.find("Ambiguous"), std::string::npos) << r.verdict;
  sel.add_when_ambiguous = true;
  sel.parallel = 2;  // the same result with the calibrations side by side
  const auto asked = selectModel(measured, runToyWithTwinEffect, d, p, kCfg, selectionCalibrator(), sel);
  EXPECT_TRUE(asked.chosen == "capillary_cohesion" || asked.chosen == "capillary_twin") << asked.verdict;
  ASSERT_EQ(asked.models.size(), r.models.size());
  for (std::size_t i = 0; i < r.models.size(); ++i) {
    EXPECT_EQ(asked.models[i].effect, r.models[i].effect);
    EXPECT_DOUBLE_EQ(asked.models[i].chi2, r.models[i].chi2);
  }
}

TEST(ModelSelection, CalibrationBedsCompareEveryModelOnTheMeanOfTheSameBeds) {
  const auto measured = toyTwin({{"soil_tool_adhesion", 0.6}}, 98);
  DiagnosisPlan p = plan();
  p.fingerprint_beds = 2;
  p.calibration_beds = 3;
  int runs = 0;
  const TwinRunner counted = [&](const std::vector<EnabledEffect>& e, unsigned seed) {
    ++runs;
    return runToy(e, seed);
  };
  const auto d = diagnose(measured, counted, p, kCfg);
  EXPECT_EQ(d.beds(3), (std::vector<unsigned>{1, 2, 3}));  // the baseline's bed, then the replicates'
  EXPECT_EQ(runs, 1 + 6 + 4 * 2);  // baseline, replicates, four fingerprints on two beds
  for (const auto& f : d.fingerprints) EXPECT_EQ(f.beds, 2);
  const auto r = selectModel(measured, runToy, d, p, kCfg, selectionCalibrator(), SelectionConfig{});
  EXPECT_EQ(r.chosen, "soil_tool_adhesion") << r.verdict;
  EXPECT_NEAR(r.models.front().value, 0.6, 0.06);
  const NoiseFloor of_mean = d.noise.forTwinMean(3);
  for (const auto& m : r.models) {
    const ResidualVector mean = meanResidual(measured, runToy, m.effects, {1, 2, 3}, kCfg);
    EXPECT_TRUE(m.residual.value.isApprox(mean.value)) << m.name() << ": not the mean over beds 1-3";
    EXPECT_NEAR(m.chi2, whitenedChi2(mean, of_mean), 1e-9 * m.chi2) << m.name();
  }
  // the calibration's objective is the same mean against the same noise
  const auto cal = calibrateEffect(measured, runToy, p.candidates[1], p, d, kCfg, selectionCalibrator());
  EXPECT_NEAR(cal.calibration.best_value, whitenedChi2(meanResidual(measured, runToy, cal.effects, {1, 2, 3}, kCfg), of_mean),
              1e-9 * cal.calibration.best_value);
  p.calibration_beds = 8;
  EXPECT_THROW(p.validate(3), std::invalid_argument);
}

TEST(ModelSelection, TheScreeningEvaluationsAreTheRunsDiagnoseMakesInItsOrder) {
  // a farm (twin/evaluation_farm.h) shares out screeningEvaluations() before diagnose() asks
  // for them: the list must be diagnose()'s calls, in order, so that no process waits for a run
  // nobody announced
  const auto measured = toyTwin({{"soil_tool_adhesion", 0.6}}, 98);
  DiagnosisPlan p = plan();
  p.fingerprint_beds = 2;
  p.enabled = {{"depth_compaction", {{"phi", 0.1}}}};
  std::vector<Evaluation> calls;
  const TwinRunner recorded = [&](const std::vector<EnabledEffect>& e, unsigned seed) {
    calls.push_back({e, seed});
    return runToy(e, seed);
  };
  diagnose(measured, recorded, p, kCfg);
  const std::vector<Evaluation> announced = screeningEvaluations(p);
  ASSERT_EQ(announced.size(), calls.size());
  EXPECT_EQ(announced.size(), 1u + 6u + 4u * 2u);
  for (std::size_t i = 0; i < calls.size(); ++i) {
    EXPECT_EQ(announced[i].seed, calls[i].seed) << "run " << i;
    ASSERT_EQ(announced[i].effects.size(), calls[i].effects.size()) << "run " << i;
    for (std::size_t k = 0; k < calls[i].effects.size(); ++k) {
      EXPECT_EQ(announced[i].effects[k].name, calls[i].effects[k].name) << "run " << i;
      EXPECT_EQ(announced[i].effects[k].params, calls[i].effects[k].params) << "run " << i;
    }
  }
}

TEST(ModelSelection, AReplicateBedThatFailedIsNoBedOfTheFingerprintsOrTheCalibration) {
  // Bed 2 blows up whatever runs on it: it is left out of the noise floor, and the
  // fingerprints and the calibration take the next beds that ran (1, 3, 4), not bed 2.
  const auto measured = toyTwin({{"soil_tool_adhesion", 0.6}}, 98);
  const TwinRunner bed2_fails = [](const std::vector<EnabledEffect>& e, unsigned seed) {
    if (seed == 2) throw std::runtime_error("DEM blew up on bed 2");
    return runToy(e, seed);
  };
  DiagnosisPlan p = plan();
  p.fingerprint_beds = 3;
  p.calibration_beds = 3;
  const auto d = diagnose(measured, bed2_fails, p, kCfg);
  EXPECT_EQ(d.bed_seeds, (std::vector<unsigned>{1, 3, 4, 5, 6, 7}));
  EXPECT_EQ(d.beds(3), (std::vector<unsigned>{1, 3, 4}));
  ASSERT_EQ(d.failures.size(), 1u) << "only the replicate run on bed 2 failed";
  for (const auto& f : d.fingerprints) EXPECT_EQ(f.beds, 3) << f.effect;
  const auto cal = calibrateEffect(measured, bed2_fails, p.candidates[1], p, d, kCfg, selectionCalibrator());
  EXPECT_EQ(cal.calibration.failed, 0) << "a calibration evaluation ran on the failed bed";
  EXPECT_NEAR(cal.calibration.best_x[0], 0.6, 0.06);
}

namespace {

/// The plan with the base candidate: a change of the toy's base strength in [−0.6, 0.6].
DiagnosisPlan planWithBase() {
  DiagnosisPlan p = plan();
  p.candidates.push_back({kBaseCandidate, "strength_change", 0.1, -0.6, 0.6});
  return p;
}

}  // namespace

TEST(ModelSelection, AChangedBaseParameterIsFoundAsTheBaseCandidateNeverAsAnEffect) {
  // The truth is the baseline with a weaker base (−0.3), which no catalog effect can make:
  // the base candidate is screened in the direction that helps (negative), calibrated to the
  // change, and the verdict names a recalibration of the base model, not a missing effect.
  const auto measured = toyTwin({{kBaseCandidate, -0.3}}, 96);
  DiagnosisSetup setup;
  setup.source = "toy";
  setup.compare = kCfg;
  setup.plan = planWithBase();
  for (const auto& c : setup.plan.candidates) setup.catalog.push_back({c, {}});
  setup.calibrator = selectionCalibrator();
  const std::string dir = "/tmp/soilbin_compare_test_base_loop";
  std::filesystem::remove_all(dir);
  const auto loop = runDiagnosisLoop(setup, measured, runToy, dir);
  const auto& d = loop.diagnosis;
  const auto& top = d.attribution.ranking.front();
  ASSERT_EQ(top.effect, kBaseCandidate) << d.attribution.summary;
  EXPECT_EQ(top.direction, -1);
  EXPECT_TRUE(top.helps);
  EXPECT_TRUE(top.significant) << d.attribution.summary;
  EXPECT_LT(top.amplitude, 0.0);
  for (const auto& c : d.attribution.ranking)
    if (!isBaseCandidate(c.effect)) { EXPECT_EQ(c.direction, 1) << c.effect << ": an effect is one-sided"; }
  const auto& r = loop.selection;
  EXPECT_EQ(r.chosen, kBaseCandidate) << r.verdict;
  EXPECT_NEAR(r.models.front().value, -0.3, 0.03) << r.verdict;
  EXPECT_EQ(r.models.front().name(), "base recalibration (strength_change)");
  EXPECT_NE(r.verdict.find("No missing physical effect found"), std::string::npos) << r.verdict;
  EXPECT_EQ(r.verdict.find(" is added"), std::string::npos) << r.verdict;
  // v1 is the base model recalibrated: its change is a base parameter, not an effect, in the
  // loop's result and in the ledger it writes
  ASSERT_EQ(loop.versions.size(), 2u);
  for (const auto& v : {loop.versions[1], ModelLedger::open(dir + "/ledger.yaml").versions().at(1)}) {
    EXPECT_TRUE(v.effects.empty());
    EXPECT_NEAR(v.base_params.at("strength_change"), -0.3, 0.03);
    EXPECT_EQ(v.description.rfind("base recalibrated, no effect added", 0), 0u) << v.description;
  }
  EXPECT_LT(loop.paper.back().average_deviation_pct, 0.5 * loop.paper.front().average_deviation_pct);
  std::filesystem::remove_all(dir);
}

TEST(ModelSelection, TheBaseCandidateTakesNeitherAHiddenEffectNorAControl) {
  const DiagnosisPlan p = planWithBase();
  SelectionConfig sel;
  sel.top_k = 5;
  const auto with_effect = toyTwin({{"soil_tool_adhesion", 0.6}}, 95);
  const auto d = diagnose(with_effect, runToy, p, kCfg);
  const auto r = selectModel(with_effect, runToy, d, p, kCfg, selectionCalibrator(), sel);
  EXPECT_EQ(r.chosen, "soil_tool_adhesion") << r.verdict;
  const auto control = toyTwin({}, 94);
  const auto dc = diagnose(control, runToy, p, kCfg);
  EXPECT_EQ(selectModel(control, runToy, dc, p, kCfg, selectionCalibrator(), sel).chosen, "") << "a control";
}
