// SPDX-License-Identifier: MIT
// Attribution on synthetic fingerprints with a known answer.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "soilbin_twin/compare/attribution.h"

using namespace soilbin_twin::compare;

namespace {

const CompareConfig kCfg;
constexpr double kSigma = 0.01;

ResidualVector emptyResidual() {
  const ResidualLayout l(kCfg);
  ResidualVector r;
  r.names = l.names();
  r.groups = l.groups();
  r.value = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(l.size()));
  r.valid.assign(l.size(), true);
  return r;
}

Eigen::Index at(const std::string& name) { return static_cast<Eigen::Index>(ResidualLayout(kCfg).index(name)); }

/// Physically shaped synthetic fingerprints (per unit parameter).
Fingerprint makeFp(const std::string& effect) {
  Fingerprint f;
  f.effect = effect;
  f.parameter = "phi";
  f.step = 1.0;
  f.s = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(ResidualLayout(kCfg).size()));
  f.valid.assign(static_cast<std::size_t>(f.s.size()), true);
  if (effect == "depth_compaction") {  // CPR slope with depth, a little more HP force
    for (int b = 0; b < 4; ++b) f.s[at("vp_cpr/band_0" + std::to_string(b))] = 0.1 * (b + 1);
    f.s[at("hp_cpr/steady")] = 0.05;
  } else if (effect == "soil_tool_adhesion") {  // proportional to tool area: sweep
    for (const char* w : {"ramp", "steady", "end_wall"}) f.s[at(std::string("sweep/") + w)] = 0.15;
    f.s[at("hp_cpr/steady")] = 0.02;
  } else if (effect == "capillary_cohesion") {  // near-constant CPR offset, sensor moves earlier
    for (int b = 0; b < 4; ++b) f.s[at("vp_cpr/band_0" + std::to_string(b))] = 0.15;
    f.s[at("hp_cpr/steady")] = 0.1;
    f.s[at("sweep/steady")] = 0.1;
    f.s[at("trajectory/approach/x")] = 0.05;
  } else if (effect == "clump_shape") {  // sensor carried farther
    f.s[at("trajectory/push/x")] = 0.1;
    f.s[at("trajectory/side/x")] = 0.12;
    f.s[at("hp_cpr/end_wall")] = 0.08;
  } else if (effect == "rate_damping") {  // ramp overshoot
    f.s[at("hp_cpr/ramp")] = 0.12;
    f.s[at("sweep/ramp")] = 0.1;
  }
  return f;
}

std::vector<Fingerprint> catalog() {
  std::vector<Fingerprint> c;
  for (const char* e : {"depth_compaction", "soil_tool_adhesion", "capillary_cohesion", "clump_shape", "rate_damping"})
    c.push_back(makeFp(e));
  return c;
}

/// Baseline residual d = −Σ a_k s_k + N(0, σ²) (the measurement holds the effects the
/// baseline lacks, so the baseline's sim − meas is minus their fingerprints).
ResidualVector observed(const std::vector<std::pair<std::string, double>>& hidden, unsigned seed) {
  ResidualVector r = emptyResidual();
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, kSigma);
  for (Eigen::Index i = 0; i < r.value.size(); ++i) r.value[i] = n(rng);
  for (const auto& [e, a] : hidden) r.value -= a * makeFp(e).s;
  return r;
}

/// Four standard deviations of the least-squares amplitude of `effect` under white noise
/// kSigma: 4 σ sqrt([(SᵀS)⁻¹]_kk) — the tolerance a correct estimator meets.
double tolerance(const std::vector<Fingerprint>& cat, const std::string& effect) {
  Eigen::MatrixXd S(cat.front().s.size(), static_cast<Eigen::Index>(cat.size()));
  Eigen::Index k = -1;
  for (std::size_t j = 0; j < cat.size(); ++j) {
    S.col(static_cast<Eigen::Index>(j)) = cat[j].s;
    if (cat[j].effect == effect) k = static_cast<Eigen::Index>(j);
  }
  const Eigen::MatrixXd inv = (S.transpose() * S).inverse();
  return 4.0 * kSigma * std::sqrt(inv(k, k));
}

