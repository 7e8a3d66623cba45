// SPDX-License-Identifier: MIT
#include "soilbin_twin/compare/pass_signals.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <cmath>
#include <map>
#include <stdexcept>

#include "soilbin_twin/compare/curve_math.h"

namespace soilbin_twin::compare {

namespace {

void requireSameSize(std::size_t a, std::size_t b, const std::string& what) {
  if (a != b)
    throw std::invalid_argument(what + ": lengths differ (" + std::to_string(a) + " vs " +
                                std::to_string(b) + ")");
}

void requireFinite(const std::vector<double>& v, const std::string& what) {
  for (double d : v)
    if (!std::isfinite(d)) throw std::invalid_argument(what + ": non-finite value");
}

}  // namespace

void PassSignals::check(const std::string& what) const {
  requireSameSize(hp_x_m.size(), hp_cpr_pa.size(), what + ": hp_x_m / hp_cpr_pa");
  requireSameSize(sweep_x_m.size(), sweep_force_n.size(), what + ": sweep_x_m / sweep_force_n");
  requireSameSize(sensor_cart_x_m.size(), sensor_position_m.size(),
                  what + ": sensor_cart_x_m / sensor_position_m");
  requireFinite(hp_x_m, what + ": hp_x_m");
  requireFinite(hp_cpr_pa, what + ": hp_cpr_pa");
  requireFinite(sweep_x_m, what + ": sweep_x_m");
  requireFinite(sweep_force_n, what + ": sweep_force_n");
  requireFinite(sensor_cart_x_m, what + ": sensor_cart_x_m");
  for (const auto& p : sensor_position_m)
    if (!p.allFinite()) throw std::invalid_argument(what + ": sensor_position_m: non-finite value");
  for (std::size_t i = 0; i < vp.size(); ++i) {
    const std::string w = what + ": vp[" + std::to_string(i) + "]";
    requireSameSize(vp[i].depth_m.size(), vp[i].cpr_pa.size(), w + " depth_m / cpr_pa");
    requireFinite(vp[i].depth_m, w + " depth_m");
    requireFinite(vp[i].cpr_pa, w + " cpr_pa");
  }
}

PassSignals PassSignals::fromTruthRun(const core::TruthRun& run, double hp_cone_area_m2,
                                      double vp_cone_area_m2) {
  if (!(hp_cone_area_m2 > 0.0) || !(vp_cone_area_m2 > 0.0))
    throw std::invalid_argument("fromTruthRun: cone areas must be > 0");
  PassSignals s;
  const auto& x = run.x();
  if (run.hasColumn("hp_cone_force_n")) {
    s.hp_x_m = x;
    for (double f : run.column("hp_cone_force_n")) s.hp_cpr_pa.push_back(f / hp_cone_area_m2);
  }
  if (run.hasColumn("sweep_force_n")) {
    s.sweep_x_m = x;
    s.sweep_force_n = run.column("sweep_force_n");
  }
  if (run.hasSensor()) {
    s.sensor_cart_x_m = x;
    for (double xi : x) s.sensor_position_m.push_back(run.sensorPosition(xi));
  }
  for (const auto& p : run.vpPoints()) {
    VpCurve c;
    c.x_m = p.x_m;
    c.y_m = p.y_m;
    c.depth_m = p.depth_m;
    for (double f : p.force_n) c.cpr_pa.push_back(f / vp_cone_area_m2);
    s.vp.push_back(std::move(c));
  }
  s.check("truth run " + run.description);
  return s;
}

PassSignals PassSignals::fromPassRecord(const core::PassRecord& record, double hp_cone_area_m2,
                                        double vp_cone_area_m2) {
  if (!(hp_cone_area_m2 > 0.0) || !(vp_cone_area_m2 > 0.0))
    throw std::invalid_argument("fromPassRecord: cone areas must be > 0");
  PassSignals s;
  for (const auto& f : record.hp_cone)
    if (f.valid) {
      s.hp_x_m.push_back(f.displacement_m);
      s.hp_cpr_pa.push_back(f.resistance_pa != 0.0 ? f.resistance_pa : f.force_n / hp_cone_area_m2);
    }
  for (const auto& f : record.sweep)
    if (f.valid) {
      s.sweep_x_m.push_back(f.displacement_m);
      s.sweep_force_n.push_back(f.force_n);
    }
  // VP samples belong to the push point the cart reports at their time.
  std::vector<double> cart_t;
  for (const auto& c : record.cart) cart_t.push_back(c.time_s);
  std::map<int, VpCurve> pushes;
  for (const auto& f : record.vp) {
    if (!f.valid || record.cart.empty()) continue;
    auto it = std::upper_bound(cart_t.begin(), cart_t.end(), f.time_s);
    if (it == cart_t.begin()) continue;
    const auto& c = record.cart[static_cast<std::size_t>(it - cart_t.begin()) - 1];
    if (c.vp_point < 0) continue;
    auto& curve = pushes[c.vp_point];
    if (curve.depth_m.empty()) curve.x_m = c.position_m;
    curve.depth_m.push_back(f.depth_m);
    curve.cpr_pa.push_back(f.resistance_pa != 0.0 ? f.resistance_pa : f.force_n / vp_cone_area_m2);
  }
  for (auto& [k, c] : pushes) s.vp.push_back(std::move(c));
  s.check("pass record " + record.source);
  return s;
}

void PassSignals::setTrajectory(const core::PassRecord& record, const std::vector<double>& time_s,
                                const std::vector<Eigen::Vector3d>& position_m) {
  requireSameSize(time_s.size(), position_m.size(), "setTrajectory: time_s / position_m");
  std::vector<double> t, x;
  for (const auto& c : record.cart) {
    t.push_back(c.time_s);
    x.push_back(c.position_m);
  }
  const Curve cart = sortedCurve(t, x, "cart position");
  sensor_cart_x_m.clear();
  sensor_position_m.clear();
  for (std::size_t i = 0; i < time_s.size(); ++i) {
    const double xi = interpolate(cart, std::clamp(time_s[i], cart.x.front(), cart.x.back()));
    sensor_cart_x_m.push_back(xi);
    sensor_position_m.push_back(position_m[i]);
  }
  check("setTrajectory");
}

}  // namespace soilbin_twin::compare

