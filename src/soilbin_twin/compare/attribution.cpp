// SPDX-License-Identifier: MIT
#include "soilbin_twin/compare/attribution.h"

#include <Eigen/Cholesky>
#include <Eigen/QR>

#include <algorithm>
#include <limits>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>

namespace soilbin_twin::compare {

NoiseFloor NoiseFloor::fromReplicates(const std::vector<ResidualVector>& reps, const NoiseConfig& config) {
  if (static_cast<int>(reps.size()) < config.min_replicates)
    throw std::invalid_argument("noise floor: " + std::to_string(reps.size()) + " replicates given, " +
                                std::to_string(config.min_replicates) + " needed (compare.noise.min_replicates)");
  const std::size_t n = reps.front().size();
  for (const auto& r : reps)
    if (r.size() != n || r.names != reps.front().names)
      throw std::invalid_argument("noise floor: replicates have different residual layouts");
  const auto N = static_cast<Eigen::Index>(n);
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(N);
  std::vector<bool> all(n, true);
  for (const auto& r : reps) {
    mean += r.value;
    for (std::size_t i = 0; i < n; ++i) all[i] = all[i] && r.valid[i];
  }
  mean /= static_cast<double>(reps.size());
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(N, N);
  for (const auto& r : reps) {
    Eigen::VectorXd dev = r.value - mean;
    for (std::size_t i = 0; i < n; ++i)
      if (!all[i]) dev[static_cast<Eigen::Index>(i)] = 0.0;
    S += dev * dev.transpose();
  }
  S /= static_cast<double>(reps.size() - 1);
  // Shrink towards the diagonal: with fewer replicates than components S is rank
  // deficient and would leave the per-component (white) variance out of most directions.
  const double lambda = config.covariance_shrinkage;
  S = (1.0 - lambda) * S + lambda * Eigen::MatrixXd(S.diagonal().asDiagonal());
  NoiseFloor f;
  f.replicates = static_cast<int>(reps.size());
  f.covariance = (1.0 + config.measurement_variance_ratio) * S +
                 config.min_sigma * config.min_sigma * Eigen::MatrixXd::Identity(N, N);
  f.sigma = f.covariance.diagonal().cwiseSqrt();
  f.twin_bed_share = 1.0 / (1.0 + config.measurement_variance_ratio);
  f.floor_variance = config.min_sigma * config.min_sigma;
  return f;
}

NoiseFloor NoiseFloor::forTwinMean(int beds) const {
  if (beds < 1) throw std::invalid_argument("noise floor: a twin mean over " + std::to_string(beds) + " beds");
  NoiseFloor f = *this;
  if (beds == 1 || twin_bed_share == 0.0) return f;
  const auto N = covariance.rows();
  const double less = twin_bed_share * (1.0 - 1.0 / static_cast<double>(beds));
  f.covariance = covariance - less * (covariance - floor_variance * Eigen::MatrixXd::Identity(N, N));
  f.sigma = f.covariance.diagonal().cwiseSqrt();
  return f;
}

NoiseFloor NoiseFloor::uniform(std::size_t size, double sigma) {
  if (!(sigma > 0.0)) throw std::invalid_argument("noise floor: sigma must be > 0");
  NoiseFloor f;
  const auto N = static_cast<Eigen::Index>(size);
  f.sigma = Eigen::VectorXd::Constant(N, sigma);
  f.covariance = sigma * sigma * Eigen::MatrixXd::Identity(N, N);
  f.replicates = 0;
  return f;
}

Fingerprint Fingerprint::fromRuns(const std::string& effect, const std::string& parameter, double step,
                                  const ResidualVector& off, const ResidualVector& on) {
  if (!(std::abs(step) > 0.0) || !std::isfinite(step))
    throw std::invalid_argument("fingerprint " + effect + ": parameter step must be finite and non-zero");
  if (off.names != on.names) throw std::invalid_argument("fingerprint " + effect + ": residual layouts differ");
  Fingerprint f{effect, parameter, step, Eigen::VectorXd::Zero(static_cast<Eigen::Index>(off.size())), {}};
  f.valid.resize(off.size());
  for (std::size_t i = 0; i < off.size(); ++i) {
    const auto ii = static_cast<Eigen::Index>(i);
    f.valid[i] = off.valid[i] && on.valid[i];
    if (f.valid[i]) f.s[ii] = (on.value[ii] - off.value[ii]) / step;
  }
  return f;
}

Fingerprint Fingerprint::mean(const std::vector<Fingerprint>& per_bed) {
  if (per_bed.empty()) throw std::invalid_argument("fingerprint mean: no fingerprint given");
  Fingerprint m = per_bed.front();
  for (std::size_t k = 1; k < per_bed.size(); ++k) {
    const Fingerprint& f = per_bed[k];
    if (f.effect != m.effect || f.parameter != m.parameter || f.step != m.step || f.s.size() != m.s.size())
      throw std::invalid_argument("fingerprint mean: " + f.effect + "." + f.parameter + " differs from " + m.effect +
                                  "." + m.parameter + " in effect, step or layout");
    m.beds += f.beds;
    for (std::size_t i = 0; i < m.valid.size(); ++i) m.valid[i] = m.valid[i] && f.valid[i];
  }
  // the beds-weighted mean (each input may already average several beds)
  m.s.setZero();
  for (const auto& f : per_bed) m.s += f.s * static_cast<double>(f.beds);
  m.s /= static_cast<double>(m.beds);
  for (std::size_t i = 0; i < m.valid.size(); ++i)
    if (!m.valid[i]) m.s[static_cast<Eigen::Index>(i)] = 0.0;
  return m;
}

const char* verdictName(Verdict v) {
  switch (v) {
    case Verdict::kNoMissingEffect: return "no missing effect above the noise floor";
    case Verdict::kExplained: return "explained";
    case Verdict::kPartlyExplained: return "partly explained";
    case Verdict::kUnexplained: return "unexplained";
  }
  return "?";
}

double studentTQuantile(double z, int dof) {
  if (dof <= 0) return z;
  const double n = dof, z2 = z * z, z3 = z2 * z, z5 = z3 * z2, z7 = z5 * z2;
  return z + (z3 + z) / (4.0 * n) + (5.0 * z5 + 16.0 * z3 + 3.0 * z) / (96.0 * n * n) +
         (3.0 * z7 + 19.0 * z5 + 17.0 * z3 - 15.0 * z) / (384.0 * n * n * n);
}

double chi2ZScore(double chi2, int dof) {
  if (dof <= 0) throw std::invalid_argument("chi2ZScore: dof must be > 0");
  const double k = dof, c = 2.0 / (9.0 * k);
  return (std::cbrt(std::max(chi2, 0.0) / k) - (1.0 - c)) / std::sqrt(c);
}

Eigen::VectorXd nnls(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, int max_iterations) {
  const Eigen::Index n = A.cols();
  if (A.rows() != b.size()) throw std::invalid_argument("nnls: A and b disagree in rows");
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  std::vector<bool> passive(static_cast<std::size_t>(n), false);
  const double tol = 1e-12 * std::max(1.0, A.norm() * b.norm());
  auto solvePassive = [&](Eigen::VectorXd& z) {
    std::vector<Eigen::Index> idx;
    for (Eigen::Index j = 0; j < n; ++j)
      if (passive[static_cast<std::size_t>(j)]) idx.push_back(j);
    z = Eigen::VectorXd::Zero(n);
    if (idx.empty()) return;
    Eigen::MatrixXd Ap(A.rows(), static_cast<Eigen::Index>(idx.size()));
    for (std::size_t k = 0; k < idx.size(); ++k) Ap.col(static_cast<Eigen::Index>(k)) = A.col(idx[k]);
    const Eigen::VectorXd zp = Ap.colPivHouseholderQr().solve(b);
    for (std::size_t k = 0; k < idx.size(); ++k) z[idx[k]] = zp[static_cast<Eigen::Index>(k)];
  };
  for (int it = 0; it < max_iterations; ++it) {
    const Eigen::VectorXd w = A.transpose() * (b - A * x);
    Eigen::Index jmax = -1;
    double wmax = tol;
    for (Eigen::Index j = 0; j < n; ++j)
      if (!passive[static_cast<std::size_t>(j)] && w[j] > wmax) {
        wmax = w[j];
        jmax = j;
      }
    if (jmax < 0) break;
    passive[static_cast<std::size_t>(jmax)] = true;
    Eigen::VectorXd z;
    for (int inner = 0; inner < max_iterations; ++inner) {
      solvePassive(z);
      bool feasible = true;
      double alpha = 1.0;
      for (Eigen::Index j = 0; j < n; ++j)
        if (passive[static_cast<std::size_t>(j)] && z[j] <= 0.0) {
          feasible = false;
          const double d = x[j] - z[j];
          if (d > 0.0) alpha = std::min(alpha, x[j] / d);
        }
      if (feasible) break;
      x += alpha * (z - x);
      for (Eigen::Index j = 0; j < n; ++j)
        if (passive[static_cast<std::size_t>(j)] && x[j] <= 1e-14) {
          passive[static_cast<std::size_t>(j)] = false;
          x[j] = 0.0;
        }
    }
    x = z;
    for (Eigen::Index j = 0; j < n; ++j) x[j] = std::max(0.0, x[j]);
  }
  return x;
}

AttributionResult attributeResidual(const ResidualVector& baseline, const std::vector<Fingerprint>& fps,
                                    const NoiseFloor& noise, const AttributionConfig& cfg,
                                    const Eigen::MatrixXd& J) {
  const std::size_t n = baseline.size();
  if (static_cast<std::size_t>(noise.sigma.size()) != n || static_cast<std::size_t>(noise.covariance.rows()) != n ||
      static_cast<std::size_t>(noise.covariance.cols()) != n)
    throw std::invalid_argument("attribution: noise floor has " + std::to_string(noise.sigma.size()) +
                                " components, residual has " + std::to_string(n));
  for (const auto& f : fps)
    if (static_cast<std::size_t>(f.s.size()) != n || f.valid.size() != n)
      throw std::invalid_argument("attribution: fingerprint " + f.effect + " has a different layout");
  if (J.size() > 0 && static_cast<std::size_t>(J.rows()) != n)
    throw std::invalid_argument("attribution: base Jacobian rows differ from the residual size");
  for (Eigen::Index i = 0; i < noise.sigma.size(); ++i)
    if (!(noise.sigma[i] > 0.0)) throw std::invalid_argument("attribution: noise sigma must be > 0");

  // Components used: valid in the residual and in every fingerprint.
  std::vector<Eigen::Index> use;
  for (std::size_t i = 0; i < n; ++i) {
    bool ok = baseline.valid[i];
    for (const auto& f : fps) ok = ok && f.valid[i];
    if (ok) use.push_back(static_cast<Eigen::Index>(i));
  }
  const auto m = static_cast<Eigen::Index>(use.size());
  const auto K = static_cast<Eigen::Index>(fps.size());
  AttributionResult res;
  if (m == 0) throw std::invalid_argument("attribution: no residual component is valid in all inputs");
  Eigen::VectorXd r(m), sig(m);
  Eigen::MatrixXd S(m, K), C(m, m);
  for (Eigen::Index a = 0; a < m; ++a) {
    const Eigen::Index i = use[static_cast<std::size_t>(a)];
    sig[a] = noise.sigma[i];
    r[a] = -baseline.value[i];  // r = measured − baseline
    for (Eigen::Index k = 0; k < K; ++k) S(a, k) = fps[static_cast<std::size_t>(k)].s[i];
    for (Eigen::Index b = 0; b < m; ++b) C(a, b) = noise.covariance(i, use[static_cast<std::size_t>(b)]);
  }
  const Eigen::LLT<Eigen::MatrixXd> llt(C);
  if (llt.info() != Eigen::Success)
    throw std::invalid_argument("attribution: noise covariance is not positive definite");
  const auto L = llt.matrixL();
  Eigen::VectorXd rt = L.solve(r);
  Eigen::MatrixXd St = L.solve(S);
  int projected = 0;
  if (J.size() > 0) {
    Eigen::MatrixXd Jr(m, J.cols());
    for (Eigen::Index a = 0; a < m; ++a) Jr.row(a) = J.row(use[static_cast<std::size_t>(a)]);
    const Eigen::MatrixXd Jt = L.solve(Jr);
    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(Jt);
    projected = static_cast<int>(qr.rank());
    const Eigen::MatrixXd Q = qr.householderQ() * Eigen::MatrixXd::Identity(m, projected);
    rt -= Q * (Q.transpose() * rt);
    St -= Q * (Q.transpose() * St);
  }
  res.dof = std::max(1, static_cast<int>(m) - projected);
  res.residual_chi2 = rt.squaredNorm();
  const double thr = cfg.significance_sigma;
  const double t = studentTQuantile(thr, noise.replicates > 1 ? noise.replicates - 1 : 0);
  const double score_threshold = t * t;
  res.residual_above_noise = chi2ZScore(res.residual_chi2, res.dof) > thr;

  // Joint NNLS over the detectable candidates.
  std::vector<bool> detectable(static_cast<std::size_t>(K));
  Eigen::MatrixXd Sd = St;
  // What the scatter of a fingerprint's own runs adds to ‖s̃_k·step‖² per component, in
  // expectation: its on and off runs are two draws of one twin bed's noise (S = share·Σ), a
  // mean over beds divides that by their number.
  auto runScatter = [&](const Fingerprint& f) { return 2.0 * noise.twin_bed_share / static_cast<double>(f.beds); };
  std::vector<double> resolution_z(static_cast<std::size_t>(K), std::numeric_limits<double>::infinity());
  // +1, or −1 for a base candidate (two-sided) whose decrease moves the twin towards the measurement
  std::vector<int> direction(static_cast<std::size_t>(K), 1);
  for (Eigen::Index k = 0; k < K; ++k) {
    // Detectable: the change the probed step makes (s̃·step, not s̃ per parameter unit, which
    // depends on the unit) stands out of the noise, and out of the scatter of its own runs.
    const auto& f = fps[static_cast<std::size_t>(k)];
    const double change = St.col(k).squaredNorm() * f.step * f.step;
    const double scatter = runScatter(f);
    // over the directions left after the projection (res.dof), where s̃ and its scatter live
    if (scatter > 0.0) resolution_z[static_cast<std::size_t>(k)] = chi2ZScore(change / scatter, res.dof);
    detectable[static_cast<std::size_t>(k)] =
        change >= std::max(cfg.min_fingerprint_chi2, 1e-300) && resolution_z[static_cast<std::size_t>(k)] > thr;
    if (!detectable[static_cast<std::size_t>(k)]) Sd.col(k).setZero();
    // a base candidate is two-sided: its column enters the non-negative fit in the direction
    // that moves the twin towards the measurement, and its amplitude comes back signed
    if (isBaseCandidate(f.effect) && St.col(k).dot(rt) < 0.0) direction[static_cast<std::size_t>(k)] = -1;
    Sd.col(k) *= direction[static_cast<std::size_t>(k)];
  }
  const Eigen::VectorXd a = K > 0 ? nnls(Sd, rt) : Eigen::VectorXd();
  const Eigen::VectorXd rem = K > 0 ? Eigen::VectorXd(rt - Sd * a) : rt;
  res.remainder_chi2 = rem.squaredNorm();
  res.explained_fraction = res.residual_chi2 > 0.0 ? 1.0 - res.remainder_chi2 / res.residual_chi2 : 0.0;
  const bool remainder_above = chi2ZScore(res.remainder_chi2, res.dof) > thr;
  // Remainder back in residual units (L·rem) and per component in noise sigmas.
  const Eigen::VectorXd rem_units = L * rem;
  const Eigen::VectorXd rem_sigma = rem_units.cwiseQuotient(sig);
  res.remainder = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
  for (Eigen::Index a2 = 0; a2 < m; ++a2) res.remainder[use[static_cast<std::size_t>(a2)]] = rem_units[a2];

  for (Eigen::Index k = 0; k < K; ++k) {
    const auto& f = fps[static_cast<std::size_t>(k)];
    CandidateScore c;
    c.effect = f.effect;
    c.parameter = f.parameter;
    const double ss = St.col(k).squaredNorm(), sr = St.col(k).dot(rt);
    c.detectable = detectable[static_cast<std::size_t>(k)];
    c.resolution_z = resolution_z[static_cast<std::size_t>(k)];
    const double ss_signal = ss - static_cast<double>(res.dof) * runScatter(f) / (f.step * f.step);
    c.detectable_amplitude = c.detectable && ss_signal > 0.0 ? t / std::sqrt(ss_signal) : std::numeric_limits<double>::infinity();
    if (ss > 0.0) {
      c.score = sr * sr / ss;
      c.fraction_alone = res.residual_chi2 > 0.0 ? c.score / res.residual_chi2 : 0.0;
    }
    c.confidence = std::erf(std::sqrt(c.score / 2.0));
    c.direction = direction[static_cast<std::size_t>(k)];
    c.helps = c.direction * sr > 0.0;
    c.threshold = score_threshold;
    c.significant = c.detectable && c.helps && c.score > score_threshold;
    c.amplitude = c.direction * a[k];
    c.fraction_joint = res.residual_chi2 > 0.0 ? a[k] * c.direction * sr / res.residual_chi2 : 0.0;
    for (Eigen::Index j = 0; j < K; ++j) {
      if (j == k) continue;
      const double nj = St.col(j).norm(), nk = St.col(k).norm();
      if (nj > 0.0 && nk > 0.0 && std::abs(St.col(j).dot(St.col(k))) / (nj * nk) > cfg.degenerate_cosine) {
        c.ambiguous_with.push_back(fps[static_cast<std::size_t>(j)].effect);
        if (j > k) res.ambiguous_pairs.emplace_back(f.effect, fps[static_cast<std::size_t>(j)].effect);
      }
    }
    res.ranking.push_back(std::move(c));
  }
  std::stable_sort(res.ranking.begin(), res.ranking.end(), [](const CandidateScore& x, const CandidateScore& y) {
    const double kx = x.helps ? x.score : -x.score, ky = y.helps ? y.score : -y.score;
    return kx > ky;
  });

  // Shape of the remainder per group (in each component's own noise sigma).
  std::map<std::string, UnexplainedShape> groups;
  double total = 0.0;
  for (Eigen::Index a2 = 0; a2 < m; ++a2) {
    const auto i = static_cast<std::size_t>(use[static_cast<std::size_t>(a2)]);
    auto& g = groups[baseline.groups[i]];
    g.group = baseline.groups[i];
    g.chi2 += rem_sigma[a2] * rem_sigma[a2];
    total += rem_sigma[a2] * rem_sigma[a2];
    if (std::abs(rem_sigma[a2]) >= std::abs(g.worst_sigma)) {
      g.worst_sigma = rem_sigma[a2];
      g.worst_component = baseline.names[i];
    }
  }
  for (auto& [name, g] : groups) {
    g.share = total > 0.0 ? g.chi2 / total : 0.0;
    res.unexplained.push_back(g);
  }
  std::sort(res.unexplained.begin(), res.unexplained.end(),
            [](const auto& x, const auto& y) { return x.chi2 > y.chi2; });

  const bool any_sig = std::any_of(res.ranking.begin(), res.ranking.end(), [](const auto& c) { return c.significant; });
  if (!res.residual_above_noise && !any_sig) res.verdict = Verdict::kNoMissingEffect;
  else if (!any_sig) res.verdict = Verdict::kUnexplained;
  else res.verdict = remainder_above ? Verdict::kPartlyExplained : Verdict::kExplained;

  std::ostringstream os;
  os.precision(3);
  os << verdictName(res.verdict) << ": residual chi2 " << res.residual_chi2 << " over " << res.dof
     << " components (z " << chi2ZScore(res.residual_chi2, res.dof) << ")";
  if (!res.ranking.empty() && res.verdict != Verdict::kNoMissingEffect) {
    const auto& top = res.ranking.front();
    os << "; top candidate " << candidateName(top.effect, top.parameter) << " (score " << top.score << ", explains "
       << 100.0 * top.fraction_alone << " % alone, confidence " << top.confidence << ")";
    if (!top.ambiguous_with.empty()) {
      os << ", ambiguous with";
      for (const auto& e : top.ambiguous_with) os << " " << e;
    }
  }
  if (res.verdict == Verdict::kPartlyExplained || res.verdict == Verdict::kUnexplained) {
    os << "; unexplained chi2 " << res.remainder_chi2;
    if (!res.unexplained.empty())
      os << ", mostly in " << res.unexplained.front().group << " (" << 100.0 * res.unexplained.front().share
         << " %, worst " << res.unexplained.front().worst_component << ")";
  }
  for (const auto& c : res.ranking)
    if (!c.detectable) res.not_detectable.push_back(candidateName(c.effect, c.parameter));
  if (!res.not_detectable.empty()) os << ". " << notDetectableText(res);
  res.summary = os.str();
  return res;
}

std::string notDetectableText(const AttributionResult& result) {
  if (result.not_detectable.empty()) return "";
  std::ostringstream os;
  os << "Not detectable here, so not tested (a fingerprint within the scatter of its own runs or below "
        "min_fingerprint_chi2; more fingerprint_beds, a larger bed or a larger step may resolve it):";
  for (const auto& e : result.not_detectable) os << " " << e;
  return os.str();
}

std::vector<Metric> attributionMetrics(const AttributionResult& result) {
  std::vector<Metric> out;
  for (std::size_t i = 0; i < result.ranking.size(); ++i) {
    const auto& c = result.ranking[i];
    std::string window = "rank_" + std::to_string(i + 1);
    if (!c.ambiguous_with.empty()) window += "_ambiguous";
    out.push_back({"attribution/" + (isBaseCandidate(c.effect) ? c.effect + "/" + c.parameter : c.effect), c.score, c.amplitude, 100.0 * c.fraction_alone, "1", window});
  }
  for (const auto& u : result.unexplained)
    out.push_back({"unexplained/" + u.group, u.chi2, u.worst_sigma, 100.0 * u.share, "1", u.worst_component});
  return out;
}

}  // namespace soilbin_twin::compare