const CandidateScore& byName(const AttributionResult& a, const std::string& e) {
  for (const auto& c : a.ranking)
    if (c.effect == e) return c;
  throw std::runtime_error("no candidate " + e);
}

}  // namespace

TEST(Nnls, HandCases) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Identity(2, 2);
  Eigen::VectorXd b(2);
  b << 1.0, -1.0;
  const auto x = nnls(A, b);
  EXPECT_NEAR(x[0], 1.0, 1e-12);
  EXPECT_NEAR(x[1], 0.0, 1e-12);
  // A = [[1, 1], [0, 1], [1, 0]], b = [2, 1, 1] is fitted exactly by x = [1, 1].
  Eigen::MatrixXd B(3, 2);
  B << 1, 1, 0, 1, 1, 0;
  Eigen::VectorXd c(3);
  c << 2, 1, 1;
  const auto y = nnls(B, c);
  EXPECT_NEAR(y[0], 1.0, 1e-10);
  EXPECT_NEAR(y[1], 1.0, 1e-10);
  // Unconstrained optimum has a negative entry: b = [1, -1, 0] with A = B → x = [0.5, 0] (hand: min over x0 of (x0-1)² + 1 + x0²).
  c << 1, -1, 0;
  const auto z = nnls(B, c);
  EXPECT_NEAR(z[0], 0.5, 1e-10);
  EXPECT_NEAR(z[1], 0.0, 1e-10);
}

TEST(NoiseFloor, SampleCovarianceAcrossReplicatesWithFloor) {
  std::vector<ResidualVector> reps(3, emptyResidual());
  const double v[3] = {0.1, 0.2, 0.3};  // sample variance (n − 1) = 0.01
  for (int k = 0; k < 3; ++k) {
    reps[static_cast<std::size_t>(k)].value[0] = v[k];
    reps[static_cast<std::size_t>(k)].value[2] = -2.0 * v[k];  // perfectly anti-correlated with [0]
  }
  reps[1].valid[5] = false;
  const auto f = NoiseFloor::fromReplicates(reps, kCfg.noise);
  const double floor2 = kCfg.noise.min_sigma * kCfg.noise.min_sigma;
  // Σ = (1 + ratio)·((1 − λ)S + λ diag S) + floor²·I with ratio 1 (the measurement is one
  // more bed) and λ = 0.3: the off-diagonal shrinks, the diagonal stays.
  EXPECT_NEAR(f.covariance(0, 0), 2.0 * 0.01 + floor2, 1e-12);
  EXPECT_NEAR(f.covariance(0, 2), 2.0 * 0.7 * -0.02, 1e-12);
  EXPECT_NEAR(f.covariance(2, 2), 2.0 * 0.04 + floor2, 1e-12);
  EXPECT_NEAR(f.sigma[0], std::sqrt(0.02 + floor2), 1e-12);
  EXPECT_DOUBLE_EQ(f.sigma[1], kCfg.noise.min_sigma);  // all replicates equal: floor only
  EXPECT_DOUBLE_EQ(f.sigma[5], kCfg.noise.min_sigma);  // invalid in one replicate
  EXPECT_DOUBLE_EQ(f.covariance(5, 0), 0.0);
  reps.pop_back();
  EXPECT_THROW(NoiseFloor::fromReplicates(reps, kCfg.noise), std::invalid_argument);
}

