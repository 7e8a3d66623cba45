// SPDX-License-Identifier: MIT
// Analytic and robustness checks of the fusion building blocks on exact synthetic data.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "soilbin_twin/fusion/attitude_math.h"
#include "soilbin_twin/fusion/kinematic_smoother.h"
#include "soilbin_twin/fusion/rest_detector.h"
#include "soilbin_twin/fusion/sample_buffer.h"
#include "soilbin_twin/fusion/trajectory_fusion.h"
#include "soilbin_twin/fusion/trajectory_metrics.h"
#include "synthetic_pass.h"

namespace soilbin_twin::fusion {
namespace {

constexpr double kG = 9.80665;

FusionConfig exactConfig() {
  FusionConfig c;
  c.frame.initial_position_m.setZero();
  return c;
}

std::vector<ImuMeasurement> stationary(double duration_s, double rate_hz,
                                       const Eigen::Quaterniond& q_ws) {
  std::vector<ImuMeasurement> s;
  for (double t = 0.0; t <= duration_s; t += 1.0 / rate_hz) {
    ImuMeasurement m;
    m.time_s = t;
    m.accel_mps2 = q_ws.conjugate() * Eigen::Vector3d(0, 0, kG);
    s.push_back(m);
  }
  return s;
}

// ---------------------------------------------------------------- attitude
TEST(FusionAttitude, RotationVectorRoundTrip) {
  for (const Eigen::Vector3d& r : {Eigen::Vector3d(0.3, -0.2, 1.1), Eigen::Vector3d(1e-14, 0, 0),
                                  Eigen::Vector3d(0, 3.0, 0)}) {
    const Eigen::Vector3d back = rotationVectorFromQuaternion(quaternionFromRotationVector(r));
    EXPECT_LT((back - r).norm(), 1e-12) << r.transpose();
  }
}

TEST(FusionAttitude, StationaryTiltedSensorGivesItsAttitude) {
  // A sensor pitched 25° and rolled -10°: the alignment must put gravity on +z and keep the
  // sensor x axis in the x-z plane (heading reference).
  const Eigen::Quaterniond q = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ())) *
                               Eigen::Quaterniond(Eigen::AngleAxisd(0.436, Eigen::Vector3d::UnitY())) *
                               Eigen::Quaterniond(Eigen::AngleAxisd(-0.175, Eigen::Vector3d::UnitX()));
  const Eigen::Vector3d f = q.conjugate() * Eigen::Vector3d(0, 0, kG);
  const Eigen::Quaterniond a = alignToGravity(f, 0.0);
  EXPECT_LT((a * f - Eigen::Vector3d(0, 0, kG)).norm(), 1e-9);
  EXPECT_NEAR((a * Eigen::Vector3d::UnitX()).y(), 0.0, 1e-12);
  // Same tilt as the truth: the two differ by a pure heading rotation.
  const Eigen::Quaterniond d = a * q.conjugate();
  EXPECT_LT((d * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitZ()).norm(), 1e-9);
  EXPECT_THROW(alignToGravity(Eigen::Vector3d::Zero(), 0.0), std::invalid_argument);
}

TEST(FusionAttitude, ConstantRateWithIrregularStepsMatchesClosedForm) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> dt(0.002, 0.02);
  const Eigen::Vector3d w(0.4, -0.9, 1.3), bias(0.01, -0.02, 0.005);
  std::vector<ImuMeasurement> s;
  double t = 0.0;
  for (int k = 0; k < 500; ++k, t += dt(rng)) {
    ImuMeasurement m;
    m.time_s = t;
    m.gyro_radps = w + bias;
    s.push_back(m);
  }
  const auto q = integrateGyro(s, std::vector<Eigen::Vector3d>(s.size(), bias),
                               Eigen::Quaterniond::Identity());
  const Eigen::Quaterniond expected = quaternionFromRotationVector(w * s.back().time_s);
  EXPECT_LT(q.back().angularDistance(expected), 1e-9);
}

