// SPDX-License-Identifier: MIT
#include "soilbin_twin/core/truth_run.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "soilbin_twin/core/yaml_config.h"

namespace soilbin_twin::core {
namespace {

double interpolate(const std::vector<double>& xs, const std::vector<double>& ys, double x,
                   double below) {
  if (xs.empty()) return below;
  if (x <= xs.front()) return ys.front();
  if (x >= xs.back()) return ys.back();
  auto it = std::upper_bound(xs.begin(), xs.end(), x);
  const std::size_t i = static_cast<std::size_t>(it - xs.begin());
  const double f = (x - xs[i - 1]) / (xs[i] - xs[i - 1]);
  return ys[i - 1] + f * (ys[i] - ys[i - 1]);
}

}  // namespace

const std::vector<std::string>& TruthRun::passColumnNames() {
  static const std::vector<std::string> names = {
      "x_m",        "hp_cone_force_n", "sweep_force_n", "sensor_x_m", "sensor_y_m",
      "sensor_z_m", "sensor_qw",       "sensor_qx",     "sensor_qy",  "sensor_qz"};
  return names;
}

TruthRun TruthRun::load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open truth-run file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return fromYaml(buffer.str(), path);
}

TruthRun TruthRun::fromYaml(const std::string& text, const std::string& source_name) {
  ConfigNode root = ConfigNode::loadString(text, source_name);
  TruthRun run;
  root.choice("format", {"soilbin_truth_run"});
  const auto version = root.integer("version", Range::closed(1, 1000));
  if (version != kVersion)
    throw root.error("version", "= " + std::to_string(version) +
                                    " is not supported; this build reads version " +
                                    std::to_string(kVersion));
  run.description = root.text("description", "");
  run.source = root.text("source", "unknown");
  run.tool_depth_m = root.number("tool_depth_m", Range::closed(0.0, 2.0));
  if (root.has("metadata")) {
    ConfigNode meta = root.child("metadata");
    for (const auto& k : meta.keys()) run.metadata[k] = meta.number(k, Range::any());
  }
  ConfigNode pass = root.child("pass");
  YAML::Node ycols = pass.raw("columns");
  if (!ycols.IsSequence() || ycols.size() == 0)
    throw ConfigError(source_name + ": key 'pass.columns' must be a list of column names");
  std::vector<std::string> names;
  for (const auto& c : ycols) {
    const std::string n = c.as<std::string>();
    const auto& allowed = passColumnNames();
    if (std::find(allowed.begin(), allowed.end(), n) == allowed.end()) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw ConfigError(source_name + ": key 'pass.columns' names unknown column '" + n +
                        "'; allowed: " + list);
    }
    if (std::find(names.begin(), names.end(), n) != names.end())
      throw ConfigError(source_name + ": key 'pass.columns' names '" + n + "' twice");
    names.push_back(n);
  }
  if (names.front() != "x_m")
    throw ConfigError(source_name + ": key 'pass.columns' must start with x_m");
  YAML::Node yrows = pass.raw("rows");
  if (!yrows.IsSequence() || yrows.size() < 2)
    throw ConfigError(source_name + ": key 'pass.rows' must be a list of at least 2 rows");
  std::vector<std::vector<double>> cols(names.size());
  for (std::size_t r = 0; r < yrows.size(); ++r) {
    const YAML::Node row = yrows[r];
    if (!row.IsSequence() || row.size() != names.size())
      throw ConfigError(source_name + ": key 'pass.rows[" + std::to_string(r) + "]' must have " +
                        std::to_string(names.size()) + " numbers (one per column)");
    for (std::size_t c = 0; c < names.size(); ++c) {
      double v = 0.0;
      try {
        v = row[c].as<double>();
      } catch (const YAML::Exception&) {
        throw ConfigError(source_name + ": key 'pass.rows[" + std::to_string(r) + "]' column " +
                          names[c] + " = '" + (row[c].IsScalar() ? row[c].Scalar() : "?") +
                          "' is not a number");
      }
      if (!std::isfinite(v))
        throw ConfigError(source_name + ": key 'pass.rows[" + std::to_string(r) + "]' column " +
                          names[c] + " is not finite");
      cols[c].push_back(v);
    }
  }
  for (std::size_t c = 0; c < names.size(); ++c) run.setPassColumn(names[c], cols[c]);
  if (root.has("vertical_penetrometer")) {
    ConfigNode vp = root.child("vertical_penetrometer");
    const auto points = vp.children("points");
    for (std::size_t i = 0; i < points.size(); ++i) {
      VpPoint p;
      p.x_m = points[i].number("x_m", Range::closed(-100.0, 100.0));
      p.y_m = points[i].number("y_m", Range::closed(-100.0, 100.0));
      YAML::Node yp;
      yp["columns"] = points[i].raw("columns");
      yp["rows"] = points[i].raw("rows");
      const std::string key = "vertical_penetrometer.points[" + std::to_string(i) + "]";
      if (!yp["columns"].IsSequence() || yp["columns"].size() != 2 ||
          yp["columns"][0].as<std::string>() != "depth_m" ||
          yp["columns"][1].as<std::string>() != "force_n")
        throw ConfigError(source_name + ": key '" + key + ".columns' must be [depth_m, force_n]");
      if (!yp["rows"].IsSequence() || yp["rows"].size() < 2)
        throw ConfigError(source_name + ": key '" + key + ".rows' needs at least 2 rows");
      for (std::size_t r = 0; r < yp["rows"].size(); ++r) {
        const YAML::Node row = yp["rows"][r];
        if (!row.IsSequence() || row.size() != 2)
          throw ConfigError(source_name + ": key '" + key + ".rows[" + std::to_string(r) +
                            "]' must be [depth_m, force_n]");
        try {
          p.depth_m.push_back(row[0].as<double>());
          p.force_n.push_back(row[1].as<double>());
        } catch (const YAML::Exception&) {
          throw ConfigError(source_name + ": key '" + key + ".rows[" + std::to_string(r) +
                            "]' holds a value that is not a number");
        }
      }
      run.addVpPoint(std::move(p));
    }
  }
  root.finish();
  run.validate(source_name);
  return run;
}

