// SPDX-License-Identifier: MIT
#include "soilbin_twin/compare/calibrator.h"

#include <nlopt.hpp>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "soilbin_twin/core/yaml_config.h"

namespace soilbin_twin::compare {

namespace {

nlopt::algorithm algorithmFromName(const std::string& name) {
  if (name == "LN_BOBYQA") return nlopt::LN_BOBYQA;
  if (name == "LN_NELDERMEAD") return nlopt::LN_NELDERMEAD;
  if (name == "LN_SBPLX") return nlopt::LN_SBPLX;
  if (name == "LN_COBYLA") return nlopt::LN_COBYLA;
  throw std::invalid_argument("calibrator: unknown algorithm '" + name +
                              "' (allowed: LN_BOBYQA, LN_NELDERMEAD, LN_SBPLX, LN_COBYLA)");
}

std::string resultName(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS: return "success";
    case nlopt::STOPVAL_REACHED: return "stopval reached";
    case nlopt::FTOL_REACHED: return "ftol reached";
    case nlopt::XTOL_REACHED: return "xtol reached";
    case nlopt::MAXEVAL_REACHED: return "max evaluations reached";
    case nlopt::MAXTIME_REACHED: return "max time reached";
    default: return "nlopt result " + std::to_string(static_cast<int>(r));
  }
}

bool sameX(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::abs(a[i] - b[i]) > 1e-12 * std::max({1.0, std::abs(a[i]), std::abs(b[i])})) return false;
  return true;
}

}  // namespace

std::vector<std::string> CalibratorConfig::validate() const {
  std::vector<std::string> p;
  try {
    algorithmFromName(algorithm);
  } catch (const std::exception& e) {
    p.push_back(e.what());
  }
  if (max_evaluations < 1) p.push_back("calibrator.max_evaluations must be >= 1");
  if (!(xtol_rel >= 0.0)) p.push_back("calibrator.xtol_rel must be >= 0");
  if (!(ftol_abs >= 0.0)) p.push_back("calibrator.ftol_abs must be >= 0");
  if (!(initial_step_fraction > 0.0 && initial_step_fraction <= 1.0))
    p.push_back("calibrator.initial_step_fraction must be in (0, 1]");
  if (!(failure_penalty_factor > 1.0)) p.push_back("calibrator.failure_penalty_factor must be > 1");
  if (!std::isfinite(failure_penalty)) p.push_back("calibrator.failure_penalty must be finite");
  return p;
}

Calibrator::Calibrator(std::vector<CalibrationParameter> parameters, CalibratorConfig config)
    : params_(std::move(parameters)), config_(std::move(config)) {
  const auto problems = config_.validate();
  if (!problems.empty()) {
    std::string msg = "calibrator: invalid configuration:";
    for (const auto& s : problems) msg += "\n  " + s;
    throw std::invalid_argument(msg);
  }
  if (params_.empty()) throw std::invalid_argument("calibrator: no parameters to calibrate");
  for (const auto& p : params_) {
    if (!(p.lower < p.upper) || !std::isfinite(p.lower) || !std::isfinite(p.upper))
      throw std::invalid_argument("calibrator: parameter '" + p.name + "' needs finite lower < upper");
    if (!(p.initial >= p.lower && p.initial <= p.upper))
      throw std::invalid_argument("calibrator: initial value of '" + p.name + "' lies outside its bounds");
  }
}

std::vector<CalibrationEvaluation> Calibrator::loadLog(const std::string& path) const {
  std::vector<CalibrationEvaluation> out;
  auto root = core::ConfigNode::loadFile(path);
  if (root.text("format") != "soilbin_calibration_log")
    throw root.error("format", "must be soilbin_calibration_log");
  root.integer("version", core::Range::closed(1, 1));
  const YAML::Node names = root.raw("parameters");
  bool same = names.IsSequence() && names.size() == params_.size();
  for (std::size_t i = 0; same && i < params_.size(); ++i) same = names[i].as<std::string>() == params_[i].name;
  if (!same) throw root.error("parameters", "do not match the calibrated parameters of this run");
  for (const auto& e : root.children("evaluations")) {
    CalibrationEvaluation ev;
    ev.x = e.numbers("x", static_cast<int>(params_.size()), core::Range::any());
    if (e.has("failed")) ev.failure = e.text("failed");
    else ev.value = e.number("value", core::Range::any());
    ev.replayed = true;
    out.push_back(std::move(ev));
  }
  root.finish();
  return out;
}

void Calibrator::saveLog(const std::vector<CalibrationEvaluation>& evals) const {
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  e << YAML::BeginMap << YAML::Key << "format" << YAML::Value << "soilbin_calibration_log";
  e << YAML::Key << "version" << YAML::Value << 1;
  e << YAML::Key << "parameters" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (const auto& p : params_) e << p.name;
  e << YAML::EndSeq << YAML::Key << "evaluations" << YAML::Value << YAML::BeginSeq;
  for (const auto& ev : evals) {
    e << YAML::Flow << YAML::BeginMap << YAML::Key << "x" << YAML::Value << YAML::Flow << ev.x;
    if (ev.value) e << YAML::Key << "value" << YAML::Value << *ev.value;
    else e << YAML::Key << "failed" << YAML::Value << YAML::DoubleQuoted << ev.failure;
    e << YAML::EndMap;
  }
  e << YAML::EndSeq << YAML::EndMap;
  const std::string tmp = log_path_ + ".tmp";
  {
    std::ofstream out(tmp);
    out << e.c_str() << "\n";
    if (!out) throw std::runtime_error("calibrator: cannot write log " + tmp);
  }
  if (std::rename(tmp.c_str(), log_path_.c_str()) != 0)
    throw std::runtime_error("calibrator: cannot rename " + tmp + " to " + log_path_);
}