// ---------------------------------------------------------------- smoother
TEST(FusionSmoother, ConstantAccelBiasVanishesExactlyUnderDeDrift) {
  // Rest 1 s, a 2 s minimum-jerk move of 0.8 m, rest 1 s; the measured acceleration carries a
  // constant bias of 0.05 m/s². Zero-velocity updates at both rests remove it exactly.
  const double rate = 150.0;
  std::vector<double> t;
  std::vector<Eigen::Vector3d> a_meas, p_true;
  std::vector<KinematicConstraint> cons;
  const Eigen::Vector3d bias(0.05, -0.03, 0.02), d(0.8, 0.05, 0.1);
  for (int k = 0; k <= 600; ++k) {
    const double tk = k / rate, u = std::clamp(tk - 1.0, 0.0, 2.0) / 2.0;
    t.push_back(tk);
    const double acc = (60 * u - 180 * u * u + 120 * u * u * u) / 4.0;
    const bool moving = u > 0.0 && u < 1.0;
    a_meas.push_back(d * acc + (moving ? bias : Eigen::Vector3d::Zero()));
    p_true.push_back(d * (u * u * u * (10 - 15 * u + 6 * u * u)));
    if (!moving) cons.push_back({KinematicConstraint::Kind::kVelocity, std::size_t(k), {0, 0, 0}, 1e-6});
  }
  const KinematicSmoother sm{SmootherConfig{}};
  const auto naive = sm.smooth(t, a_meas, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 1e-9,
                               1e-6, {cons.begin(), cons.begin() + 151});
  const auto tr = sm.smooth(t, a_meas, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 1e-9,
                            1e-6, cons);
  // Naive: ½ b T² = 0.1 m during the move plus b T · 1 s = 0.1 m in the final rest, on x.
  EXPECT_NEAR((naive.position_m.back() - p_true.back()).x(), 0.5 * 0.05 * 4.0 + 0.05 * 2.0, 2e-3);
  // De-drifted: a constant bias gives a velocity error b t, removed exactly by the ramp; what is
  // left is the trapezoidal discretisation of the true motion (micrometres).
  EXPECT_LT((tr.position_m.back() - p_true.back()).norm(), 1e-4);
  for (std::size_t k = 0; k < t.size(); ++k) EXPECT_LT((tr.position_m[k] - p_true[k]).norm(), 1e-3);
  EXPECT_LT(tr.velocity_mps.back().norm(), 1e-5);
  // Reported uncertainty: largest mid-motion, small at the ends.
  EXPECT_GT(tr.position_std_m[300], 10.0 * tr.position_std_m[100]);
}

TEST(FusionSmoother, KnownEndPositionIsMet) {
  std::vector<double> t;
  std::vector<Eigen::Vector3d> a;
  for (int k = 0; k <= 300; ++k) {
    t.push_back(k / 150.0);
    a.push_back(Eigen::Vector3d(0.3 * std::sin(k / 20.0), 0.1, -0.05));
  }
  const Eigen::Vector3d target(0.7, -0.2, 0.05);
  std::vector<KinematicConstraint> cons{
      {KinematicConstraint::Kind::kVelocity, 300, Eigen::Vector3d::Zero(), 1e-5},
      {KinematicConstraint::Kind::kPosition, 300, target, 1e-6}};
  const auto tr = KinematicSmoother{SmootherConfig{}}.smooth(
      t, a, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 1e-9, 1e-5, cons);
  EXPECT_LT((tr.position_m.back() - target).norm(), 1e-5);
  EXPECT_LT(tr.velocity_mps.back().norm(), 1e-4);
  EXPECT_LT(tr.position_m.front().norm(), 1e-7);
}

