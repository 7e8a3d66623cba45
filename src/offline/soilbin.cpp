// SPDX-License-Identifier: MIT
// soilbin: the headless command-line tool (`soilbin --help`, `soilbin SUBCOMMAND --help`).
// Command lines are parsed by CLI11 (Debian's libcli11-dev): typed options, checked files,
// a --help for each subcommand.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>
#include <optional>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "soilbin_twin/bridge/msg_conversion.h"
#include "soilbin_twin/bridge/pass_bag.h"
#include "soilbin_twin/core/truth_run.h"
#include "soilbin_twin/fusion/pass_trajectory.h"
#include "soilbin_twin/fusion/trajectory_fusion.h"
#include "soilbin_twin/fusion/trajectory_metrics.h"
#include "soilbin_twin/compare/compare_config.h"
#include "soilbin_twin/compare/paper_metrics.h"
#include "soilbin_twin/compare/pass_signals.h"
#include "soilbin_twin/compare/diagnosis_loop.h"
#include "soilbin_twin/twin/effect_admissibility.h"
#include "soilbin_twin/twin/evaluation_cache.h"
#include "soilbin_twin/twin/evaluation_farm.h"
#include "soilbin_twin/twin/liggghts_deck.h"
#include "soilbin_twin/twin/liggghts_run.h"
#include "soilbin_twin/twin/liggghts_scenario.h"
#include "soilbin_twin/twin/measured_pass.h"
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
         const std::vector<double>& end_position) {
  namespace fu = soilbin_twin::fusion;
  const auto config = fu::FusionConfig::loadFile(config_path);
  const PassRecord rec = soilbin_twin::bridge::readPassBag(bag);
  const auto [start, end] = rec.passBounds();
  fu::ComputeOptions options;
  if (!end_position.empty()) options.end_position_m = Eigen::Vector3d(end_position[0], end_position[1], end_position[2]);
  const auto samples = fu::passImuSamples(rec);
  if (samples.empty()) throw std::runtime_error(bag + ": no IMU samples (topic /sensor/imu/data_raw)");
  const auto r = fu::TrajectoryFusion::fuse(samples, config, options);
  const auto p = r.positions();
  const Eigen::Vector3d d = r.displacement();
  const double after_end_s = samples.back().time_s - end.time_s;
  std::printf("%s: pass %d, %zu IMU samples (%.2f s before START to %.2f s after END, reason: %s), %zu rests, %zu motions\n",
              bag.c_str(), start.pass_id, samples.size(), start.time_s - samples.front().time_s, after_end_s,
              end.reason.c_str(), r.rests.size(), r.motions.size());
  std::printf("  quality %s; calibration rest %.2f s (%zu quiet runs); final rest %.2f s (needed %.2f s); gyro bias "
              "(%.4f, %.4f, %.4f) rad/s; |g| %.4f m/s^2\n",
              r.quality() == fu::FusionQuality::kGood ? "good" : r.quality() == fu::FusionQuality::kDegraded ? "degraded" : "unconstrained",
              r.calibration_rest_s, r.calibration_rests, fu::trailingRestS(samples, config), config.pass_end.final_rest_s,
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

/// OUT.yaml -> OUT.blowup.yaml: where a replay that blew up leaves its rows.
std::string partialRecordPath(const std::string& out) {
  const std::string ext = ".yaml";
  const bool has_ext = out.size() > ext.size() && out.compare(out.size() - ext.size(), ext.size(), ext) == 0;
  return (has_ext ? out.substr(0, out.size() - ext.size()) : out) + ".blowup.yaml";
}

int twinCommand(const std::string& bag, const std::string& scenario, const std::string& out) {
  namespace tw = soilbin_twin::twin;
  const auto config = tw::TwinConfig::loadFile(scenario);
  const PassRecord rec = soilbin_twin::bridge::readPassBag(bag);
  std::fprintf(stderr, "soilbin twin: %s with %s (bed cache %s)\n", bag.c_str(), scenario.c_str(),
               config.bed_cache_dir.c_str());
  tw::TwinProgress last;
  const auto print = [&last](const tw::TwinProgress& p) {
    std::fprintf(stderr, "  %s\n", tw::describe(p).c_str());
    last = p;
  };
  TruthRun run;
  try {
    run = tw::replayPass(config, rec, print);
  } catch (const tw::ReplayBlowUp& e) {
    // keep what was simulated: the rows up to the blow-up, beside OUT
    const std::string partial = partialRecordPath(out);
    e.partial.save(partial);
    throw std::runtime_error(std::string(e.what()) + "\n  the run record up to the blow-up (" +
                             std::to_string(e.partial.x().size()) + " rows): " + partial);
  }
  run.save(out);
  // the cost of the run (bench/paper reads this line)
  const double wall = std::max(1e-9, last.replay_wall_s);
  std::printf("cost: bed and tool ready in %.1f s; replay %.1f s wall, %lld steps, %.3g sphere-steps/s, %.3g active "
              "sphere-steps/s, %.0f of %lld spheres active on average\n",
              last.prepare_wall_s, last.replay_wall_s, static_cast<long long>(last.steps), last.sphere_steps / wall,
              last.active_sphere_steps / wall, last.steps > 0 ? last.active_sphere_steps / last.steps : 0.0,
              static_cast<long long>(last.spheres));
  std::printf("run record: %s (%zu rows; bed %g spheres, bulk density %.0f kg/m^3, coordination %.2f)\n", out.c_str(),
              run.x().size(), run.metadata.at("spheres"), run.metadata.at("bulk_density_kg_per_m3"),
              run.metadata.at("coordination_number"));
  return 0;
}

/// The scenario on LIGGGHTS (docs/LIGGGHTS.md, README.md "On a cluster"): writes the job
/// folder (deck, job.slurm for `ranks` and `wall_time_s`, README.txt, job_inputs.yaml) and runs
/// it here with `ranks` MPI ranks unless `deck_only`; or, with `collect`, takes a folder that
/// ran elsewhere. Either way the outputs become the force table in the job folder and the run
/// record (truth-run format, as the DEM twin's) at `out`, by twin::collectLiggghtsJob().
/// With `bed` "ours", LIGGGHTS starts from our replay's bed (twin::liggghtsBedOf()) instead of
/// its own deposition: both engines then start from the same particles.
int twinLiggghtsCommand(const std::string& bag, const std::string& scenario, const std::string& job_dir, int ranks,
                        int64_t wall_time_s, bool deck_only, bool collect, const std::string& bed_source,
                        const std::string& out) {
  namespace tw = soilbin_twin::twin;
  const auto config = tw::TwinConfig::loadFile(scenario);
  const PassRecord rec = soilbin_twin::bridge::readPassBag(bag);
  std::optional<tw::LiggghtsBed> bed;
  if (bed_source == "ours") bed = tw::liggghtsBedOf(config);
  double wall_s = -1.0;
  if (!collect) {
    const auto deck = tw::writeLiggghtsScenarioJob(config, rec, job_dir, ranks, wall_time_s, bed);
    std::fprintf(stderr, "soilbin twin: LIGGGHTS job %s for %s with %s: %d spheres, %lld tool steps of %.4g s (mapping.txt)\n",
                 job_dir.c_str(), bag.c_str(), scenario.c_str(), deck.particle_count, static_cast<long long>(deck.tool_steps),
                 deck.time_step_s);
    if (deck_only) {
      std::printf("job folder: %s (here: mpirun -np N liggghts %s; on a cluster: sbatch %s, %d rank%s, time limit %s; %s)\n",
                  job_dir.c_str(), tw::liggghtsArguments().c_str(), tw::LiggghtsDeck::kSlurmScript, ranks, ranks == 1 ? "" : "s",
                  tw::formatWallTime(deck.wall_time_s).c_str(), tw::LiggghtsDeck::kReadme);
      return 0;
    }
    wall_s = tw::runLiggghts(job_dir, ranks).wall_s;
  }
  const auto c = tw::collectLiggghtsJob(config, rec, job_dir, bed);
  c.record.save(out);
  char how[128];
  std::snprintf(how, sizeof how, "LIGGGHTS at %d rank%s, %.1f s wall", ranks, ranks == 1 ? "" : "s", wall_s);
  std::printf("run record: %s (%zu rows; force table %s; %s; log %s)\n", out.c_str(), c.record.x().size(),
              c.force_table_path.c_str(), collect ? ("collected from " + job_dir).c_str() : how, c.log_path.c_str());
  return 0;
}

/// The measured side of a comparison (twin::measuredPass, the one recipe), with a line on the
/// terminal when the trajectory is left out.
soilbin_twin::compare::PassSignals measuredSignals(const PassRecord& horizontal, const PassRecord* vertical,
                                                   const soilbin_twin::compare::CompareConfig& cfg,
                                                   const std::string& fusion_path, bool require_trajectory) {
  namespace tw = soilbin_twin::twin;
  const auto fusion = soilbin_twin::fusion::FusionConfig::loadFile(fusion_path);
  auto m = tw::measuredPass(horizontal, vertical, cfg, &fusion,
                            require_trajectory ? tw::TrajectoryUse::kRequired : tw::TrajectoryUse::kIfTrusted);
  if (!m.signals.trajectory_left_out.empty()) {
    std::printf("the measured sensor trajectory of %s is left out of the comparison (--require-trajectory stops "
                "instead):\n", horizontal.source.c_str());
    for (const auto& r : m.signals.trajectory_left_out) std::printf("  %s\n", r.c_str());
  }
  return m.signals;
}

int compareCommand(const std::string& bag, const std::string& twin_path, const std::string& config_path,
                   const std::string& fusion_path, bool require_trajectory) {
  namespace cmp = soilbin_twin::compare;
  const auto cfg = cmp::CompareConfig::loadFile(config_path);
  const PassRecord rec = soilbin_twin::bridge::readPassBag(bag);
  const auto measured = measuredSignals(rec, nullptr, cfg, fusion_path, require_trajectory);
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
  std::fprintf(stderr, "  %-5s %s\n", scenario.c_str(), soilbin_twin::twin::describe(p).c_str());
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

/// `soilbin diagnose --plan`: what the diagnosis will run, and the detectable amplitudes when
/// `out_dir` already holds the evaluations they need (from an earlier run on the same
/// inputs); no DEM step.
int printPlan(const soilbin_twin::compare::DiagnosisSetup& setup, const soilbin_twin::compare::PassSignals& measured,
              const soilbin_twin::twin::EvaluationInputs& inputs, const std::string& out_dir) {
  namespace cmp = soilbin_twin::compare;
  namespace tw = soilbin_twin::twin;
  const auto& plan = setup.plan;
  const int screened = static_cast<int>(plan.candidates.size());
  std::printf("diagnosis plan (%s)\n  DEM evaluations of the pass set: 1 baseline (seed %u) + %zu replicate beds + %d "
              "fingerprints x %d bed%s = %zu, then at most %d x %d x %d calibration evaluations (top %d candidates, "
              "%d bed%s each)\n",
              setup.source.c_str(), plan.baseline_seed, plan.replicate_seeds.size(), screened, plan.fingerprint_beds,
              plan.fingerprint_beds == 1 ? "" : "s",
              1 + plan.replicate_seeds.size() + plan.candidates.size() * static_cast<std::size_t>(plan.fingerprint_beds),
              std::min(setup.selection.top_k, screened), setup.calibrator.max_evaluations, plan.calibration_beds,
              setup.selection.top_k, plan.calibration_beds, plan.calibration_beds == 1 ? "" : "s");
  std::printf("  selection: %s penalty, an effect is added at odds >= %g against the baseline, a pair within odds %g "
              "is ambiguous%s\n",
              setup.selection.criterion.c_str(), setup.selection.min_odds, setup.selection.ambiguity_odds,
              setup.selection.add_when_ambiguous ? " (the best of it added anyway)" : " (nothing added)");
  if (!measured.trajectory_left_out.empty()) std::printf("  the measured trajectory is left out (see above)\n");
  // Detectable amplitudes need the noise floor and the fingerprints: from the run directory only.
  struct NotRun : std::runtime_error {
    using std::runtime_error::runtime_error;
  };
  int reused = 0, missing = 0;
  const cmp::TwinRunner none = [&](const std::vector<cmp::EnabledEffect>&, unsigned) -> cmp::PassSignals {
    ++missing;
    throw NotRun("not in the run directory");
  };
  const auto cached = tw::cachedTwinRunner(none, (std::filesystem::path(out_dir) / "evaluations").string(),
                                           inputs.digest(), &reused);
  const cmp::TwinRunner fixed = [&](const std::vector<cmp::EnabledEffect>& e, unsigned seed) {
    return cached(setup.withFixed(e), seed);
  };
  std::printf("\n%-24s %-42s %12s %12s %12s %20s\n", "catalog effect", "parameter", "step", "lower", "upper",
              "detectable from");
  std::vector<cmp::CandidateScore> ranking;
  std::string why;
  try {
    ranking = cmp::diagnose(measured, fixed, plan, setup.compare).attribution.ranking;
  } catch (const std::exception& e) {
    why = e.what();
  }
  for (const auto& c : plan.candidates) {
    std::string detect = "unknown";
    for (const auto& r : ranking)
      if (r.effect == c.effect && r.parameter == c.parameter)
        detect = r.detectable ? soilbin_twin::core::formatNumber(r.detectable_amplitude)
                              : "not here (z " + soilbin_twin::core::formatNumber(std::round(10.0 * r.resolution_z) / 10.0) + ")";
    std::printf("%-24s %-42s %12.4g %12.4g %12.4g %20s\n", c.effect.c_str(), c.parameter.c_str(), c.step, c.lower,
                c.upper, detect.c_str());
  }
  if (ranking.empty())
    std::printf("\ndetectable amplitudes: unknown until the baseline, replicates and fingerprints have run once on these "
                "inputs with --out %s (%d found there; %s)\n",
                out_dir.c_str(), reused, why.c_str());
  else
    std::printf("\ndetectable amplitudes from the noise floor and fingerprints of %s (%d evaluations reused, %d "
                "missing): a hidden effect of that size reaches the significance threshold half the time; \"not here\": "
                "the fingerprint does not stand out of the scatter of its own runs (z below significance_sigma)\n",
                out_dir.c_str(), reused, missing);
  return 0;
}

/// The other processes of `soilbin diagnose --processes N`: this program again with the same
/// arguments, as ranks 1 .. N-1 of the farm `member` (twin/evaluation_farm.h), each told so by
/// SOILBIN_FARM_RANK/SIZE/RUN. They die with this process (PR_SET_PDEATHSIG).
class FarmChildren {
 public:
  FarmChildren(const std::vector<std::string>& argv, const soilbin_twin::twin::FarmMember& member,
               const std::string& out_dir)
      : out_dir_(out_dir) {
    const pid_t parent = getpid();
    for (int r = 1; r < member.size; ++r) {
      const pid_t pid = fork();
      if (pid < 0) throw std::runtime_error(std::string("--processes: cannot start a process: ") + std::strerror(errno));
      if (pid == 0) {
        prctl(PR_SET_PDEATHSIG, SIGTERM);
        if (getppid() != parent) _exit(1);
        setenv("SOILBIN_FARM_RANK", std::to_string(r).c_str(), 1);
        setenv("SOILBIN_FARM_SIZE", std::to_string(member.size).c_str(), 1);
        setenv("SOILBIN_FARM_RUN", member.run_id.c_str(), 1);
        std::vector<char*> args;
        for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
        args.push_back(nullptr);
        execv("/proc/self/exe", args.data());
        std::fprintf(stderr, "--processes: cannot run /proc/self/exe: %s\n", std::strerror(errno));
        _exit(127);
      }
      pids_.push_back({r, pid, false});
    }
  }
  ~FarmChildren() {
    for (auto& c : pids_)
      if (!c.reaped) {
        kill(c.pid, SIGTERM);
        waitpid(c.pid, nullptr, 0);
      }
  }
  /// Throws naming a child that has exited with an error (or every one, with `wait`, after
  /// waiting for them all).
  void check(bool wait = false) {
    for (auto& c : pids_) {
      if (c.reaped) continue;
      int status = 0;
      const pid_t done = waitpid(c.pid, &status, wait ? 0 : WNOHANG);
      if (done != c.pid) continue;
      c.reaped = true;
      if (WIFEXITED(status) && WEXITSTATUS(status) == 0) continue;
      const std::string log = soilbin_twin::twin::EvaluationFarm::memberLogFile(out_dir_, c.rank);
      std::string last, line;
      std::ifstream f(log);
      while (std::getline(f, line))
        if (!line.empty()) last = line;
      throw std::runtime_error("farm rank " + std::to_string(c.rank) + " (process " + std::to_string(c.pid) + ") " +
                               (WIFSIGNALED(status) ? "was killed by signal " + std::to_string(WTERMSIG(status))
                                                    : "exited with status " + std::to_string(WEXITSTATUS(status))) +
                               "; its log " + log + (last.empty() ? " is empty" : " ends: " + last));
    }
  }

 private:
  struct Child {
    int rank;
    pid_t pid;
    bool reaped;
  };
  std::string out_dir_;
  std::vector<Child> pids_;
};

/// The run directory's inputs.yaml against these inputs: the same, and the finished DEM
/// evaluations and calibration logs are reused; others, and the logs go.
void prepareRunDirectory(const std::string& dir, const soilbin_twin::twin::EvaluationInputs& inputs,
                         const std::function<void(const std::string&)>& say) {
  namespace fs = std::filesystem;
  namespace tw = soilbin_twin::twin;
  fs::create_directories(dir);
  const fs::path manifest = fs::path(dir) / "inputs.yaml";
  if (fs::exists(manifest)) {
    const auto changed = inputs.changedFrom(tw::EvaluationInputs::load(manifest.string()));
    if (changed.empty()) {
      say("resuming in " + dir + ": the same inputs as its last run, finished DEM evaluations are reused");
    } else {
      std::string what;
      for (const auto& c : changed) what += "\n    " + c;
      say("the inputs differ from the last run in " + dir + ", so none of its DEM evaluations or calibration "
          "logs are reused:" + what);
      for (const auto& e : fs::directory_iterator(dir))
        if (e.path().filename().string().rfind("calibration_log", 0) == 0) fs::remove(e.path());
    }
  }
  inputs.save(manifest.string());
}

int diagnoseCommand(const std::string& config_path, const std::string& horizontal_bag, const std::string& vertical_bag,
                    const std::string& fusion_path, const std::string& out_dir, bool require_trajectory,
                    bool plan_only, int processes, const std::vector<std::string>& argv) {
  namespace cmp = soilbin_twin::compare;
  namespace tw = soilbin_twin::twin;
  // Several processes share the evaluations (--processes, or the ranks of an MPI launcher).
  tw::FarmMember member = tw::FarmMember::fromEnvironment();
  if (processes > 1 && member.farmed() && member.source.rfind("SOILBIN_FARM", 0) != 0)
    throw std::runtime_error("--processes " + std::to_string(processes) + " under a launcher that runs " +
                             std::to_string(member.size) + " processes already (" + member.source + "): give one of them");
  if (processes > 1 && !member.farmed() && !plan_only)
    member = {0, processes, "local " + std::to_string(getpid()) + " " +
                                std::to_string(std::chrono::system_clock::now().time_since_epoch().count()),
              "--processes"};
  if (member.rank > 0) {  // the progress of rank 0 alone on the terminal
    const std::string log = tw::EvaluationFarm::memberLogFile(out_dir, member.rank);
    std::filesystem::create_directories(std::filesystem::path(log).parent_path());
    if (!std::freopen(log.c_str(), "w", stdout)) throw std::runtime_error(log + ": cannot write the rank's log");
    dup2(fileno(stdout), fileno(stderr));
  }
  auto setup = cmp::DiagnosisSetup::loadFile(config_path, tw::effectRegistryCheck());
  const auto set = tw::PassSetConfig::loadFile(setup.pass_set_file);
  // The catalog's ranges against the engine's stability on the pass set's scenes: a value
  // that would make a contact collapse is never run; the calibration stays inside.
  const auto narrowed = tw::narrowToAdmissible(setup, tw::admissibleRanges(setup, set));
  for (const auto& line : narrowed) std::printf("admissible range: %s\n", line.c_str());
  if (narrowed.empty()) std::printf("admissible ranges: every catalog range runs stably on the pass set's scenes\n");
  const PassRecord h = soilbin_twin::bridge::readPassBag(horizontal_bag);
  std::optional<PassRecord> v;
  if (!vertical_bag.empty()) v = soilbin_twin::bridge::readPassBag(vertical_bag);
  const auto measured = measuredSignals(h, v ? &*v : nullptr, setup.compare, fusion_path, require_trajectory);
  const auto t0 = std::chrono::steady_clock::now();
  auto say = [&](const std::string& s) {
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("[%4.0f s] %s\n", t, s.c_str());
    std::fflush(stdout);
  };
  // Every finished DEM evaluation is kept in the run directory under the digest of its inputs:
  // a rerun (after an interruption) answers from there; other inputs never match.
  namespace fs = std::filesystem;
  std::vector<std::string> bags{horizontal_bag};
  if (!vertical_bag.empty()) bags.push_back(vertical_bag);
  const auto inputs = tw::EvaluationInputs::of(set, bags, setup.compare_file);
  if (plan_only) return printPlan(setup, measured, inputs, out_dir);
  // rank 0 keeps its outputs in the run directory, the others theirs in farm/rank_<r>/; all
  // share the evaluations
  const std::string loop_dir = tw::EvaluationFarm::memberRunDir(out_dir, member.rank);
  prepareRunDirectory(loop_dir, inputs, say);
  const std::string evaluations = (fs::path(out_dir) / "evaluations").string();
  const cmp::TwinRunner dem = tw::demTwinRunner(set, &h, v ? &*v : nullptr, setup.compare.hp_cone_area_m2,
                                                setup.compare.vp_cone_area_m2, say);
  int reused = 0;
  cmp::TwinRunner twin;
  cmp::LoopSchedule schedule;
  std::optional<FarmChildren> children;
  std::optional<tw::EvaluationFarm> farm;
  if (member.farmed()) {
    if (member.rank == 0 && processes > 1) children.emplace(argv, member, out_dir);
    farm.emplace(member, tw::EvaluationCache(evaluations, inputs.digest()), dem, (fs::path(out_dir) / "farm").string(),
                 [&children] {
                   if (children) children->check();
                 });
    twin = farm->runner();
    schedule = farm->schedule();
    // every calibration on its own thread: a member waits on the others' while it runs its own
    setup.selection.parallel = std::max(setup.selection.parallel, setup.selection.top_k);
    say("farm: rank " + std::to_string(member.rank) + " of " + std::to_string(member.size) + " (" + member.source +
        "), evaluations shared in " + evaluations);
  } else {
    twin = tw::cachedTwinRunner(dem, evaluations, inputs.digest(), &reused);
  }
  say("diagnosis of " + horizontal_bag + (vertical_bag.empty() ? "" : " and " + vertical_bag) + " with " + config_path);
  cmp::LoopResult r;
  try {
    r = cmp::runDiagnosisLoop(setup, measured, twin, loop_dir, say, schedule);
    if (farm) {
      farm->finished();
      if (member.rank == 0) farm->waitForOthers();
      if (children) children->check(true);
    }
  } catch (const std::exception& e) {
    if (farm) farm->failed(e.what());
    throw;
  }
  if (farm) {
    say("done: " + std::to_string(r.dem_evaluations) + " evaluations of the pass set by " + std::to_string(member.size) +
        " processes");
    for (const auto& line : farm->report()) say("  farm " + line);
  } else {
    say("done: " + std::to_string(r.dem_evaluations) + " evaluations of the pass set, " + std::to_string(reused) +
        " of them answered from the run directory");
  }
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
  std::printf("\nscreening (score test of each fingerprint, one linearised step):\n");
  for (const auto& c : r.diagnosis.attribution.ranking) {
    char detect[160];
    if (c.detectable)
      std::snprintf(detect, sizeof(detect), "detectable from %s = %.3g", c.parameter.c_str(), c.detectable_amplitude);
    else
      std::snprintf(detect, sizeof(detect), "NOT detectable here (fingerprint %.1f sigma out of its runs' scatter)",
                    c.resolution_z);
    std::printf("  %-24s score %8.1f  explains %5.1f %% alone, %5.1f %% jointly  %s%s%s\n",
                soilbin_twin::compare::candidateName(c.effect, c.parameter).c_str(), c.score,
                100.0 * c.fraction_alone, 100.0 * c.fraction_joint, detect, c.significant ? "  significant" : "",
                c.ambiguous_with.empty() ? "" : "  (fingerprints alike)");
  }
  std::printf("\nselection by calibrated fit (%d components, %.2f per parameter):\n", r.selection.dof,
              r.selection.penalty);
  for (const auto& m : r.selection.models) {
    if (m.failed) {
      std::printf("  %-24s calibration failed: %s\n", m.name().c_str(), m.failure.c_str());
      continue;
    }
    std::printf("  %-24s %-28s chi2 %8.2f  IC %8.2f  probability %6.2f %%\n", m.name().c_str(),
                m.effect.empty() ? "" : (m.parameter + " = " + soilbin_twin::core::formatNumber(m.value)).c_str(), m.chi2,
                m.ic, 100.0 * m.probability);
  }
  std::printf("verdict: %s\n\n%s\nrun directory: %s\n", r.selection.verdict.c_str(), r.table.c_str(), out_dir.c_str());
  return 0;
}

/// The output file's folder must exist before any DEM step: a run that cannot be saved is lost.
void checkOutputFile(const std::string& path) {
  const std::filesystem::path dir = std::filesystem::absolute(path).parent_path();
  if (!std::filesystem::is_directory(dir))
    throw std::runtime_error("--out '" + path + "': the folder " + dir.string() + " does not exist");
  if (access(dir.c_str(), W_OK) != 0)
    throw std::runtime_error("--out '" + path + "': the folder " + dir.string() + " is not writable");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"soilbin: the headless tool of soilbin_twin (bags, fusion, DEM twin, comparison, diagnosis)"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "every subcommand's options");

  std::vector<std::string> summary_bags;
  std::string summary_truth;
  auto* summary_cmd = app.add_subcommand("summary", "what recorded passes hold, against the truth run they were made from");
  summary_cmd->add_option("bags", summary_bags, "recorded pass bags")->required()->check(CLI::ExistingFile);
  summary_cmd->add_option("--truth", summary_truth, "truth run (YAML) the passes were recorded from")->check(CLI::ExistingFile);

  std::string fuse_bag, fuse_config = "config/fusion.yaml", fuse_truth;
  std::vector<double> fuse_end;
  auto* fuse_cmd = app.add_subcommand("fuse", "the buried sensor's trajectory fused from a pass's IMU samples");
  fuse_cmd->add_option("bag", fuse_bag, "recorded pass bag")->required()->check(CLI::ExistingFile);
  fuse_cmd->add_option("--config", fuse_config, "fusion configuration (YAML, key fusion)")->capture_default_str()->check(CLI::ExistingFile);
  fuse_cmd->add_option("--truth", fuse_truth, "truth run (YAML) to compare the trajectory with")->check(CLI::ExistingFile);
  fuse_cmd->add_option("--end-position-m", fuse_end, "known end position X,Y,Z in the bin frame [m]")
      ->expected(3)->delimiter(',');

  std::string twin_bag, twin_scenario, twin_set, twin_vertical, twin_out;
  uint64_t twin_seed = 0;
  std::vector<std::string> twin_effects;
  auto* twin_cmd = app.add_subcommand("twin", "replay a recorded pass (or a pass set) in the DEM twin");
  twin_cmd->add_option("bag", twin_bag, "recorded (horizontal) pass bag")->required()->check(CLI::ExistingFile);
  auto* scenario_opt = twin_cmd->add_option("--scenario", twin_scenario, "one-tool twin scenario (config/twin/*.yaml)")
                           ->check(CLI::ExistingFile);
  auto* set_opt = twin_cmd->add_option("--set", twin_set, "pass set (HP with the sensor, sweep, VP)")->check(CLI::ExistingFile);
  scenario_opt->excludes(set_opt);
  twin_cmd->add_option("--vertical", twin_vertical, "vertical (VP) pass bag, with --set")->needs(set_opt)->check(CLI::ExistingFile);
  twin_cmd->add_option("--out", twin_out, "run record to write (YAML)");
  std::string twin_engine = "dem", twin_job_dir;
  int twin_ranks = 1;
  bool twin_deck_only = false, twin_collect = false;
  std::string twin_wall_time;
  twin_cmd->add_option("--engine", twin_engine, "dem (ours) or liggghts (LIGGGHTS-PUBLIC as a separate process, with --scenario)")
      ->capture_default_str()->check(CLI::IsMember({"dem", "liggghts"}));
  twin_cmd->add_option("--job-dir", twin_job_dir, "LIGGGHTS job folder to write (deck, tool STL, mapping.txt, outputs)");
  std::string twin_bed = "liggghts";
  auto* bed_opt = twin_cmd->add_option("--bed", twin_bed,
                                       "with --engine liggghts: the bed LIGGGHTS starts from: liggghts (its own deposition of "
                                       "the scene's box) or ours (our replay's bed, the same particles)")
                      ->check(CLI::IsMember({"liggghts", "ours"}));
  auto* ranks_opt = twin_cmd->add_option("--ranks", twin_ranks, "MPI ranks of the LIGGGHTS run and of job.slurm (1: no mpirun)")
                        ->capture_default_str()->check(CLI::Range(1, 4096));
  auto* deck_only_opt = twin_cmd->add_flag("--deck-only", twin_deck_only, "with --engine liggghts: write the job folder, do not run it");
  auto* wall_time_opt = twin_cmd->add_option("--wall-time", twin_wall_time,
                                             "time limit HH:MM:SS of the job folder's SLURM script (default: from the deck's size)");
  auto* collect_opt = twin_cmd->add_flag("--collect", twin_collect,
                                         "with --engine liggghts: read a job folder that ran elsewhere (e.g. sbatch job.slurm) into --out");
  auto* seed_opt = twin_cmd->add_option("--seed", twin_seed, "bed seed, with --set (non-negative integer)")
                       ->needs(set_opt)->check(CLI::NonNegativeNumber);
  twin_cmd->add_option("--effect", twin_effects, "effect NAME:KEY=VALUE[,KEY=VALUE...], with --set; repeatable")->needs(set_opt);

  std::string diag_config, diag_horizontal, diag_vertical, diag_fusion = "config/fusion.yaml", diag_out;
  bool diag_require = false, diag_plan = false;
  int diag_processes = 1;
  auto* diag_cmd = app.add_subcommand("diagnose", "find the missing effect of the twin, add it, calibrate it");
  diag_cmd->add_option("--config", diag_config, "diagnosis configuration (config/diagnosis/*.yaml)")->required()->check(CLI::ExistingFile);
  diag_cmd->add_option("--horizontal", diag_horizontal, "horizontal (HP + sweep) pass bag")->required()->check(CLI::ExistingFile);
  diag_cmd->add_option("--vertical", diag_vertical, "vertical (VP) pass bag")->check(CLI::ExistingFile);
  diag_cmd->add_option("--fusion", diag_fusion, "fusion configuration of the measured trajectory")->capture_default_str()->check(CLI::ExistingFile);
  diag_cmd->add_option("--out", diag_out, "run directory")->required();
  diag_cmd->add_flag("--require-trajectory", diag_require,
                     "stop when the measured trajectory cannot be trusted (default: leave it out and say so)");
  diag_cmd->add_option("--processes", diag_processes,
                       "DEM evaluations shared among N processes of this machine (default 1; on a cluster: mpirun -np N "
                       "soilbin diagnose ...)")
      ->check(CLI::Range(1, 256));
  diag_cmd->add_flag("--plan", diag_plan,
                     "print the runs it will make and the detectable amplitudes (from --out's earlier evaluations), "
                     "without a DEM step");

  std::string cmp_bag, cmp_twin, cmp_config = "config/compare.yaml", cmp_fusion = "config/fusion.yaml";
  bool cmp_require = false;
  auto* cmp_cmd = app.add_subcommand("compare", "the paper's metrics of a twin run against a recorded pass");
  cmp_cmd->add_option("bag", cmp_bag, "recorded pass bag")->required()->check(CLI::ExistingFile);
  cmp_cmd->add_option("--twin", cmp_twin, "twin run record (YAML)")->required()->check(CLI::ExistingFile);
  cmp_cmd->add_option("--config", cmp_config, "comparison configuration")->capture_default_str()->check(CLI::ExistingFile);
  cmp_cmd->add_option("--fusion", cmp_fusion, "fusion configuration of the measured trajectory")->capture_default_str()->check(CLI::ExistingFile);
  cmp_cmd->add_flag("--require-trajectory", cmp_require,
                    "stop when the measured trajectory cannot be trusted (default: leave it out and say so)");

  auto* report_cmd = app.add_subcommand("report", "the HTML report of a diagnosis run directory (RUN_DIR [--out DIR])");
  report_cmd->allow_extras();
  report_cmd->prefix_command();

  CLI11_PARSE(app, argc, argv);
  const std::string cmd = app.get_subcommands().front()->get_name();
  try {
    if (cmd == "summary") return summary(summary_bags, summary_truth);
    if (cmd == "fuse") return fuse(fuse_bag, fuse_config, fuse_truth, fuse_end);
    if (cmd == "report") {
      // The report is a Python (matplotlib) program: hand over to it, same arguments.
      std::vector<std::string> rest = report_cmd->remaining();
      std::vector<char*> args = {const_cast<char*>("/usr/bin/python3"), const_cast<char*>(SOILBIN_REPORT_SCRIPT)};
      for (auto& a : rest) args.push_back(a.data());
      args.push_back(nullptr);
      execv(args[0], args.data());
      std::cerr << "soilbin report: cannot run /usr/bin/python3 " << SOILBIN_REPORT_SCRIPT << ": " << std::strerror(errno) << "\n";
      return 1;
    }
    if (cmd == "twin") {
      if (twin_engine == "liggghts") {
        if (twin_scenario.empty()) throw std::runtime_error("twin --engine liggghts: give --scenario TWIN.yaml (pass sets are not mapped yet)");
        if (twin_job_dir.empty()) throw std::runtime_error("twin --engine liggghts: give --job-dir DIR");
        if (twin_collect && (*deck_only_opt || *ranks_opt || *wall_time_opt))
          throw std::runtime_error("twin --engine liggghts --collect reads a finished job folder: --deck-only, --ranks and "
                                   "--wall-time go with writing one");
        int64_t wall_time_s = 0;
        if (*wall_time_opt) {
          try {
            wall_time_s = soilbin_twin::twin::parseWallTime(twin_wall_time);
          } catch (const std::exception& e) {
            throw std::runtime_error(std::string("--wall-time: ") + e.what());
          }
        }
        if (!twin_deck_only && twin_out.empty()) throw std::runtime_error("twin --engine liggghts: give --out RUN.yaml (or --deck-only)");
        if (!twin_deck_only) checkOutputFile(twin_out);
        return twinLiggghtsCommand(twin_bag, twin_scenario, twin_job_dir, twin_ranks, wall_time_s, twin_deck_only, twin_collect, twin_bed,
                                   twin_out);
      }
      if (!twin_job_dir.empty() || twin_deck_only || *collect_opt || *wall_time_opt || *bed_opt)
        throw std::runtime_error("twin: --job-dir, --deck-only, --collect, --wall-time and --bed go with --engine liggghts");
      if (twin_out.empty()) throw std::runtime_error("twin: --out RUN.yaml is required");
      checkOutputFile(twin_out);
      if (twin_set.empty()) {
        if (twin_scenario.empty()) throw std::runtime_error("twin: give --scenario TWIN.yaml or --set SET.yaml");
        return twinCommand(twin_bag, twin_scenario, twin_out);
      }
      soilbin_twin::twin::TwinModel model;
      if (*seed_opt) model.bed_seed = twin_seed;
      for (const auto& e : twin_effects) model.effects.push_back(soilbin_twin::dem::parseEffectSpec(e));
      soilbin_twin::twin::checkModelStability(model, soilbin_twin::twin::PassSetConfig::loadFile(twin_set));
      return twinSetCommand(twin_bag, twin_vertical, twin_set, twin_out, model);
    }
    if (cmd == "diagnose")
      return diagnoseCommand(diag_config, diag_horizontal, diag_vertical, diag_fusion, diag_out, diag_require, diag_plan,
                             diag_processes, std::vector<std::string>(argv, argv + argc));
    if (cmd == "compare") return compareCommand(cmp_bag, cmp_twin, cmp_config, cmp_fusion, cmp_require);
  } catch (const std::exception& e) {
    std::cerr << "soilbin " << cmd << ": " << e.what() << "\n";
    return 1;
  }
  return 2;
}