namespace {

struct RunState {
  const std::vector<CalibrationParameter>* params;
  const CalibratorConfig* config;
  const Calibrator::Objective* objective;
  std::vector<CalibrationEvaluation> log;  // previous run, for replay
  std::vector<CalibrationEvaluation> all;  // this run, in order (replayed + new)
  std::function<void(const std::vector<CalibrationEvaluation>&)> save;
  CalibrationResult* result;
  double worst_finite = -std::numeric_limits<double>::infinity();
};

double objectiveThunk(const std::vector<double>& u, std::vector<double>& grad, void* data) {
  auto& st = *static_cast<RunState*>(data);
  std::vector<double> x(u.size());
  for (std::size_t i = 0; i < u.size(); ++i) {
    const auto& p = (*st.params)[i];
    x[i] = std::clamp(p.lower + u[i] * (p.upper - p.lower), p.lower, p.upper);
  }
  CalibrationEvaluation ev;
  ev.x = x;
  const auto hit = std::find_if(st.log.begin(), st.log.end(), [&](const auto& e) { return sameX(e.x, x); });
  if (hit != st.log.end()) {
    ev = *hit;
    ev.replayed = true;
    ++st.result->replayed;
  } else {
    ++st.result->objective_calls;
    try {
      ev.value = (*st.objective)(x);
      if (ev.value && !std::isfinite(*ev.value)) {
        ev.value.reset();
        ev.failure = "non-finite objective";
      } else if (!ev.value) {
        ev.failure = "evaluation failed";
      }
    } catch (const std::exception& e) {
      ev.value.reset();
      ev.failure = std::string("exception: ") + e.what();
    }
  }
  double f;
  if (ev.value) {
    f = *ev.value;
    st.worst_finite = std::max(st.worst_finite, f);
    if (!st.result->found || f < st.result->best_value) {
      st.result->found = true;
      st.result->best_value = f;
      st.result->best_x = x;
    }
  } else {
    ++st.result->failed;
    f = std::isfinite(st.worst_finite)
            ? st.worst_finite + (st.config->failure_penalty_factor - 1.0) * std::max(std::abs(st.worst_finite), 1e-12)
            : st.config->failure_penalty;
  }
  st.all.push_back(ev);
  if (!ev.replayed && st.save) st.save(st.all);
  return f;
}

}  // namespace

CalibrationResult Calibrator::run(const Objective& objective) {
  if (!objective) throw std::invalid_argument("calibrator: no objective");
  CalibrationResult result;
  RunState st;
  st.params = &params_;
  st.config = &config_;
  st.objective = &objective;
  st.result = &result;
  if (!log_path_.empty() && std::ifstream(log_path_).good()) st.log = loadLog(log_path_);
  if (!log_path_.empty())
    st.save = [this, &st](const std::vector<CalibrationEvaluation>&) {
      // The log keeps every evaluation ever made: this run's, then earlier ones not revisited.
      std::vector<CalibrationEvaluation> merged = st.all;
      for (const auto& old : st.log)
        if (std::none_of(merged.begin(), merged.end(), [&](const auto& e) { return sameX(e.x, old.x); }))
          merged.push_back(old);
      saveLog(merged);
    };

  const std::size_t n = params_.size();
  nlopt::srand(config_.seed);
  nlopt::opt opt(algorithmFromName(config_.algorithm), static_cast<unsigned>(n));
  opt.set_lower_bounds(std::vector<double>(n, 0.0));
  opt.set_upper_bounds(std::vector<double>(n, 1.0));
  opt.set_min_objective(objectiveThunk, &st);
  opt.set_maxeval(config_.max_evaluations);
  opt.set_xtol_rel(config_.xtol_rel);
  if (config_.ftol_abs > 0.0) opt.set_ftol_abs(config_.ftol_abs);
  opt.set_initial_step(std::vector<double>(n, config_.initial_step_fraction));
  std::vector<double> u(n);
  for (std::size_t i = 0; i < n; ++i)
    u[i] = (params_[i].initial - params_[i].lower) / (params_[i].upper - params_[i].lower);
  double fval = 0.0;
  try {
    result.stop_reason = resultName(opt.optimize(u, fval));
  } catch (const nlopt::roundoff_limited&) {
    result.stop_reason = "roundoff limited (best point kept)";
  } catch (const std::exception& e) {
    result.stop_reason = std::string("optimiser stopped: ") + e.what();
  }
  result.history = st.all;
  return result;
}

}  // namespace soilbin_twin::compare