TEST(FusionSmoother, RejectsInconsistentInput) {
  const KinematicSmoother sm{SmootherConfig{}};
  std::vector<double> t{0.0, 0.1, 0.05};
  std::vector<Eigen::Vector3d> a(3, Eigen::Vector3d::Zero());
  EXPECT_THROW(sm.smooth(t, a, {}, {}, 1e-9, 1e-4, {}), std::invalid_argument);
  t = {0.0, 0.1, 0.2};
  EXPECT_THROW(sm.smooth(t, a, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 1e-9, 1e-4,
                         {{KinematicConstraint::Kind::kPosition, 3, {0, 0, 0}, 1e-3}}),
               std::invalid_argument);
  EXPECT_THROW(sm.smooth(t, a, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.0, 1e-4, {}),
               std::invalid_argument);
}

// ---------------------------------------------------------------- rest detector
TEST(FusionRestDetector, FindsRestsAroundAPass) {
  testdata::PassSpec p;
  const auto truth = testdata::generatePass(p);
  const auto imu = testdata::idealImu(truth);
  const RestDetectorConfig rc;
  const auto rests = RestDetector(rc, kG).detect(imu);
  ASSERT_EQ(rests.size(), 2u);
  EXPECT_NEAR(rests[0].start_s, 0.0, 1e-9);
  // The quiet run ends when the motion becomes visible within half a window, then the margin.
  EXPECT_LT(rests[0].end_s, p.rest_before_s);
  EXPECT_GT(rests[0].end_s, p.rest_before_s - 0.5);
  EXPECT_GT(rests[1].start_s, p.rest_before_s + p.motion_s);
  EXPECT_LT(rests[1].start_s, p.rest_before_s + p.motion_s + 0.5);
  EXPECT_NEAR(rests[1].end_s, truth.back().time_s, 1e-9);
}

// ---------------------------------------------------------------- input handling
TEST(FusionSampleBuffer, RejectsSortsMergesAndMarks) {
  InputConfig ic;
  SampleBuffer b(ic);
  ImuMeasurement m;
  m.accel_mps2 = {0, 0, kG};
  auto at = [&](double t, double wx = 0.0) {
    ImuMeasurement x = m;
    x.time_s = t;
    x.gyro_radps.x() = wx;
    return x;
  };
  EXPECT_EQ(b.add(at(0.00)), SampleStatus::kAccepted);
  EXPECT_EQ(b.add(at(0.02)), SampleStatus::kAccepted);
  EXPECT_EQ(b.add(at(0.01)), SampleStatus::kAccepted);  // out of order, sorted back
  EXPECT_EQ(b.add(at(0.02)), SampleStatus::kAccepted);  // exact copy, dropped later
  EXPECT_EQ(b.add(at(0.03, 0.1)), SampleStatus::kAccepted);
  EXPECT_EQ(b.add(at(0.03, 0.2)), SampleStatus::kAccepted);  // shares a stamp, spread
  EXPECT_EQ(b.add(at(0.04, 2.2)), SampleStatus::kAccepted);  // 2.2 rad/s > 98 % of 125 °/s
  ImuMeasurement bad = at(0.05);
  bad.accel_mps2.y() = std::nan("");
  EXPECT_EQ(b.add(bad), SampleStatus::kRejectedNonFinite);
  bad = at(0.05);
  bad.time_s = std::numeric_limits<double>::infinity();
  EXPECT_EQ(b.add(bad), SampleStatus::kRejectedNonFinite);
  EXPECT_EQ(b.add(at(0.05, 500.0)), SampleStatus::kRejectedImplausible);
  EXPECT_EQ(b.add(at(-3.0)), SampleStatus::kRejectedClockJump);
  EXPECT_EQ(b.add(at(0.15)), SampleStatus::kAccepted);  // after a 110 ms gap
  InputStats st;
  const auto s = b.sorted(&st);
  ASSERT_EQ(s.size(), 7u);
  for (std::size_t k = 1; k < s.size(); ++k) EXPECT_GT(s[k].time_s, s[k - 1].time_s);
  EXPECT_NEAR(s[3].time_s, 0.03, 1e-12);
  EXPECT_NEAR(s[4].time_s, 0.035, 1e-12);
  EXPECT_TRUE(s[5].gyro_saturated);
  EXPECT_FALSE(s[4].gyro_saturated);
  EXPECT_EQ(st.received, 12u);
  EXPECT_EQ(st.non_finite, 2u);
  EXPECT_EQ(st.implausible, 1u);
  EXPECT_EQ(st.clock_jumps, 1u);
  EXPECT_EQ(st.out_of_order, 1u);
  EXPECT_EQ(st.duplicates, 1u);
  EXPECT_EQ(st.restamped, 1u);
  EXPECT_EQ(st.gaps, 1u);
  EXPECT_EQ(st.gyro_saturated, 1u);
  EXPECT_NEAR(st.max_step_s, 0.11, 1e-9);
}