TEST(Attribution, CorrelatedBedNoiseIsNotMistakenForAnEffect) {
  // A packing-density change moves every force component together; a fingerprint along
  // that direction must not be significant when the covariance knows the direction.
  Fingerprint f = makeFp("depth_compaction");
  Eigen::VectorXd bed = f.s.normalized();
  NoiseFloor noise = NoiseFloor::uniform(34, kSigma);
  noise.covariance += 0.2 * 0.2 * bed * bed.transpose();  // bed variance along that direction
  noise.sigma = noise.covariance.diagonal().cwiseSqrt();
  ResidualVector r = observed({}, 24);
  r.value -= 0.2 * bed;  // a one-sigma bed difference
  const auto diag_only = attributeResidual(r, {f}, NoiseFloor::uniform(34, kSigma), kCfg.attribution);
  EXPECT_TRUE(diag_only.ranking.front().significant);  // what a diagonal Σ would claim
  const auto full = attributeResidual(r, {f}, noise, kCfg.attribution);
  EXPECT_FALSE(full.ranking.front().significant) << full.summary;
  EXPECT_EQ(full.verdict, Verdict::kNoMissingEffect);
}

TEST(Fingerprint, FiniteDifferenceFromCommonRandomNumberRuns) {
  ResidualVector off = emptyResidual(), on = emptyResidual();
  off.value[3] = 0.1;
  on.value[3] = 0.4;
  on.valid[4] = false;
  const auto f = Fingerprint::fromRuns("e", "phi", 0.5, off, on);
  EXPECT_NEAR(f.s[3], 0.6, 1e-12);
  EXPECT_FALSE(f.valid[4]);
  EXPECT_THROW(Fingerprint::fromRuns("e", "phi", 0.0, off, on), std::invalid_argument);
}

TEST(Attribution, HiddenEffectRanksFirstAndAmplitudeIsRecovered) {
  const auto res = attributeResidual(observed({{"depth_compaction", 0.5}}, 11), catalog(),
                                     NoiseFloor::uniform(34, kSigma), kCfg.attribution);
  ASSERT_FALSE(res.ranking.empty());
  EXPECT_EQ(res.ranking.front().effect, "depth_compaction") << res.summary;
  EXPECT_TRUE(res.ranking.front().significant);
  EXPECT_GT(res.ranking.front().confidence, 0.999);
  EXPECT_NEAR(res.ranking.front().amplitude, 0.5, tolerance(catalog(), "depth_compaction"));
  EXPECT_GT(res.explained_fraction, 0.9);
  EXPECT_EQ(res.verdict, Verdict::kExplained) << res.summary;
  EXPECT_TRUE(res.ambiguous_pairs.empty());
  const auto metrics = attributionMetrics(res);
  ASSERT_EQ(metrics.size(), res.ranking.size() + res.unexplained.size());
  EXPECT_EQ(metrics.front().name, "attribution/depth_compaction");
  EXPECT_EQ(metrics.front().window, "rank_1");
  EXPECT_DOUBLE_EQ(metrics.front().error, 100.0 * res.ranking.front().fraction_alone);
}

TEST(Attribution, SecondHiddenEffect) {
  const auto res = attributeResidual(observed({{"soil_tool_adhesion", 0.8}}, 12), catalog(),
                                     NoiseFloor::uniform(34, kSigma), kCfg.attribution);
  EXPECT_EQ(res.ranking.front().effect, "soil_tool_adhesion") << res.summary;
  EXPECT_NEAR(res.ranking.front().amplitude, 0.8, tolerance(catalog(), "soil_tool_adhesion"));
  EXPECT_EQ(res.verdict, Verdict::kExplained);
}

TEST(Attribution, TwoHiddenEffectsAreBothFound) {
  const auto res = attributeResidual(observed({{"clump_shape", 0.6}, {"rate_damping", 0.4}}, 13), catalog(),
                                     NoiseFloor::uniform(34, kSigma), kCfg.attribution);
  EXPECT_NEAR(byName(res, "clump_shape").amplitude, 0.6, tolerance(catalog(), "clump_shape"));
  EXPECT_NEAR(byName(res, "rate_damping").amplitude, 0.4, tolerance(catalog(), "rate_damping"));
  EXPECT_NEAR(byName(res, "depth_compaction").amplitude, 0.0, tolerance(catalog(), "depth_compaction"));
  EXPECT_EQ(res.verdict, Verdict::kExplained);
}

