// SPDX-License-Identifier: MIT
// Accuracy of the fusion on real recordings with known motion (issue #3, docs/FUSION.md
// §3, §6). Data: test/data/imu/ (BROAD CC BY 4.0, x-io MIT, AirbrakesV2 MIT; origin, cut and
// licence in test/data/imu/README.md and beside each recording), gzip-compressed, read with zlib.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "fusion_test_data.h"
#include "soilbin_twin/fusion/attitude_math.h"
#include "soilbin_twin/fusion/kinematic_smoother.h"
#include "soilbin_twin/fusion/rest_detector.h"
#include "soilbin_twin/fusion/trajectory_fusion.h"
#include "soilbin_twin/fusion/trajectory_metrics.h"

namespace soilbin_twin::fusion {
namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const double x = p / 100.0 * static_cast<double>(v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(std::floor(x));
  const std::size_t j = std::min(i + 1, v.size() - 1);
  return v[i] + (x - static_cast<double>(i)) * (v[j] - v[i]);
}

// ---------------------------------------------------------------------------------------
// BROAD trial 14 under project-like conditions (docs/FUSION.md §3): resampled to 150 Hz by
// linear interpolation, accelerometer quantised to 1 mg, gyroscope to 125 °/s over 16 bits;
// gyro bias and |g| from the episode's initial rest; initial orientation and both boundary
// velocities from the OMC; orientation from the gyro only inside the window.
//
// Per window, both estimates use the same samples and the same calibration
// (docs/FUSION.md §6, "the same samples with the same rest calibration"):
//  * de-drift: earth-frame acceleration q a - |g| z, q from the OMC orientation at the window
//    start propagated by the gyro minus the rest bias, |g| = |mean accel| of the initial rest;
//    integrated from the OMC start velocity by KinematicSmoother with the OMC end velocity as
//    the one constraint (the stand-in for "velocity is zero at the final rest"), i.e. linear
//    velocity de-drift;
//  * naive: the same acceleration integrated twice from the same start, without the end
//    constraint (gravity removed with the rest-estimated orientation, nothing else).
// Windows: every window of the given length whose start lies on a 0.1 s grid through the
// motion phase of each episode (about 230 per episode for 2 s), not a random draw: with 20
// random windows per episode the median ratio naive / de-drift moved between 4.5 and 5.9 with
// the seed (4.7 for the seed used before), so a handful of windows could not tell 4.7 from 5.

struct ProjectLikeEpisode {
  std::vector<ImuMeasurement> imu;       // 150 Hz, quantised
  std::vector<Eigen::Vector3d> omc_pos;  // at the same stamps
  std::vector<Eigen::Vector3d> omc_vel;  // central difference over ±h
  std::vector<Eigen::Quaterniond> omc_q;
  double motion_start_s = 0.0, motion_end_s = 0.0;
};

ProjectLikeEpisode resampleEpisode(const testdata::BroadEpisode& e) {
  ProjectLikeEpisode out;
  const double rate = 150.0;
  const double acc_lsb = 1e-3 * testdata::kStandardGravity;
  const double gyr_lsb = 2.0 * 125.0 / 65536.0 * M_PI / 180.0;
  const auto& src = e.imu;
  const double t0 = src.front().time_s, t1 = src.back().time_s;
  std::size_t j = 0;
  auto lerp = [](const auto& a, const auto& b, double u) { return a + u * (b - a); };
  for (double t = t0; t <= t1; t += 1.0 / rate) {
    while (j + 2 < src.size() && src[j + 1].time_s < t) ++j;
    const double u = (t - src[j].time_s) / (src[j + 1].time_s - src[j].time_s);
    ImuMeasurement m;
    m.time_s = t;
    const Eigen::Vector3d a = lerp(src[j].accel_mps2, src[j + 1].accel_mps2, u);
    const Eigen::Vector3d w = lerp(src[j].gyro_radps, src[j + 1].gyro_radps, u);
    m.accel_mps2 = (a / acc_lsb).array().round().matrix() * acc_lsb;
    m.gyro_radps = (w / gyr_lsb).array().round().matrix() * gyr_lsb;
    out.imu.push_back(m);
    out.omc_pos.push_back(lerp(e.omc_position_m[j], e.omc_position_m[j + 1], u));
    out.omc_q.push_back(e.omc_q_ws[j].slerp(u, e.omc_q_ws[j + 1]));
  }
  const std::size_t h = 3;  // ±20 ms at 150 Hz
  out.omc_vel.assign(out.omc_pos.size(), Eigen::Vector3d::Zero());
  for (std::size_t k = h; k + h < out.omc_pos.size(); ++k)
    out.omc_vel[k] = (out.omc_pos[k + h] - out.omc_pos[k - h]) /
                     (out.imu[k + h].time_s - out.imu[k - h].time_s);
  // Motion phase from the library's own rest detector: end of the first rest to the start
  // of the last one.
  RestDetector det(RestDetectorConfig{}, 9.80665);
  const auto rests = det.detect(out.imu);
  if (rests.size() >= 2) {
    out.motion_start_s = rests.front().end_s;
    out.motion_end_s = rests.back().start_s;
  }
  return out;
}

struct WindowStats {
  std::vector<double> end_error_m, naive_error_m, path_m;
};

WindowStats broadWindows(double length_s, double start_step_s = 0.1) {
  WindowStats st;
  for (int ep = 1; ep <= 4; ++ep) {
    const auto e = resampleEpisode(testdata::loadBroadEpisode(ep));
    EXPECT_GT(e.motion_end_s - e.motion_start_s, 15.0) << "episode " << ep;
    // Calibration from the initial rest (detector, as the fusion does).
    RestDetector det(RestDetectorConfig{}, 9.80665);
    const auto r0 = det.detect(e.imu).front();
    Eigen::Vector3d bias = Eigen::Vector3d::Zero(), acc = Eigen::Vector3d::Zero();
    for (std::size_t k = r0.begin; k < r0.end; ++k) {
      bias += e.imu[k].gyro_radps;
      acc += e.imu[k].accel_mps2;
    }
    bias /= static_cast<double>(r0.size());
    const double g = (acc / static_cast<double>(r0.size())).norm();
    const double t_first = e.imu.front().time_s;
    const int windows =
        static_cast<int>(std::floor((e.motion_end_s - length_s - e.motion_start_s) / start_step_s));
    for (int w = 0; w < windows; ++w) {
      const double ts = e.motion_start_s + w * start_step_s;
      const std::size_t i0 = static_cast<std::size_t>(std::lround((ts - t_first) * 150.0));
      const std::size_t i1 = i0 + static_cast<std::size_t>(std::lround(length_s * 150.0));
      std::vector<ImuMeasurement> win(e.imu.begin() + i0, e.imu.begin() + i1 + 1);
      const auto q = integrateGyro(win, std::vector<Eigen::Vector3d>(win.size(), bias), e.omc_q[i0]);
      std::vector<double> t;
      std::vector<Eigen::Vector3d> a;
      for (std::size_t k = 0; k < win.size(); ++k) {
        t.push_back(win[k].time_s);
        a.push_back(q[k] * win[k].accel_mps2 - g * Eigen::Vector3d::UnitZ());
      }
      const KinematicSmoother sm{SmootherConfig{}};
      const Eigen::Vector3d v0 = e.omc_vel[i0], v1 = e.omc_vel[i1];
      const KinematicConstraint end_v{KinematicConstraint::Kind::kVelocity, win.size() - 1, v1, 1e-4};
      const auto dedrift = sm.smooth(t, a, Eigen::Vector3d::Zero(), v0, 1e-9, 1e-4, {end_v});
      const auto naive = sm.smooth(t, a, Eigen::Vector3d::Zero(), v0, 1e-9, 1e-4, {});
      const Eigen::Vector3d truth = e.omc_pos[i1] - e.omc_pos[i0];
      double path = 0.0;
      for (std::size_t k = i0 + 1; k <= i1; ++k) path += (e.omc_pos[k] - e.omc_pos[k - 1]).norm();
      st.end_error_m.push_back((dedrift.position_m.back() - truth).norm());
      st.naive_error_m.push_back((naive.position_m.back() - truth).norm());
      st.path_m.push_back(path);
    }
  }
  return st;
}

void report(const char* name, const WindowStats& st) {
  std::printf("%s: %zu windows, OMC path median %.3f m; end error median %.1f mm, p90 %.1f mm; "
              "naive median %.1f mm (ratio %.1f)\n",
              name, st.end_error_m.size(), median(st.path_m), 1e3 * median(st.end_error_m),
              1e3 * percentile(st.end_error_m, 90), 1e3 * median(st.naive_error_m),
              median(st.naive_error_m) / median(st.end_error_m));
}

TEST(FusionBroad, TwoSecondWindowsMedianEndErrorBelow20mmAnd5xBetterThanNaive) {
  const auto st = broadWindows(2.0);
  report("BROAD 2 s", st);
  // Reached: 936 windows, median 13.4 mm, naive 72.5 mm (ratio 5.4).
  EXPECT_GT(st.end_error_m.size(), 800u);
  EXPECT_LE(median(st.end_error_m), 0.020);
  EXPECT_GE(median(st.naive_error_m), 5.0 * median(st.end_error_m));
}

TEST(FusionBroad, ThreeSecondWindowsMedianEndErrorBelow35mmAnd5xBetterThanNaive) {
  const auto st = broadWindows(3.0);
  report("BROAD 3 s", st);
  // Reached: 896 windows, median 28.9 mm, naive 157.7 mm (ratio 5.5).
  EXPECT_GT(st.end_error_m.size(), 800u);
  EXPECT_LE(median(st.end_error_m), 0.035);
  EXPECT_GE(median(st.naive_error_m), 5.0 * median(st.end_error_m));
}

// ---------------------------------------------------------------------------------------
// Whole recordings through TrajectoryFusion.

/// Detector settings for a foot (x-io short_walk.csv): a foot flat in stance still rolls, so
/// the gyro and accelerometer thresholds are far laxer than for the buried sensor. The gyro
/// bias comes from the truly still samples of the long rests (calibration_gyro_threshold_radps
/// left at its 3 °/s default); the tilt is one smooth fit (TiltCorrection::kFit) through the
/// two long rests (>= min_level_rest_s, 0.05°) and the 0.2-0.4 s stances (1° each: the foot
/// rolls at 8-15 °/s during them), instead of re-levelling at each stance.
FusionConfig walkConfig() {
  FusionConfig c;
  c.input.accel_range_mps2 = 16.0 * testdata::kStandardGravity;  // NGIMU ±16 g
  c.input.gyro_range_radps = 2000.0 * M_PI / 180.0;             // ±2000 °/s
  c.rest.gyro_threshold_radps = 1.2;
  c.rest.accel_std_threshold_mps2 = 1.5;
  c.rest.accel_magnitude_tolerance_mps2 = 1.5;
  c.rest.window_s = 0.1;
  c.rest.min_rest_s = 0.1;
  c.rest.margin_s = 0.04;
  c.rest.max_entry_speed_mps = 0.5;
  c.rest.accel_deviation_threshold_mps2 = 100.0;  // no onset trim: a stance is not still
  c.rest.gyro_deviation_threshold_radps = 100.0;
  c.attitude.min_level_rest_s = 1.0;
  c.attitude.tilt_correction = TiltCorrection::kFit;
  c.max_motion_s = 30.0;
  return c;
}

TEST(FusionXioWalk, LoopClosureAndFarBetterThanNaive) {
  const auto samples = testdata::loadXioCsv("xio_gait_tracking/short_walk.csv.gz");
  const auto cfg = walkConfig();
  const FusionResult r = TrajectoryFusion::fuse(samples, cfg);
  ComputeOptions naive_opt;
  naive_opt.use_rest_constraints = false;
  const FusionResult naive = TrajectoryFusion::fuse(samples, cfg, naive_opt);
  const double path = pathLength(r.positions());
  const double closure = r.displacement().norm();
  std::printf("x-io short_walk: %zu rests, path %.2f m, closure %.1f mm (%.2f %%), naive %.2f m\n",
              r.rests.size(), path, 1e3 * closure, 100.0 * closure / path,
              naive.displacement().norm());
  EXPECT_EQ(r.quality(), FusionQuality::kGood) << r.flags;
  EXPECT_TRUE(r.has(kDuplicateStamps));  // 205 repeated rows in the file
  EXPECT_GE(r.rests.size(), 15u);        // 16 strides end in a stance
  EXPECT_NEAR(path, 24.0, 1.5);
  // Issue #3 asks <= 100 mm (x-io 82 mm with the accelerometer in the attitude while moving).
  // Reached: 57.3 mm (-12.1, -5.8, +55.7 mm) with TiltCorrection::kFit, degree 2. Before it
  // (per-rest levelling, no stance levelling, bias over the whole quiet runs with foot motion)
  // it was 106.9 mm; full levelling at every stance gives +340 mm of height, gyro-only with
  // the still-sample bias +281 mm, a linear fit (degree 1) 178 mm. The quadratic term is the
  // tilt of a gyro bias that changes in time: at rest the bias moves by 0.4 °/s over the first
  // 13 s and is different again at the end. Neighbouring settings (closure in mm):
  // short_rest_tilt_std 0.25/0.5/2/4° 66.8/59.2/56.8/56.6; long_rest_tilt_std 0.01/0.1/0.2°
  // 56.6/59.2/66.8; calibration_gyro_threshold 2.5/3.5/4/5 °/s 90.5/39.5/36.5/33.2 (2 °/s:
  // 141); gyro_threshold 0.9-1.5 rad/s 52-64; margin 0.03/0.05 s 66.9/53.9; accel_std
  // 1.0-2.0 m/s² 52-69; window 0.08/0.12 s 71.6/53.8. Not robust to the model degree:
  // 3 gives 123 mm, 4 gives 319 mm (the 15 stance tilts, 1° noise each, cannot carry more
  // terms). Tried before and failed: tilt-error states in the smoother, re-levelling at
  // foot-flat instants, looser stance updates or updates on the stillest samples only,
  // acceleration-dependent process noise, a coning term; here also: a per-stance soft
  // re-level (1 - exp(-d / tau), tau 0.1-10 s: 187-365 mm), gyro bias from windows of the
  // rests next to the walk (265-500 mm), a stance lever arm (v = w x r) and body-frame
  // accelerometer bias, scale or gyro-accelerometer delay fitted to the stance-to-stance
  // velocity drift (all worse).
  EXPECT_LE(closure, 0.100);
  EXPECT_GE(naive.displacement().norm(), 5.0 * closure);
}

TEST(FusionBroad, FullEpisodesAreFlaggedLongMotionAndStayFinite) {
  // 20-30 s of vigorous hand motion between rests, far beyond the few seconds the method is
  // meant for (docs/FUSION.md §3): the result must say so (kLongMotion), not crash or hide it.
  for (int ep = 1; ep <= 4; ++ep) {
    const auto e = testdata::loadBroadEpisode(ep);
    FusionConfig cfg;
    cfg.input.accel_range_mps2 = 16.0 * testdata::kStandardGravity;
    cfg.input.gyro_range_radps = 2000.0 * M_PI / 180.0;
    const FusionResult r = TrajectoryFusion::fuse(e.imu, cfg);
    const Eigen::Vector3d truth = e.omc_position_m.back() - e.omc_position_m.front();
    const double err = (r.displacement() - truth).norm();
    std::printf("BROAD episode %d: %zu rests, longest motion %.1f s, closure error %.2f m, flags %s\n",
                ep, r.rests.size(), r.motions.empty() ? 0.0 : r.motions.front().duration(), err,
                r.notes.empty() ? "-" : r.notes.front().c_str());
    EXPECT_TRUE(r.has(kLongMotion)) << "episode " << ep;
    EXPECT_EQ(r.quality(), FusionQuality::kDegraded) << "episode " << ep;
    EXPECT_FALSE(r.has(kNoFinalRest)) << "episode " << ep;
    // Reached 0.15-0.48 m over 8.4-10.8 m of path thanks to the per-rest bias and the tilt
    // spread from the final rest (gyro-only with a start-rest bias gives metres here).
    EXPECT_LT(err, 1.0) << "episode " << ep;
    EXPECT_LT(r.points.back().velocity_mps.norm(), 1e-3);
  }
}

void airbrakesClosure(const char* file) {
  const auto samples = testdata::loadAirbrakesCsv(std::string("airbrakes/") + file + ".gz");
  FusionConfig cfg;  // project defaults
  cfg.input.accel_range_mps2 = 0.0;  // full scale of the logged IMU unknown: driver flags only
  cfg.input.gyro_range_radps = 0.0;
  const FusionResult r = TrajectoryFusion::fuse(samples, cfg);
  ComputeOptions naive_opt;
  naive_opt.use_rest_constraints = false;
  const FusionResult naive = TrajectoryFusion::fuse(samples, cfg, naive_opt);
  double lift = 0.0;
  for (const auto& p : r.points) lift = std::max(lift, p.position_m.z() - r.points[0].position_m.z());
  const double closure = r.displacement().norm();
  std::printf("AirbrakesV2 %s: rests %zu, motion %.2f s, lift %.3f m, path %.3f m, closure %.1f mm,"
              " naive %.1f mm\n", file, r.rests.size(), r.motions.at(0).duration(), lift,
              pathLength(r.positions()), 1e3 * closure, 1e3 * naive.displacement().norm());
  ASSERT_EQ(r.rests.size(), 2u);
  EXPECT_FALSE(r.has(kNoFinalRest));
  EXPECT_NEAR(r.motions[0].duration(), 1.6, 0.25);
  EXPECT_NEAR(lift, 0.3, 0.08);  // "about 0.3 m" (README)
  EXPECT_LE(closure, 0.040);
}

TEST(FusionAirbrakes, ZplusClosureBelow40mm) { airbrakesClosure("zplus.csv"); }
TEST(FusionAirbrakes, ZminusClosureBelow40mm) { airbrakesClosure("zminus.csv"); }

TEST(FusionXioSensorData, JitteryStampsGyroAttitudePredictsFinalRestGravity) {
  // 100 Hz with dt from 7.6 to 30 ms and hand rotations up to 365 °/s, rests at both ends.
  const auto samples = testdata::loadXioCsv("xio_fusion/sensor_data.csv.gz");
  FusionConfig cfg;
  cfg.input.accel_range_mps2 = 0.0;
  cfg.input.gyro_range_radps = 2000.0 * M_PI / 180.0;
  cfg.max_motion_s = 200.0;
  cfg.attitude.tilt_correction = TiltCorrection::kNone;  // measure the gyro-only tilt
  cfg.attitude.gyro_bias = GyroBiasModel::kInitialRest;
  const FusionResult r = TrajectoryFusion::fuse(samples, cfg);
  ASSERT_GE(r.rests.size(), 2u);
  EXPECT_LT(r.rests.front().start_s, 0.5);
  EXPECT_GT(r.rests.front().duration(), 8.0);  // ~10 s at the start
  EXPECT_GT(r.rests.back().duration(), 15.0);   // ~35 s at the end (quiet part)
  EXPECT_GT(r.input.max_step_s, 0.025);
  // |g| absorbs the 0.6 % scale error of this accelerometer (0.993-0.994 g at rest).
  EXPECT_NEAR(r.gravity_mps2 / testdata::kStandardGravity, 0.9935, 0.002);
  // Gyro bias at rest about 0.2 °/s or less on every axis.
  EXPECT_LT(r.gyro_bias_radps.norm(), 0.5 * M_PI / 180.0);
  // Gravity predicted by the gyro-only attitude vs measured at the final rest, after about
  // 50 s of hand rotation with irregular steps: a per-sample dt error or a bias error would
  // tilt it by degrees.
  const double tilt_deg = 180.0 / M_PI * r.rest_tilt_rad.back();
  std::printf("x-io sensor_data: %zu rests, gyro-only tilt at the final rest %.2f deg, |g| %.4f\n",
              r.rests.size(), tilt_deg, r.gravity_mps2);
  EXPECT_LT(tilt_deg, 3.0);
  // Velocity is zero again at the final rest and the path stays finite.
  EXPECT_LT(r.points.back().velocity_mps.norm(), 1e-3);
  for (const auto& p : r.points) ASSERT_TRUE(p.position_m.allFinite());
}

}  // namespace
}  // namespace soilbin_twin::fusion