// ---------------------------------------------------------------- whole fusion, exact data
TEST(FusionTrajectory, StationarySensorStaysPutWithItsAttitude) {
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 0).normalized()));
  const auto r = TrajectoryFusion::fuse(stationary(5.0, 150.0, q), exactConfig());
  EXPECT_EQ(r.quality(), FusionQuality::kGood);
  EXPECT_EQ(r.rests.size(), 1u);
  EXPECT_TRUE(r.motions.empty());
  EXPECT_LT(r.points.back().position_m.norm(), 1e-9);
  EXPECT_NEAR(r.gravity_mps2, kG, 1e-9);
  const Eigen::Vector3d up = r.points.back().orientation * (q.conjugate() * Eigen::Vector3d::UnitZ());
  EXPECT_LT((up - Eigen::Vector3d::UnitZ()).norm(), 1e-9);
}

TEST(FusionTrajectory, IdealPassIsRecoveredToMillimetres) {
  std::mt19937 rng(7);
  for (int i = 0; i < 5; ++i) {
    const auto spec = testdata::randomPass(rng);
    const auto truth = testdata::generatePass(spec);
    const auto r = TrajectoryFusion::fuse(testdata::idealImu(truth), exactConfig());
    ASSERT_EQ(r.points.size(), truth.size());
    EXPECT_EQ(r.quality(), FusionQuality::kGood) << describeFlags(r.flags).size();
    const auto e = compareTrajectories(r.positions(), testdata::truthInFusionFrame(truth));
    EXPECT_LT(e.end_error_norm_m, 1e-3) << "pass " << i;
    EXPECT_LT(e.rms_m, 1e-3) << "pass " << i;
  }
}

TEST(FusionTrajectory, LiveFeedingInAnyOrderEqualsOffline) {
  const auto truth = testdata::generatePass(testdata::PassSpec{});
  auto imu = testdata::idealImu(truth);
  const auto offline = TrajectoryFusion::fuse(imu, exactConfig());
  TrajectoryFusion live(exactConfig());
  for (std::size_t k = 0; k + 1 < imu.size(); k += 2) {  // pairs swapped on arrival
    live.addSample(imu[k + 1]);
    live.addSample(imu[k]);
  }
  if (imu.size() % 2) live.addSample(imu.back());
  const auto r = live.compute();
  ASSERT_EQ(r.points.size(), offline.points.size());
  EXPECT_TRUE(r.has(kReordered));
  EXPECT_LT((r.points.back().position_m - offline.points.back().position_m).norm(), 1e-12);
}

TEST(FusionTrajectory, ProvisionalResultWhileMovingIsFlaggedUnconstrained) {
  testdata::PassSpec p;
  const auto truth = testdata::generatePass(p);
  auto imu = testdata::idealImu(truth);
  imu.resize(static_cast<std::size_t>((p.rest_before_s + 0.6 * p.motion_s) * p.rate_hz));
  const auto r = TrajectoryFusion::fuse(imu, exactConfig());
  EXPECT_TRUE(r.has(kNoFinalRest));
  EXPECT_EQ(r.quality(), FusionQuality::kUnconstrained);
  // Dead reckoning so far is still exact on ideal data.
  const auto tf = testdata::truthInFusionFrame(truth);
  EXPECT_LT((r.points.back().position_m - tf[imu.size() - 1]).norm(), 2e-3);
}

