// SPDX-License-Identifier: MIT
// soilbin: the headless command-line tool.
//   soilbin summary BAG... [--truth RUN.yaml]   what a recorded pass holds, and how it
//                                                compares with the truth run it was made from
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <unistd.h>
#include <optional>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "soilbin_twin/bridge/msg_conversion.h"
#include "soilbin_twin/bridge/pass_bag.h"
#include "soilbin_twin/core/truth_run.h"
#include "soilbin_twin/fusion/trajectory_fusion.h"
#include "soilbin_twin/fusion/trajectory_metrics.h"
#include "soilbin_twin/compare/compare_config.h"
#include "soilbin_twin/compare/paper_metrics.h"
#include "soilbin_twin/compare/pass_signals.h"
#include "soilbin_twin/compare/diagnosis_loop.h"
#include "soilbin_twin/twin/pass_set.h"
#include "soilbin_twin/twin/twin_replay.h"

namespace {

using soilbin_twin::core::PassRecord;
using soilbin_twin::core::TruthRun;

double rateHz(const std::vector<double>& t) {
  if (t.size() < 2) return 0.0;
  return (t.size() - 1) / (t.back() - t.front());
}

template <typename V>
std::vector<double> times(const V& v) {
  std::vector<double> t;
  for (const auto& s : v) t.push_back(s.time_s);
  return t;
}

/// Mean of the valid forces with displacement in [from, to] and the truth at the same points.
void steadyMean(const char* label, const std::vector<PassRecord::ForceSample>& f, const char* column,
                const TruthRun* truth, double from_m, double to_m) {
  double sum = 0, sum_truth = 0;
  int n = 0;
  for (const auto& s : f) {
    if (!s.valid || s.displacement_m < from_m || s.displacement_m > to_m) continue;
    sum += s.force_n;
    if (truth) sum_truth += truth->at(column, s.displacement_m);
    ++n;
  }
  if (n == 0) return;
  std::printf("  %-10s steady mean (%.1f-%.1f m): %8.2f N", label, from_m, to_m, sum / n);
  if (truth)
    std::printf("   truth %8.2f N   difference %+6.2f %%", sum_truth / n, 100.0 * (sum - sum_truth) / sum_truth);
  std::printf("   (%d samples)\n", n);
}

int summary(const std::vector<std::string>& bags, const std::string& truth_path) {
  std::unique_ptr<TruthRun> truth;
  if (!truth_path.empty()) truth = std::make_unique<TruthRun>(TruthRun::load(truth_path));
  int bad = 0;
  for (const auto& path : bags) {
    const PassRecord rec = soilbin_twin::bridge::readPassBag(path);
    std::printf("%s\n", path.c_str());
    try {
      const auto [start, end] = rec.passBounds();
      std::printf("  pass %d  tool %s  speed %.3f m/s  distance %.3f m  depth %.3f m  duration %.2f s  end: %s\n",
                  start.pass_id, start.tool.c_str(), start.speed_mps, start.distance_m, start.depth_m,
                  end.time_s - start.time_s, end.reason.c_str());
    } catch (const std::exception& e) {
      std::printf("  %s\n", e.what());
      ++bad;
    }
    std::printf("  streams: cart %zu (%.1f Hz)  hp_cone %zu (%.1f Hz)  sweep %zu (%.1f Hz)  vp %zu (%.1f Hz)  "
                "imu %zu (%.1f Hz)  events %zu  config %s\n",
                rec.cart.size(), rateHz(times(rec.cart)), rec.hp_cone.size(), rateHz(times(rec.hp_cone)),
                rec.sweep.size(), rateHz(times(rec.sweep)), rec.vp.size(), rateHz(times(rec.vp)), rec.imu.size(),
                rateHz(times(rec.imu)), rec.events.size(), rec.config_yaml.empty() ? "missing" : "recorded");
    const std::string tool = rec.events.empty() ? "" : rec.events.front().tool;
    if (!rec.cart.empty() && tool != "vp") {
      double vmax = 0, sum = 0, sum2 = 0;
      int n = 0;
      for (const auto& c : rec.cart) {
        vmax = std::max(vmax, c.velocity_mps);
        if (c.position_m > 0.5 && c.position_m < 2.5) {
          sum += c.velocity_mps;
          sum2 += c.velocity_mps * c.velocity_mps;
          ++n;
        }
      }
      if (n > 1)
        std::printf("  cart speed 0.5-2.5 m: mean %.3f m/s  std %.3f m/s  (paper: 0.5 and 0.043)\n", sum / n,
                    std::sqrt(std::max(0.0, sum2 / n - (sum / n) * (sum / n))));
    }
    if (tool == "hp" || tool == "hp_sweep") steadyMean("hp_cone", rec.hp_cone, "hp_cone_force_n", truth.get(), 1.0, 2.5);
    if (tool == "sweep" || tool == "hp_sweep") steadyMean("sweep", rec.sweep, "sweep_force_n", truth.get(), 1.0, 2.5);
    if (tool == "vp" && !rec.vp.empty()) {
      double fmax = 0, dmax = 0;
      for (const auto& s : rec.vp)
        if (s.valid) {
          fmax = std::max(fmax, s.force_n);
          dmax = std::max(dmax, s.depth_m);
        }
      std::printf("  vp         max force %.1f N (CPR %.2f MPa) at depths to %.3f m\n", fmax, fmax / 1e-4 / 1e6, dmax);
    }
  }
  return bad == 0 ? 0 : 1;
}

int fuse(const std::string& bag, const std::string& config_path, const std::string& truth_path,
         const std::string& end_position) {
  namespace fu = soilbin_twin::fusion;
  const auto config = fu::FusionConfig::loadFile(config_path);
  const PassRecord rec = soilbin_twin::bridge::readPassBag(bag);
  const auto [start, end] = rec.passBounds();
  std::vector<fu::ImuMeasurement> samples;
  for (const auto& s : rec.imu)
    if (s.time_s >= start.time_s && s.time_s <= end.time_s) samples.push_back(soilbin_twin::bridge::toImuMeasurement(s));
  fu::ComputeOptions options;
  if (!end_position.empty()) {
    double x, y, z;
    if (std::sscanf(end_position.c_str(), "%lf,%lf,%lf", &x, &y, &z) != 3)
      throw std::runtime_error("--end-position-m '" + end_position + "' must be X,Y,Z in metres");
    options.end_position_m = Eigen::Vector3d(x, y, z);
  }
  const auto r = fu::TrajectoryFusion::fuse(samples, config, options);
  const auto p = r.positions();
  const Eigen::Vector3d d = r.displacement();
  std::printf("%s: pass %d, %zu IMU samples in the pass, %zu rests, %zu motions\n", bag.c_str(), start.pass_id,
              samples.size(), r.rests.size(), r.motions.size());
  std::printf("  quality %s; gyro bias (%.4f, %.4f, %.4f) rad/s; |g| %.4f m/s^2\n",
              r.quality() == fu::FusionQuality::kGood ? "good" : r.quality() == fu::FusionQuality::kDegraded ? "degraded" : "unconstrained",
              r.gyro_bias_radps.x(), r.gyro_bias_radps.y(), r.gyro_bias_radps.z(), r.gravity_mps2);
  for (const auto& n : r.notes) std::printf("  note: %s\n", n.c_str());
  std::printf("  displacement (%.4f, %.4f, %.4f) m, path length %.4f m, end (%.4f, %.4f, %.4f) m\n", d.x(), d.y(), d.z(),
              fu::pathLength(p), p.back().x(), p.back().y(), p.back().z());
  if (!truth_path.empty()) {
    const auto truth = TruthRun::load(truth_path);
    std::vector<Eigen::Vector3d> tp;
    for (double x : truth.x()) tp.push_back(truth.sensorPosition(x));
    const Eigen::Vector3d e = p.back() - tp.back();
    const double len = fu::pathLength(tp);
    std::printf("  against the truth run: path %.4f m, end error %.1f mm (%.2f %% of path; x %.1f, y %.1f, z %.1f mm), "
                "mean path deviation %.2f %% (paper metric)\n",
                len, 1e3 * e.norm(), 100.0 * e.norm() / len, 1e3 * e.x(), 1e3 * e.y(), 1e3 * e.z(),
                fu::meanPathDeviationPercent(p, tp));
  }
  return 0;
}

int twinCommand(const std::string& bag, const std::string& scenario, const std::string& out) {
  namespace tw = soilbin_twin::twin;
  const auto config = tw::TwinConfig::loadFile(scenario);
  const PassRecord rec = soilbin_twin::bridge::readPassBag(bag);
  std::fprintf(stderr, "soilbin twin: %s with %s (bed cache %s)\n", bag.c_str(), scenario.c_str(),
               config.bed_cache_dir.c_str());
  const auto run = tw::replayPass(config, rec, [](const tw::TwinProgress& p) {
    std::fprintf(stderr, "  simulated %.3f / %.3f s (%5.1f %%)  cart x %.3f m  real-time factor %.4f  ETA %.0f s\n",
                 p.simulated_s, p.total_s, 100.0 * p.fraction, p.cart_bin_x_m, p.real_time_factor, p.eta_s);
  });
  run.save(out);
  std::printf("run record: %s (%zu rows; bed %g spheres, bulk density %.0f kg/m^3, coordination %.2f)\n", out.c_str(),
              run.x().size(), run.metadata.at("spheres"), run.metadata.at("bulk_density_kg_per_m3"),
              run.metadata.at("coordination_number"));
  return 0;
}

/// The measured signals of a horizontal pass (HP, sweep, the sensor trajectory fused from
/// its IMU samples) and, optionally, a vertical pass (VP).
soilbin_twin::compare::PassSignals measuredSignals(const PassRecord& horizontal, const PassRecord* vertical,
                                                   const soilbin_twin::compare::CompareConfig& cfg,
                                                   const std::string& fusion_path) {
  namespace cmp = soilbin_twin::compare;
  namespace fu = soilbin_twin::fusion;
  auto measured = cmp::PassSignals::fromPassRecord(horizontal, cfg.hp_cone_area_m2, cfg.vp_cone_area_m2);
  const auto [start, end] = horizontal.passBounds();
  std::vector<fu::ImuMeasurement> samples;
  for (const auto& s : horizontal.imu)
    if (s.time_s >= start.time_s && s.time_s <= end.time_s) samples.push_back(soilbin_twin::bridge::toImuMeasurement(s));
  if (!samples.empty()) {
    const auto fused = fu::TrajectoryFusion::fuse(samples, fu::FusionConfig::loadFile(fusion_path));
    std::vector<double> t;
    for (const auto& p : fused.points) t.push_back(p.time_s);
    measured.setTrajectory(horizontal, t, fused.positions());
  }
  if (vertical) measured.vp = cmp::PassSignals::fromPassRecord(*vertical, cfg.hp_cone_area_m2, cfg.vp_cone_area_m2).vp;
  return measured;
}

int compareCommand(const std::string& bag, const std::string& twin_path, const std::string& config_path,
                   const std::string& fusion_path) {
  namespace cmp = soilbin_twin::compare;
  const auto cfg = cmp::CompareConfig::loadFile(config_path);
  const PassRecord rec = soilbin_twin::bridge::readPassBag(bag);
  const auto measured = measuredSignals(rec, nullptr, cfg, fusion_path);
  const auto twin = TruthRun::load(twin_path);
  const auto simulated = cmp::PassSignals::fromTruthRun(twin, cfg.hp_cone_area_m2, cfg.vp_cone_area_m2);
  const auto m = cmp::computePaperMetrics(measured, simulated, cfg);
  std::printf("%-36s %14s %14s %10s  %-8s %s\n", "metric", "measured", "twin", "error %", "unit", "window");
  for (const auto& x : m.metrics)
    std::printf("%-36s %14.5g %14.5g %10.2f  %-8s %s\n", x.name.c_str(), x.measured, x.simulated, x.error,
                x.unit.c_str(), x.window.c_str());
  return 0;
}

void printProgress(const std::string& scenario, const soilbin_twin::twin::TwinProgress& p) {
  std::fprintf(stderr, "  %-5s simulated %.3f / %.3f s (%5.1f %%)  cart x %.3f m  real-time factor %.4f  ETA %.0f s\n",
               scenario.c_str(), p.simulated_s, p.total_s, 100.0 * p.fraction, p.cart_bin_x_m, p.real_time_factor, p.eta_s);
}

int twinSetCommand(const std::string& bag, const std::string& vertical_bag, const std::string& set_path,
                   const std::string& out, const soilbin_twin::twin::TwinModel& model) {
  namespace tw = soilbin_twin::twin;
  const auto set = tw::PassSetConfig::loadFile(set_path);
  const PassRecord h = soilbin_twin::bridge::readPassBag(bag);
  std::optional<PassRecord> v;
  if (!vertical_bag.empty()) v = soilbin_twin::bridge::readPassBag(vertical_bag);
  std::fprintf(stderr, "soilbin twin: %s%s with the pass set %s\n", bag.c_str(),
               vertical_bag.empty() ? "" : (" and " + vertical_bag).c_str(), set_path.c_str());
  const auto run = tw::replayPassSet(set, &h, v ? &*v : nullptr, model, printProgress);
  run.save(out);
  std::printf("run record: %s (%zu rows, %zu VP points)\n", out.c_str(), run.x().size(), run.vpPoints().size());
  return 0;
}

int diagnoseCommand(const std::string& config_path, const std::string& horizontal_bag, const std::string& vertical_bag,
                    const std::string& fusion_path, const std::string& out_dir) {
  namespace cmp = soilbin_twin::compare;
  namespace tw = soilbin_twin::twin;
  const auto setup = cmp::DiagnosisSetup::loadFile(config_path);
  const auto set = tw::PassSetConfig::loadFile(setup.pass_set_file);
  const PassRecord h = soilbin_twin::bridge::readPassBag(horizontal_bag);
  std::optional<PassRecord> v;
  if (!vertical_bag.empty()) v = soilbin_twin::bridge::readPassBag(vertical_bag);
  const auto measured = measuredSignals(h, v ? &*v : nullptr, setup.compare, fusion_path);
  const auto t0 = std::chrono::steady_clock::now();
  auto say = [&](const std::string& s) {
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("[%4.0f s] %s\n", t, s.c_str());
    std::fflush(stdout);
  };
  const auto twin = tw::demTwinRunner(set, &h, v ? &*v : nullptr, setup.compare.hp_cone_area_m2,
                                      setup.compare.vp_cone_area_m2, say);
  say("diagnosis of " + horizontal_bag + (vertical_bag.empty() ? "" : " and " + vertical_bag) + " with " + config_path);
  const auto r = cmp::runDiagnosisLoop(setup, measured, twin, out_dir, say);
  say("done: " + std::to_string(r.dem_evaluations) + " DEM evaluations of the pass set");
  std::printf("\nwhere the baseline fails (resolved residual, v0):\n");
  std::vector<cmp::Metric> worst = r.versions.front().metrics;
  std::sort(worst.begin(), worst.end(), [](const cmp::Metric& a, const cmp::Metric& b) { return std::fabs(a.error) > std::fabs(b.error); });
  int shown = 0;
  for (const auto& m : worst) {
    if (m.name == "max_deviation" || m.name == "average_deviation" || shown >= 8) continue;
    std::printf("  %-36s %-14s error %8.2f %%  (measured %.4g, twin %.4g %s)\n", m.name.c_str(), m.window.c_str(), m.error,
                m.measured, m.simulated, m.unit.c_str());
    ++shown;
  }
  for (const auto& f : r.diagnosis.failures) std::printf("failed run (left out): %s\n", f.c_str());
  std::printf("\neffect ranking:\n");
  for (const auto& c : r.diagnosis.attribution.ranking)
    std::printf("  %-24s score %8.1f  explains %5.1f %% alone, %5.1f %% jointly  confidence %.3f%s%s\n", c.effect.c_str(),
                c.score, 100.0 * c.fraction_alone, 100.0 * c.fraction_joint, c.confidence,
                c.significant ? "  significant" : "", c.ambiguous_with.empty() ? "" : "  (ambiguous)");
  std::printf("verdict: %s\n\n%s\nrun directory: %s\n", r.diagnosis.attribution.summary.c_str(), r.table.c_str(),
              out_dir.c_str());
  return 0;
}

int usage() {
  std::cerr << "usage: soilbin summary BAG... [--truth RUN.yaml]\n"
               "       soilbin fuse BAG [--config FUSION.yaml] [--truth RUN.yaml] [--end-position-m X,Y,Z]\n"
               "       soilbin twin BAG --scenario TWIN.yaml --out RUN.yaml\n"
               "       soilbin twin BAG --set SET.yaml [--vertical VP_BAG] --out RUN.yaml [--seed N]\n"
               "                    [--effect NAME:KEY=VALUE[,KEY=VALUE...]]...\n"
               "       soilbin report RUN_DIR [--out DIR]\n"
               "       soilbin diagnose --config DIAGNOSIS.yaml --horizontal BAG [--vertical VP_BAG]\n"
               "                    [--fusion FUSION.yaml] --out RUN_DIR\n"
               "       soilbin compare BAG --twin RUN.yaml [--config COMPARE.yaml] [--fusion FUSION.yaml]\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage();
  const std::string cmd = argv[1];
  try {
    if (cmd == "summary") {
      std::vector<std::string> bags;
      std::string truth;
      for (int i = 2; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--truth" && i + 1 < argc) truth = argv[++i];
        else bags.push_back(a);
      }
      if (bags.empty()) return usage();
      return summary(bags, truth);
    }
    if (cmd == "fuse" && argc >= 3) {
      std::string config = "config/fusion.yaml", truth, end;
      for (int i = 3; i + 1 < argc; i += 2) {
        const std::string a = argv[i];
        if (a == "--config") config = argv[i + 1];
        else if (a == "--truth") truth = argv[i + 1];
        else if (a == "--end-position-m") end = argv[i + 1];
        else return usage();
      }
      if ((argc - 3) % 2 != 0) return usage();
      return fuse(argv[2], config, truth, end);
    }
    if (cmd == "report" && argc >= 3) {
      // The report is a Python (matplotlib) program: hand over to it, same arguments.
      std::vector<char*> args = {const_cast<char*>("/usr/bin/python3"), const_cast<char*>(SOILBIN_REPORT_SCRIPT)};
      for (int i = 2; i < argc; ++i) args.push_back(argv[i]);
      args.push_back(nullptr);
      execv(args[0], args.data());
      std::cerr << "soilbin report: cannot run /usr/bin/python3 " << SOILBIN_REPORT_SCRIPT << ": " << std::strerror(errno) << "\n";
      return 1;
    }
    if ((cmd == "twin" || cmd == "diagnose") && argc >= 3) {
      std::string set, vertical, out, config, horizontal, fusion = "config/fusion.yaml", scenario;
      soilbin_twin::twin::TwinModel model;
      bool plain = cmd == "twin";
      for (int i = cmd == "twin" ? 3 : 2; i < argc; i += 2) {
        const std::string a = argv[i];
        if (i + 1 >= argc) return usage();
        const std::string val = argv[i + 1];
        if (a == "--set") set = val, plain = false;
        else if (a == "--scenario") scenario = val;
        else if (a == "--vertical") vertical = val;
        else if (a == "--out") out = val;
        else if (a == "--config") config = val;
        else if (a == "--horizontal") horizontal = val;
        else if (a == "--fusion") fusion = val;
        else if (a == "--seed") model.bed_seed = std::stoull(val);
        else if (a == "--effect") model.effects.push_back(soilbin_twin::dem::parseEffectSpec(val));  // NAME:KEY=VALUE,...
        else return usage();
      }
      if (cmd == "diagnose") {
        if (config.empty() || horizontal.empty() || out.empty()) return usage();
        return diagnoseCommand(config, horizontal, vertical, fusion, out);
      }
      if (!plain) {
        if (out.empty()) return usage();
        return twinSetCommand(argv[2], vertical, set, out, model);
      }
    }
    if (cmd == "twin" && argc == 7) {
      std::string scenario, out;
      for (int i = 3; i + 1 < argc; i += 2) {
        const std::string a = argv[i];
        if (a == "--scenario") scenario = argv[i + 1];
        else if (a == "--out") out = argv[i + 1];
        else return usage();
      }
      if (scenario.empty() || out.empty()) return usage();
      return twinCommand(argv[2], scenario, out);
    }
    if (cmd == "compare" && argc >= 5 && (argc - 3) % 2 == 0) {
      std::string twin, config = "config/compare.yaml", fusion = "config/fusion.yaml";
      for (int i = 3; i + 1 < argc; i += 2) {
        const std::string a = argv[i];
        if (a == "--twin") twin = argv[i + 1];
        else if (a == "--config") config = argv[i + 1];
        else if (a == "--fusion") fusion = argv[i + 1];
        else return usage();
      }
      if (twin.empty()) return usage();
      return compareCommand(argv[2], twin, config, fusion);
    }
  } catch (const std::exception& e) {
    std::cerr << "soilbin " << cmd << ": " << e.what() << "\n";
    return 1;
  }
  return usage();
}