namespace soilbin_twin::compare {
namespace {
void emitList(YAML::Emitter& e, const char* key, const std::vector<double>& v) {
  e << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (double x : v) e << x;
  e << YAML::EndSeq;
}
}  // namespace

std::string PassSignals::toYaml(const std::string& label, const std::string& description, int digits) const {
  YAML::Emitter e;
  e.SetDoublePrecision(digits);
  e << YAML::BeginMap << YAML::Key << "format" << YAML::Value << "soilbin_pass_signals" << YAML::Key << "version"
    << YAML::Value << 1 << YAML::Key << "label" << YAML::Value << label << YAML::Key << "description" << YAML::Value
    << YAML::DoubleQuoted << description;
  e << YAML::Key << "hp" << YAML::Value << YAML::BeginMap;
  emitList(e, "x_m", hp_x_m);
  emitList(e, "cpr_pa", hp_cpr_pa);
  e << YAML::EndMap << YAML::Key << "sweep" << YAML::Value << YAML::BeginMap;
  emitList(e, "x_m", sweep_x_m);
  emitList(e, "force_n", sweep_force_n);
  e << YAML::EndMap << YAML::Key << "vp" << YAML::Value << YAML::BeginSeq;
  for (const auto& c : vp) {
    e << YAML::BeginMap << YAML::Key << "x_m" << YAML::Value << c.x_m << YAML::Key << "y_m" << YAML::Value << c.y_m;
    emitList(e, "depth_m", c.depth_m);
    emitList(e, "cpr_pa", c.cpr_pa);
    e << YAML::EndMap;
  }
  e << YAML::EndSeq << YAML::Key << "trajectory" << YAML::Value << YAML::BeginMap;
  emitList(e, "cart_x_m", sensor_cart_x_m);
  e << YAML::Key << "position_m" << YAML::Value << YAML::BeginSeq;
  for (const auto& p : sensor_position_m) e << YAML::Flow << YAML::BeginSeq << p.x() << p.y() << p.z() << YAML::EndSeq;
  e << YAML::EndSeq << YAML::Key << "left_out" << YAML::Value << YAML::BeginSeq;
  for (const auto& r : trajectory_left_out) e << YAML::DoubleQuoted << r;
  e << YAML::EndSeq << YAML::EndMap << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

namespace {

std::vector<double> readList(const YAML::Node& map, const char* key, const std::string& where) {
  const YAML::Node n = map[key];
  if (!n || !n.IsSequence()) throw std::runtime_error(where + "." + key + ": expected a list of numbers");
  std::vector<double> v;
  for (const auto& x : n) v.push_back(x.as<double>());
  return v;
}

}  // namespace

PassSignals PassSignals::fromYaml(const std::string& text, const std::string& source) {
  PassSignals s;
  try {
    const YAML::Node root = YAML::Load(text);
    if (!root.IsMap() || root["format"].as<std::string>("") != "soilbin_pass_signals" || root["version"].as<int>(0) != 1)
      throw std::runtime_error("not a soilbin_pass_signals version 1 file");
    s.hp_x_m = readList(root["hp"], "x_m", "hp");
    s.hp_cpr_pa = readList(root["hp"], "cpr_pa", "hp");
    s.sweep_x_m = readList(root["sweep"], "x_m", "sweep");
    s.sweep_force_n = readList(root["sweep"], "force_n", "sweep");
    for (const auto& c : root["vp"]) {
      VpCurve v;
      v.x_m = c["x_m"].as<double>();
      v.y_m = c["y_m"].as<double>();
      v.depth_m = readList(c, "depth_m", "vp");
      v.cpr_pa = readList(c, "cpr_pa", "vp");
      s.vp.push_back(std::move(v));
    }
    const YAML::Node t = root["trajectory"];
    s.sensor_cart_x_m = readList(t, "cart_x_m", "trajectory");
    for (const auto& p : t["position_m"]) s.sensor_position_m.emplace_back(p[0].as<double>(), p[1].as<double>(), p[2].as<double>());
    for (const auto& r : t["left_out"]) s.trajectory_left_out.push_back(r.as<std::string>());
  } catch (const std::exception& e) {
    throw std::runtime_error(source + ": cannot read pass signals: " + e.what());
  }
  s.check(source);
  return s;
}

PassSignals PassSignals::load(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot open pass signals");
  std::stringstream text;
  text << f.rdbuf();
  return fromYaml(text.str(), path);
}

void PassSignals::save(const std::string& path, const std::string& label, const std::string& description) const {
  std::ofstream f(path);
  f << toYaml(label, description);
  if (!f) throw std::runtime_error("cannot write pass signals to '" + path + "'");
}

}  // namespace soilbin_twin::compare