void TruthRun::validate(const std::string& source_name) const {
  for (std::size_t i = 1; i < x_m_.size(); ++i)
    if (!(x_m_[i] > x_m_[i - 1]))
      throw ConfigError(source_name + ": key 'pass.rows[" + std::to_string(i) +
                        "]' x_m = " + std::to_string(x_m_[i]) +
                        " does not increase (rows must be sorted by strictly increasing x_m)");
  const bool any_sensor = hasColumn("sensor_x_m") || hasColumn("sensor_y_m") ||
                          hasColumn("sensor_z_m") || hasColumn("sensor_qw");
  if (any_sensor) {
    for (const char* c : {"sensor_x_m", "sensor_y_m", "sensor_z_m", "sensor_qw", "sensor_qx",
                          "sensor_qy", "sensor_qz"})
      if (!hasColumn(c))
        throw ConfigError(source_name + ": key 'pass.columns' has sensor columns but lacks " +
                          std::string(c) + " (all seven sensor_* columns go together)");
    const auto &qw = column("sensor_qw"), &qx = column("sensor_qx"), &qy = column("sensor_qy"),
               &qz = column("sensor_qz");
    for (std::size_t i = 0; i < qw.size(); ++i) {
      const double n = std::sqrt(qw[i] * qw[i] + qx[i] * qx[i] + qy[i] * qy[i] + qz[i] * qz[i]);
      if (std::fabs(n - 1.0) > 1e-3)
        throw ConfigError(source_name + ": key 'pass.rows[" + std::to_string(i) +
                          "]' sensor quaternion has norm " + std::to_string(n) +
                          " (must be 1 within 1e-3)");
    }
  }
  for (std::size_t k = 0; k < vp_points_.size(); ++k) {
    const auto& d = vp_points_[k].depth_m;
    for (std::size_t i = 0; i < d.size(); ++i)
      if (!std::isfinite(d[i]) || !std::isfinite(vp_points_[k].force_n[i]) ||
          (i > 0 && !(d[i] > d[i - 1])))
        throw ConfigError(source_name + ": key 'vertical_penetrometer.points[" +
                          std::to_string(k) + "].rows[" + std::to_string(i) +
                          "]' depth must be finite and strictly increasing");
  }
}

void TruthRun::setPassColumn(const std::string& name, std::vector<double> values) {
  const auto& allowed = passColumnNames();
  if (std::find(allowed.begin(), allowed.end(), name) == allowed.end())
    throw ConfigError("truth run: unknown pass column '" + name + "'");
  if (name == "x_m") {
    x_m_ = std::move(values);
    return;
  }
  columns_[name] = std::move(values);
}

void TruthRun::setSensorPoses(const std::vector<Eigen::Vector3d>& p, const std::vector<Eigen::Quaterniond>& q) {
  if (p.size() != q.size()) throw ConfigError("truth run: sensor positions and orientations differ in count");
  std::vector<double> c[7];
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double v[7] = {p[i].x(), p[i].y(), p[i].z(), q[i].w(), q[i].x(), q[i].y(), q[i].z()};
    for (int k = 0; k < 7; ++k) c[k].push_back(v[k]);
  }
  const char* names[7] = {"sensor_x_m", "sensor_y_m", "sensor_z_m", "sensor_qw", "sensor_qx", "sensor_qy", "sensor_qz"};
  for (int k = 0; k < 7; ++k) setPassColumn(names[k], std::move(c[k]));
}

const std::vector<double>& TruthRun::column(const std::string& name) const {
  if (name == "x_m") return x_m_;
  auto it = columns_.find(name);
  if (it == columns_.end()) throw ConfigError("truth run: no column '" + name + "'");
  return it->second;
}

double TruthRun::at(const std::string& name, double x_m) const {
  auto it = columns_.find(name);
  if (it == columns_.end()) return 0.0;
  return interpolate(x_m_, it->second, x_m, 0.0);
}