TEST(Attribution, NegativeControlReportsNothingAboveNoise) {
  for (unsigned seed : {21u, 22u, 23u}) {
    const auto res = attributeResidual(observed({}, seed), catalog(), NoiseFloor::uniform(34, kSigma),
                                       kCfg.attribution);
    EXPECT_EQ(res.verdict, Verdict::kNoMissingEffect) << res.summary;
    for (const auto& c : res.ranking) EXPECT_FALSE(c.significant) << c.effect;
    EXPECT_NE(res.summary.find("no missing effect above the noise floor"), std::string::npos);
  }
}

TEST(Attribution, DegeneratePairIsReportedAmbiguous) {
  auto cat = catalog();
  Fingerprint twin = makeFp("depth_compaction");
  twin.effect = "particle_density_gradient";
  twin.s *= 2.0;
  twin.s[at("hp_cpr/ramp")] = 0.01;  // almost the same direction
  cat.push_back(twin);
  const auto res = attributeResidual(observed({{"depth_compaction", 0.5}}, 14), cat,
                                     NoiseFloor::uniform(34, kSigma), kCfg.attribution);
  ASSERT_EQ(res.ambiguous_pairs.size(), 1u);
  const auto& top = res.ranking.front();
  EXPECT_TRUE(top.effect == "depth_compaction" || top.effect == "particle_density_gradient");
  ASSERT_EQ(top.ambiguous_with.size(), 1u);
  EXPECT_EQ(attributionMetrics(res).front().window, "rank_1_ambiguous");
  EXPECT_NE(res.summary.find("ambiguous"), std::string::npos) << res.summary;
}

TEST(Attribution, WhatNoCandidateExplainsIsUnexplainedWithItsShape) {
  ResidualVector r = observed({}, 15);
  r.value[at("trajectory/fall_back/z")] -= 0.2;  // sensor sinks back more than in the twin
  r.value[at("trajectory/fall_back/x")] -= 0.1;
  const auto res = attributeResidual(r, catalog(), NoiseFloor::uniform(34, kSigma), kCfg.attribution);
  EXPECT_EQ(res.verdict, Verdict::kUnexplained) << res.summary;
  ASSERT_FALSE(res.unexplained.empty());
  EXPECT_EQ(res.unexplained.front().group, "trajectory");
  EXPECT_EQ(res.unexplained.front().worst_component, "trajectory/fall_back/z");
  EXPECT_GT(res.unexplained.front().share, 0.9);
  EXPECT_NEAR(res.remainder[at("trajectory/fall_back/z")], 0.2, 0.03);
}

TEST(Attribution, PartlyExplainedKeepsTheRemainder) {
  ResidualVector r = observed({{"capillary_cohesion", 0.5}}, 16);
  r.value[at("trajectory/fall_back/z")] -= 0.2;
  const auto res = attributeResidual(r, catalog(), NoiseFloor::uniform(34, kSigma), kCfg.attribution);
  EXPECT_EQ(res.ranking.front().effect, "capillary_cohesion");
  EXPECT_EQ(res.verdict, Verdict::kPartlyExplained) << res.summary;
  EXPECT_EQ(res.unexplained.front().group, "trajectory");
}

TEST(Attribution, EffectPushingTheWrongWayIsNotSignificant) {
  const auto res = attributeResidual(observed({{"soil_tool_adhesion", -0.8}}, 17), catalog(),
                                     NoiseFloor::uniform(34, kSigma), kCfg.attribution);
  const auto& c = byName(res, "soil_tool_adhesion");
  EXPECT_FALSE(c.helps);
  EXPECT_FALSE(c.significant);
  EXPECT_NEAR(c.amplitude, 0.0, 1e-12);
  EXPECT_EQ(res.verdict, Verdict::kUnexplained);
}

