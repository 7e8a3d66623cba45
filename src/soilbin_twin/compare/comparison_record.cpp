// SPDX-License-Identifier: MIT
#include "soilbin_twin/compare/comparison_record.h"

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <stdexcept>

namespace soilbin_twin::compare {

namespace {

void emitMetric(YAML::Emitter& e, const Metric& m) {
  e << YAML::Flow << YAML::BeginMap << YAML::Key << "name" << YAML::Value << m.name << YAML::Key << "measured"
    << YAML::Value << m.measured << YAML::Key << "simulated" << YAML::Value << m.simulated << YAML::Key << "error"
    << YAML::Value << m.error << YAML::Key << "unit" << YAML::Value << YAML::DoubleQuoted << m.unit << YAML::Key
    << "window" << YAML::Value << YAML::DoubleQuoted << m.window << YAML::EndMap;
}

void emitVector(YAML::Emitter& e, const Eigen::VectorXd& v) {
  e << YAML::Flow << YAML::BeginSeq;
  for (Eigen::Index i = 0; i < v.size(); ++i) e << v[i];
  e << YAML::EndSeq;
}

}  // namespace

std::string ComparisonRecord::toYaml() const {
  YAML::Emitter e;
  e.SetDoublePrecision(12);
  e << YAML::BeginMap << YAML::Key << "format" << YAML::Value << "soilbin_comparison";
  e << YAML::Key << "version" << YAML::Value << 1;
  e << YAML::Key << "model_version" << YAML::Value << YAML::DoubleQuoted << model_version;
  e << YAML::Key << "metrics" << YAML::Value << YAML::BeginSeq;
  for (const auto& m : paper.metrics) emitMetric(e, m);
  for (const auto& m : resolved.metrics) emitMetric(e, m);
  e << YAML::EndSeq;
  const auto& r = resolved.residual;
  e << YAML::Key << "residual" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "names" << YAML::Value << YAML::Flow << r.names;
  e << YAML::Key << "groups" << YAML::Value << YAML::Flow << r.groups;
  e << YAML::Key << "value" << YAML::Value;
  emitVector(e, r.value);
  e << YAML::Key << "valid" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (bool b : r.valid) e << b;
  e << YAML::EndSeq << YAML::EndMap;
  const auto& p = resolved.phases;
  e << YAML::Key << "phases_m" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "start" << YAML::Value
    << p.start_m << YAML::Key << "approach_end" << YAML::Value << p.approach_end_m << YAML::Key << "push_end"
    << YAML::Value << p.push_end_m << YAML::Key << "side_end" << YAML::Value << p.side_end_m << YAML::Key << "end"
    << YAML::Value << p.end_m << YAML::EndMap;
  if (attribution) {
    const auto& a = *attribution;
    e << YAML::Key << "attribution" << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "verdict" << YAML::Value << verdictName(a.verdict);
    e << YAML::Key << "summary" << YAML::Value << YAML::DoubleQuoted << a.summary;
    e << YAML::Key << "residual_chi2" << YAML::Value << a.residual_chi2;
    e << YAML::Key << "remainder_chi2" << YAML::Value << a.remainder_chi2;
    e << YAML::Key << "dof" << YAML::Value << a.dof;
    e << YAML::Key << "ranking" << YAML::Value << YAML::BeginSeq;
    for (const auto& c : a.ranking) {
      e << YAML::Flow << YAML::BeginMap << YAML::Key << "effect" << YAML::Value << c.effect << YAML::Key
        << "parameter" << YAML::Value << c.parameter << YAML::Key << "score" << YAML::Value << c.score
        << YAML::Key << "threshold" << YAML::Value << c.threshold << YAML::Key << "confidence" << YAML::Value << c.confidence << YAML::Key << "fraction_alone"
        << YAML::Value << c.fraction_alone << YAML::Key << "fraction_joint" << YAML::Value << c.fraction_joint
        << YAML::Key << "amplitude" << YAML::Value << c.amplitude << YAML::Key << "significant" << YAML::Value
        << c.significant << YAML::Key << "detectable" << YAML::Value << c.detectable << YAML::Key
        << "detectable_amplitude" << YAML::Value << c.detectable_amplitude << YAML::Key << "resolution_z" << YAML::Value
        << c.resolution_z << YAML::Key << "ambiguous_with" << YAML::Value << YAML::Flow << c.ambiguous_with << YAML::EndMap;
    }
    e << YAML::EndSeq << YAML::Key << "unexplained" << YAML::Value << YAML::BeginSeq;
    for (const auto& u : a.unexplained)
      e << YAML::Flow << YAML::BeginMap << YAML::Key << "group" << YAML::Value << u.group << YAML::Key << "chi2"
        << YAML::Value << u.chi2 << YAML::Key << "share" << YAML::Value << u.share << YAML::Key
        << "worst_component" << YAML::Value << u.worst_component << YAML::Key << "worst_sigma" << YAML::Value
        << u.worst_sigma << YAML::EndMap;
    e << YAML::EndSeq << YAML::Key << "remainder" << YAML::Value;
    emitVector(e, a.remainder);
    e << YAML::EndMap;
  }
  e << YAML::EndMap;
  if (!e.good()) throw std::runtime_error(std::string("comparison record: YAML emitter error: ") + e.GetLastError());
  return std::string(e.c_str()) + "\n";
}

void ComparisonRecord::save(const std::string& path) const {
  std::ofstream out(path);
  out << toYaml();
  if (!out) throw std::runtime_error("comparison record: cannot write " + path);
}

}  // namespace soilbin_twin::compare