/// A 0.6 s rest, a 0.24 s twitch (1 mm, a 0.05 rad wobble, slow onset), a 1.0 s rest, then a
/// pass (2.5 s drag, 2 s rest), with a constant gyro bias and white gyro noise (BNO055-like,
/// 0.17 °/s per sample at 150 Hz).
std::vector<ImuMeasurement> twitchThenPass(const Eigen::Vector3d& bias_radps, std::vector<testdata::TruthSample>* pass) {
  testdata::PassSpec twitch;
  twitch.rest_before_s = 0.6;
  twitch.motion_s = 0.24;
  twitch.rest_after_s = 0.0;
  twitch.displacement_m = {0.001, 0.0, 0.0};
  twitch.lift_peak_m = 0.0;
  twitch.turn_rad = 0.0;
  twitch.wobble_rad = 0.05;
  testdata::PassSpec main;
  main.rest_before_s = 1.0;
  auto imu = testdata::idealImu(testdata::generatePass(twitch));
  *pass = testdata::generatePass(main);
  const double t0 = imu.back().time_s + 1.0 / 150.0;
  for (auto m : testdata::idealImu(*pass)) {
    m.time_s += t0;
    imu.push_back(m);
  }
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 0.003);
  for (auto& m : imu) m.gyro_radps += bias_radps + Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
  return imu;
}

TEST(FusionTrajectory, ATwitchDoesNotCutTheCalibrationRestShort) {
  const Eigen::Vector3d bias(0.004, -0.006, 0.003);  // about 0.25-0.35 °/s per axis
  std::vector<testdata::TruthSample> pass;
  const auto imu = twitchThenPass(bias, &pass);
  FusionConfig pooled = exactConfig(), first_only = exactConfig();
  first_only.rest.min_motion_s = 0.0;  // every motion ends the calibration rest
  const auto r = TrajectoryFusion::fuse(imu, pooled);
  const auto r1 = TrajectoryFusion::fuse(imu, first_only);
  EXPECT_EQ(r.calibration_rests, 2u);
  EXPECT_EQ(r1.calibration_rests, 1u);
  EXPECT_GT(r.calibration_rest_s, 1.3);
  EXPECT_FALSE(r.has(kShortCalibrationRest));
  EXPECT_TRUE(r1.has(kShortCalibrationRest)) << "a 0.6 s calibration rest is below min_calibration_rest_s";
  EXPECT_EQ(r.quality(), FusionQuality::kGood);
  EXPECT_EQ(r1.quality(), FusionQuality::kDegraded);
  const double e_pooled = (r.gyro_bias_radps - bias).norm(), e_first = (r1.gyro_bias_radps - bias).norm();
  std::printf("gyro bias error: pooled rests %.4f deg/s, first rest only %.4f deg/s\n", e_pooled * 180 / M_PI,
              e_first * 180 / M_PI);
  EXPECT_LT(e_pooled, e_first);
  EXPECT_LT(e_pooled, 0.0006);  // 0.034 °/s
  // the pass after the twitch: its displacement as the truth's
  const Eigen::Vector3d truth = testdata::truthInFusionFrame(pass).back();
  EXPECT_LT((r.displacement() - truth).norm(), 0.03 * 0.8);
}

TEST(FusionTrajectory, NoRestIsAClearError) {
  std::vector<ImuMeasurement> s;
  for (int k = 0; k < 600; ++k) {
    ImuMeasurement m;
    m.time_s = k / 150.0;
    m.gyro_radps = {0.0, 0.0, 0.5};  // always turning
    m.accel_mps2 = {0.0, 0.0, kG};
    s.push_back(m);
  }
  try {
    TrajectoryFusion::fuse(s, exactConfig());
    FAIL() << "expected FusionError";
  } catch (const FusionError& e) {
    EXPECT_NE(std::string(e.what()).find("no rest"), std::string::npos) << e.what();
  }
  EXPECT_THROW(TrajectoryFusion::fuse({}, exactConfig()), FusionError);
}