TEST(Attribution, RecalibrationDirectionsAreProjectedOut) {
  // The whole misfit is a uniform HP CPR bias that recalibrating friction absorbs.
  ResidualVector r = observed({}, 18);
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(34, 1);
  const ResidualLayout layout(kCfg);
  for (const auto& n : layout.names())
    if (n.rfind("hp_cpr/", 0) == 0) J(at(n), 0) = 1.0;
  r.value += 0.3 * J.col(0);
  const auto without = attributeResidual(r, catalog(), NoiseFloor::uniform(34, kSigma), kCfg.attribution);
  EXPECT_NE(without.verdict, Verdict::kNoMissingEffect);
  const auto with = attributeResidual(r, catalog(), NoiseFloor::uniform(34, kSigma), kCfg.attribution, J);
  EXPECT_EQ(with.verdict, Verdict::kNoMissingEffect) << with.summary;
  EXPECT_EQ(with.dof, 33);
}

TEST(Attribution, WeakFingerprintIsNotDetectable) {
  auto cat = catalog();
  Fingerprint weak = makeFp("rate_damping");
  weak.effect = "tiny";
  weak.s *= 1e-4;
  cat.push_back(weak);
  const auto res = attributeResidual(observed({{"rate_damping", 0.5}}, 19), cat,
                                     NoiseFloor::uniform(34, kSigma), kCfg.attribution);
  EXPECT_FALSE(byName(res, "tiny").detectable);
  EXPECT_FALSE(byName(res, "tiny").significant);
}

TEST(Attribution, DetectabilityDoesNotDependOnTheParameterUnit) {
  // The same effect probed in a unit 100 times smaller: step x100, fingerprint per unit /100.
  auto cat = catalog();
  Fingerprint f = makeFp("rate_damping");
  f.effect = "rate_damping_in_other_units";
  f.step *= 100.0;
  f.s /= 100.0;
  cat.push_back(f);
  const auto res = attributeResidual(observed({{"rate_damping", 0.5}}, 19), cat,
                                     NoiseFloor::uniform(34, kSigma), kCfg.attribution);
  EXPECT_TRUE(byName(res, "rate_damping").detectable);
  EXPECT_TRUE(byName(res, "rate_damping_in_other_units").detectable);
  EXPECT_NEAR(byName(res, "rate_damping").score, byName(res, "rate_damping_in_other_units").score, 1e-9);
}

TEST(Attribution, InvalidComponentsAreLeftOutAndBadInputThrows) {
  ResidualVector r = observed({{"depth_compaction", 0.5}}, 20);
  r.valid[static_cast<std::size_t>(at("vp_cpr/band_03"))] = false;
  r.value[at("vp_cpr/band_03")] = 1e9;  // ignored
  const auto res = attributeResidual(r, catalog(), NoiseFloor::uniform(34, kSigma), kCfg.attribution);
  EXPECT_EQ(res.ranking.front().effect, "depth_compaction");
  EXPECT_EQ(res.dof, 33);
  EXPECT_THROW(attributeResidual(r, catalog(), NoiseFloor::uniform(33, kSigma), kCfg.attribution),
               std::invalid_argument);
}

TEST(Attribution, StudentTQuantileMatchesTables) {
  // t tables: t(0.975, 10) = 2.228, t(0.995, 5) = 4.032, t(0.999, 30) = 3.385.
  EXPECT_NEAR(studentTQuantile(1.959964, 10), 2.228, 0.005);
  EXPECT_NEAR(studentTQuantile(2.575829, 5), 4.032, 0.05);
  EXPECT_NEAR(studentTQuantile(3.090232, 30), 3.385, 0.005);
  EXPECT_DOUBLE_EQ(studentTQuantile(3.0, 0), 3.0);
}

TEST(Attribution, FewReplicatesRaiseTheScoreThreshold) {
  std::vector<ResidualVector> reps;
  for (unsigned s = 0; s < 4; ++s) reps.push_back(observed({}, 40 + s));
  const auto noise = NoiseFloor::fromReplicates(reps, kCfg.noise);
  const auto res = attributeResidual(observed({{"depth_compaction", 0.5}}, 11), catalog(), noise, kCfg.attribution);
  EXPECT_NEAR(res.ranking.front().threshold, std::pow(studentTQuantile(3.0, 3), 2), 1e-12);
  EXPECT_GT(res.ranking.front().threshold, 9.0);
}