Eigen::Vector3d TruthRun::sensorPosition(double x_m) const {
  if (!hasSensor() || x_m_.empty()) return Eigen::Vector3d::Zero();
  const auto &cx = column("sensor_x_m"), &cy = column("sensor_y_m"), &cz = column("sensor_z_m");
  const auto p = [&](std::size_t i) { return Eigen::Vector3d(cx[i], cy[i], cz[i]); };
  const std::size_t n = x_m_.size();
  if (n == 1 || x_m <= x_m_.front()) return p(0);
  if (x_m >= x_m_.back()) return p(n - 1);
  // tangent dp/dx at row i: central difference, one-sided at the ends
  const auto tangent = [&](std::size_t i) {
    const std::size_t a = i > 0 ? i - 1 : 0, b = i + 1 < n ? i + 1 : n - 1;
    return Eigen::Vector3d((p(b) - p(a)) / (x_m_[b] - x_m_[a]));
  };
  const std::size_t i = static_cast<std::size_t>(std::upper_bound(x_m_.begin(), x_m_.end(), x_m) - x_m_.begin()) - 1;
  const double h = x_m_[i + 1] - x_m_[i], u = (x_m - x_m_[i]) / h;
  const double h00 = (1 + 2 * u) * (1 - u) * (1 - u), h10 = u * (1 - u) * (1 - u), h01 = u * u * (3 - 2 * u),
               h11 = u * u * (u - 1);
  return h00 * p(i) + h10 * h * tangent(i) + h01 * p(i + 1) + h11 * h * tangent(i + 1);
}

Eigen::Quaterniond TruthRun::sensorOrientation(double x_m) const {
  if (!hasSensor() || x_m_.empty()) return Eigen::Quaterniond::Identity();
  auto q_at = [&](std::size_t i) {
    return Eigen::Quaterniond(column("sensor_qw")[i], column("sensor_qx")[i],
                              column("sensor_qy")[i], column("sensor_qz")[i])
        .normalized();
  };
  if (x_m <= x_m_.front()) return q_at(0);
  if (x_m >= x_m_.back()) return q_at(x_m_.size() - 1);
  auto it = std::upper_bound(x_m_.begin(), x_m_.end(), x_m);
  const std::size_t i = static_cast<std::size_t>(it - x_m_.begin());
  const double f = (x_m - x_m_[i - 1]) / (x_m_[i] - x_m_[i - 1]);
  return q_at(i - 1).slerp(f, q_at(i));
}

double TruthRun::vpForce(std::size_t index, double depth_m) const {
  const auto& p = vp_points_.at(index);
  if (depth_m < p.depth_m.front()) return 0.0;
  return interpolate(p.depth_m, p.force_n, depth_m, 0.0);
}

std::string TruthRun::toYaml() const {
  YAML::Emitter out;
  out.SetDoublePrecision(9);
  out << YAML::BeginMap;
  out << YAML::Key << "format" << YAML::Value << "soilbin_truth_run";
  out << YAML::Key << "version" << YAML::Value << kVersion;
  out << YAML::Key << "description" << YAML::Value << description;
  out << YAML::Key << "source" << YAML::Value << source;
  out << YAML::Key << "tool_depth_m" << YAML::Value << tool_depth_m;
  if (!metadata.empty()) {
    out << YAML::Key << "metadata" << YAML::Value << YAML::BeginMap;
    for (const auto& kv : metadata) out << YAML::Key << kv.first << YAML::Value << kv.second;
    out << YAML::EndMap;
  }
  std::vector<std::string> names = {"x_m"};
  for (const auto& n : passColumnNames())
    if (columns_.count(n)) names.push_back(n);
  out << YAML::Key << "pass" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "columns" << YAML::Value << YAML::Flow << names;
  out << YAML::Key << "rows" << YAML::Value << YAML::BeginSeq;
  for (std::size_t i = 0; i < x_m_.size(); ++i) {
    out << YAML::Flow << YAML::BeginSeq;
    for (const auto& n : names) out << column(n)[i];
    out << YAML::EndSeq;
  }
  out << YAML::EndSeq << YAML::EndMap;
  if (!vp_points_.empty()) {
    out << YAML::Key << "vertical_penetrometer" << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "points" << YAML::Value << YAML::BeginSeq;
    for (const auto& p : vp_points_) {
      out << YAML::BeginMap << YAML::Key << "x_m" << YAML::Value << p.x_m << YAML::Key << "y_m"
          << YAML::Value << p.y_m << YAML::Key << "columns" << YAML::Value << YAML::Flow
          << std::vector<std::string>{"depth_m", "force_n"} << YAML::Key << "rows" << YAML::Value
          << YAML::BeginSeq;
      for (std::size_t i = 0; i < p.depth_m.size(); ++i)
        out << YAML::Flow << std::vector<double>{p.depth_m[i], p.force_n[i]};
      out << YAML::EndSeq << YAML::EndMap;
    }
    out << YAML::EndSeq << YAML::EndMap;
  }
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

void TruthRun::save(const std::string& path) const {
  std::ofstream f(path);
  if (!f) throw ConfigError(path + ": cannot write truth-run file");
  f << toYaml();
  if (!f) throw ConfigError(path + ": write failed");
}

}  // namespace soilbin_twin::core