TEST(FusionTrajectory, MotionBeforeTheCalibrationRestIsDroppedAndFlagged) {
  const auto truth = testdata::generatePass(testdata::PassSpec{});
  auto imu = testdata::idealImu(truth);
  std::vector<ImuMeasurement> lead;
  for (int k = 150; k > 0; --k) {  // one second of turning before the recording's rest
    ImuMeasurement m = imu.front();
    m.time_s = -k / 150.0;
    m.gyro_radps = {0.0, 0.0, 0.8};
    lead.push_back(m);
  }
  imu.insert(imu.begin(), lead.begin(), lead.end());
  const auto r = TrajectoryFusion::fuse(imu, exactConfig());
  EXPECT_TRUE(r.has(kLeadingMotionDropped));
  EXPECT_GE(r.points.front().time_s, -0.05);
  EXPECT_LT((r.displacement() - testdata::truthInFusionFrame(truth).back()).norm(), 2e-3);
}

TEST(FusionTrajectory, GapsNanAndSaturationInMotionAreFlagged) {
  testdata::PassSpec p;
  const auto truth = testdata::generatePass(p);
  auto imu = testdata::idealImu(truth);
  const std::size_t mid = static_cast<std::size_t>((p.rest_before_s + 0.5 * p.motion_s) * p.rate_hz);
  imu[mid - 40].accel_mps2.x() = std::nan("");  // one NaN sample
  imu[mid - 20].gyro_saturated = true;           // the driver saw full scale
  imu.erase(imu.begin() + mid, imu.begin() + mid + 12);  // an 80 ms gap
  const auto r = TrajectoryFusion::fuse(imu, exactConfig());
  EXPECT_TRUE(r.has(kGapInMotion));
  EXPECT_TRUE(r.has(kInvalidSamplesDropped));
  EXPECT_TRUE(r.has(kGyroSaturated));
  EXPECT_EQ(r.quality(), FusionQuality::kDegraded);
  EXPECT_FALSE(r.notes.empty());
  // Bridged linearly: still within a few centimetres on this smooth motion.
  const auto tf = testdata::truthInFusionFrame(truth);
  EXPECT_LT((r.points.back().position_m - tf.back()).norm(), 0.03);
}

TEST(FusionTrajectory, SlowSteadyDragIsNotTakenForRest) {
  // Accelerate for 0.5 s to 0.3 m/s, glide 1.5 s at constant velocity (the accelerometer is as
  // quiet as at rest), decelerate 0.5 s, rest. A plain quiet detector would put a zero-velocity
  // update in the glide and lose 0.45 m.
  std::vector<ImuMeasurement> s;
  const double rate = 150.0;
  for (int k = 0; k <= static_cast<int>(8.0 * rate); ++k) {
    const double t = k / rate;
    double a = 0.0;
    if (t > 2.0 && t <= 2.5) a = 0.6;
    if (t > 4.0 && t <= 4.5) a = -0.6;
    ImuMeasurement m;
    m.time_s = t;
    m.accel_mps2 = {a, 0.0, kG};
    s.push_back(m);
  }
  const auto r = TrajectoryFusion::fuse(s, exactConfig());
  EXPECT_TRUE(r.has(kQuietMotionKept));
  EXPECT_EQ(r.rests.size(), 2u);
  // Two 0.5 s ramps (0.075 m each) + 1.5 s glide at 0.3 m/s (0.45 m) = 0.6 m.
  EXPECT_NEAR(r.displacement().x(), 0.6, 0.01);
}