TEST(Attribution, WilsonHilfertyMatchesKnownQuantile) {
  // Tables: the 0.999 quantile of χ²₃₀ is 59.703, and z(0.999) = 3.090.
  EXPECT_NEAR(chi2ZScore(59.703, 30), 3.090, 0.02);
  // Wilson–Hilferty median: k (1 − 2/(9k))³ maps to z = 0.
  EXPECT_NEAR(chi2ZScore(30.0 * std::pow(1.0 - 2.0 / 270.0, 3), 30), 0.0, 1e-12);
}

namespace {

/// A twin whose contact network is chaotic: every run, with or without an effect, is a new
/// draw of its bed noise (white, kSigma per component). The noise floor from `replicates`
/// such runs; the fingerprint of `effect` scaled by `gain` as the mean of `beds` paired
/// differences (on − off)/step, each on its own bed.
struct ChaoticTwin {
  std::mt19937 rng{2027};
  std::normal_distribution<double> n{0.0, kSigma};
  ResidualVector draw() {
    ResidualVector r = emptyResidual();
    for (Eigen::Index i = 0; i < r.value.size(); ++i) r.value[i] = n(rng);
    return r;
  }
  NoiseFloor floor(int replicates) {
    std::vector<ResidualVector> reps;
    for (int k = 0; k < replicates; ++k) reps.push_back(draw());
    return NoiseFloor::fromReplicates(reps, kCfg.noise);
  }
  Fingerprint fingerprint(const std::string& effect, double gain, int beds) {
    std::vector<Fingerprint> per_bed;
    for (int b = 0; b < beds; ++b) {
      ResidualVector on = draw();
      on.value += gain * makeFp(effect).s;  // step 1: the effect's change on top of a new draw
      Fingerprint f = Fingerprint::fromRuns(effect, "phi", 1.0, draw(), on);
      per_bed.push_back(f);
    }
    return Fingerprint::mean(per_bed);
  }
};

}  // namespace

TEST(Attribution, FingerprintWithinTheScatterOfItsOwnRunsIsNotDetectable) {
  // The old test ‖s̃·step‖² ≥ min_fingerprint_chi2 (1) passes any fingerprint of a chaotic
  // twin: two runs differ by two beds' noise, ‖s̃‖² ≈ m = 34 with no effect at all, and the
  // detectable amplitude computed from it is an artefact of that noise.
  ChaoticTwin twin;
  const NoiseFloor noise = twin.floor(200);
  EXPECT_NEAR(noise.twin_bed_share, 0.5, 1e-12);  // measurement_variance_ratio 1
  const Fingerprint pure_noise = twin.fingerprint("rate_damping", 0.0, 1);
  const Fingerprint real = twin.fingerprint("capillary_cohesion", 1.0, 1);
  const auto res = attributeResidual(observed({{"capillary_cohesion", 0.3}}, 19), {pure_noise, real}, noise, kCfg.attribution);
  const auto& n = byName(res, "rate_damping");
  EXPECT_GT(n.resolution_z, -3.0);
  EXPECT_LT(n.resolution_z, kCfg.attribution.significance_sigma);
  EXPECT_FALSE(n.detectable);
  EXPECT_FALSE(n.significant);
  EXPECT_TRUE(std::isinf(n.detectable_amplitude));
  ASSERT_EQ(res.not_detectable, std::vector<std::string>{"rate_damping"});
  EXPECT_NE(res.summary.find("Not detectable here, so not tested"), std::string::npos) << res.summary;
  EXPECT_NE(res.summary.find("rate_damping"), std::string::npos) << res.summary;
  // the real one stands out, and its detectable amplitude is that of the noiseless
  // fingerprint: its norm less what the runs' scatter adds (a few per cent off, not 2x)
  const auto& c = byName(res, "capillary_cohesion");
  EXPECT_TRUE(c.detectable);
  EXPECT_GT(c.resolution_z, 10.0);
  Fingerprint exact = makeFp("capillary_cohesion");
  const auto ref = attributeResidual(observed({{"capillary_cohesion", 0.3}}, 19), {exact},
                                     NoiseFloor{noise.covariance, noise.sigma, noise.replicates, 0.0}, kCfg.attribution);
  EXPECT_NEAR(c.detectable_amplitude, ref.ranking.front().detectable_amplitude, 0.1 * ref.ranking.front().detectable_amplitude);
}