TEST(FusionTrajectory, KnownEndPositionIsMetAndNaiveIsFlagged) {
  const auto truth = testdata::generatePass(testdata::PassSpec{});
  auto imu = testdata::idealImu(truth);
  for (auto& m : imu) m.accel_mps2 += Eigen::Vector3d(0.02, -0.01, 0.0);  // a bias to absorb
  const Eigen::Vector3d end = testdata::truthInFusionFrame(truth).back() + Eigen::Vector3d(0, 0, 0.01);
  ComputeOptions o;
  o.end_position_m = end;
  const auto r = TrajectoryFusion::fuse(imu, exactConfig(), o);
  EXPECT_TRUE(r.has(kEndPositionApplied));
  EXPECT_LT((r.points.back().position_m - end).norm(), 1e-4);
  o = ComputeOptions{};
  o.use_rest_constraints = false;
  const auto naive = TrajectoryFusion::fuse(imu, exactConfig(), o);
  EXPECT_TRUE(naive.has(kUnconstrained));
  EXPECT_EQ(naive.quality(), FusionQuality::kUnconstrained);
}

TEST(FusionTrajectory, OptionalMagnetometerSetsHeading) {
  // Sensor tilted and turned 70° from north; field 48 µT, 60° inclination, in ENU.
  const Eigen::Quaterniond q = Eigen::Quaterniond(Eigen::AngleAxisd(1.2, Eigen::Vector3d::UnitZ())) *
                               Eigen::Quaterniond(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX()));
  const Eigen::Vector3d field_enu(0.0, 48e-6 * std::cos(1.047), -48e-6 * std::sin(1.047));
  auto s = stationary(3.0, 150.0, q);
  for (auto& m : s) {
    m.mag_tesla = q.conjugate() * field_enu;
    m.mag_valid = true;
  }
  FusionConfig c = exactConfig();
  c.attitude.use_magnetometer = true;
  const auto r = TrajectoryFusion::fuse(s, c);
  EXPECT_FALSE(r.has(kNoMagneticHeading));
  // The fused attitude equals the truth (same heading), not just the same tilt.
  EXPECT_LT(r.points.back().orientation.angularDistance(q), 1e-6);
  // Off by default, and flagged when asked for without a field.
  for (auto& m : s) m.mag_valid = false;
  EXPECT_TRUE(TrajectoryFusion::fuse(s, c).has(kNoMagneticHeading));
}

// ---------------------------------------------------------------- metrics
TEST(FusionMetrics, PathLengthAndPaperMetric) {
  const std::vector<Eigen::Vector3d> measured{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}};
  EXPECT_DOUBLE_EQ(pathLength(measured), 2.0);
  // Every simulated point 0.02 m beside the path: 0.02 / 2 m = 1 %.
  const std::vector<Eigen::Vector3d> sim{{0.5, 0.02, 0}, {0.98, 0.5, 0}, {0.2, 0, 0.02}};
  EXPECT_NEAR(meanPathDeviationPercent(sim, measured), 1.0, 1e-12);
  EXPECT_NEAR(meanPathDeviationPercent(measured, measured), 0.0, 1e-15);
  EXPECT_NEAR(distanceToPath({2, 2, 0}, measured), std::sqrt(2.0), 1e-12);
  EXPECT_THROW(meanPathDeviationPercent(sim, {}), std::invalid_argument);
  EXPECT_THROW(meanPathDeviationPercent(sim, {{1, 1, 1}}), std::invalid_argument);
}

TEST(FusionMetrics, EndAndPerAxisErrors) {
  const std::vector<Eigen::Vector3d> truth{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  const std::vector<Eigen::Vector3d> est{{0, 0, 0}, {1, 0.03, 0}, {2.04, 0, -0.03}};
  const auto e = compareTrajectories(est, truth);
  EXPECT_NEAR(e.end_error_norm_m, 0.05, 1e-12);
  EXPECT_NEAR(e.end_error_percent, 2.5, 1e-10);
  EXPECT_NEAR(e.rms_axis_m.x(), 0.04 / std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(e.rms_axis_m.y(), 0.03 / std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(e.max_abs_axis_m.z(), 0.03, 1e-12);
  EXPECT_THROW(compareTrajectories(est, {{0, 0, 0}}), std::invalid_argument);
}

}  // namespace
}  // namespace soilbin_twin::fusion