TEST(Attribution, MoreFingerprintBedsResolveAWeakEffect) {
  // An effect whose change at the step is about a third of one bed pair's scatter: not
  // resolved on one bed, resolved as the mean over eight (the scatter falls as 1/beds).
  ChaoticTwin twin;
  const NoiseFloor noise = twin.floor(200);
  const auto one = attributeResidual(observed({}, 23), {twin.fingerprint("capillary_cohesion", 0.15, 1)}, noise, kCfg.attribution);
  const auto eight = attributeResidual(observed({}, 23), {twin.fingerprint("capillary_cohesion", 0.15, 8)}, noise, kCfg.attribution);
  EXPECT_FALSE(one.ranking.front().detectable) << "z " << one.ranking.front().resolution_z;
  EXPECT_TRUE(eight.ranking.front().detectable) << "z " << eight.ranking.front().resolution_z;
  EXPECT_EQ(twin.fingerprint("capillary_cohesion", 0.15, 8).beds, 8);
}

TEST(Fingerprint, MeanOverBedsRefusesMixedEffectsOrSteps) {
  Fingerprint a = makeFp("rate_damping"), b = makeFp("rate_damping");
  b.s *= 3.0;
  const Fingerprint m = Fingerprint::mean({a, b});
  EXPECT_EQ(m.beds, 2);
  EXPECT_TRUE(m.s.isApprox(2.0 * a.s));
  EXPECT_THROW(Fingerprint::mean({}), std::invalid_argument);
  b.step = 2.0;
  EXPECT_THROW(Fingerprint::mean({a, b}), std::invalid_argument);
  b = makeFp("capillary_cohesion");
  EXPECT_THROW(Fingerprint::mean({a, b}), std::invalid_argument);
}

TEST(NoiseFloor, MeanOfTwinBedsLeavesTheMeasuredBedsNoise) {
  // Σ = (1 + ratio)·S + floor²·I; against the mean of K twin beds: (ratio + 1/K)·S + floor²·I
  ChaoticTwin twin;
  const NoiseFloor one = twin.floor(50);
  const double floor2 = kCfg.noise.min_sigma * kCfg.noise.min_sigma;
  EXPECT_DOUBLE_EQ(one.floor_variance, floor2);
  const NoiseFloor four = one.forTwinMean(4);
  for (Eigen::Index i : {Eigen::Index(0), Eigen::Index(7)}) {
    const double S = (one.covariance(i, i) - floor2) / 2.0;  // ratio 1
    EXPECT_NEAR(four.covariance(i, i), 1.25 * S + floor2, 1e-15);
    EXPECT_NEAR(four.sigma[i], std::sqrt(1.25 * S + floor2), 1e-15);
    EXPECT_NEAR(four.covariance(i, 3), 0.625 * one.covariance(i, 3), 1e-15);
  }
  EXPECT_TRUE(one.forTwinMean(1).covariance.isApprox(one.covariance));
  const NoiseFloor exact = NoiseFloor::uniform(34, kSigma);  // no bed scatter: unchanged
  EXPECT_TRUE(exact.forTwinMean(4).covariance.isApprox(exact.covariance));
  EXPECT_THROW(one.forTwinMean(0), std::invalid_argument);
}
