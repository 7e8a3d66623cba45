// SPDX-License-Identifier: MIT
#include "soilbin_twin/fusion/trajectory_fusion.h"

#include <Eigen/QR>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "soilbin_twin/fusion/attitude_math.h"
#include "soilbin_twin/fusion/kinematic_smoother.h"

namespace soilbin_twin::fusion {
namespace {

std::string fmt(double v, int precision = 3) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(precision);
  s << v;
  return s.str();
}

/// Mean of `value(k)` over the samples of the intervals `rs` that are still by the calibration
/// criterion (`still`); over all their samples when fewer than 10 are.
template <typename Value>
Eigen::Vector3d meanOverRests(const std::vector<bool>& still, const std::vector<SampleInterval>& rs,
                              Value value) {
  Eigen::Vector3d m = Eigen::Vector3d::Zero(), all = Eigen::Vector3d::Zero();
  std::size_t count = 0, total = 0;
  for (const auto& r : rs)
    for (std::size_t k = r.begin; k < r.end; ++k) {
      const Eigen::Vector3d v = value(k);
      all += v;
      ++total;
      if (still[k]) {
        m += v;
        ++count;
      }
    }
  return count >= 10 ? Eigen::Vector3d(m / static_cast<double>(count))
                     : Eigen::Vector3d(all / static_cast<double>(total));
}

Eigen::Vector3d meanGyro(const std::vector<ImuMeasurement>& s, const std::vector<bool>& still,
                         const std::vector<SampleInterval>& rs) {
  return meanOverRests(still, rs, [&](std::size_t k) { return s[k].gyro_radps; });
}

Eigen::Vector3d meanGyro(const std::vector<ImuMeasurement>& s, const std::vector<bool>& still,
                         const SampleInterval& r) {
  return meanGyro(s, still, std::vector<SampleInterval>{r});
}

Eigen::Vector3d meanAccel(const std::vector<ImuMeasurement>& s, const std::vector<bool>& still,
                          const SampleInterval& r) {
  return meanOverRests(still, {r}, [&](std::size_t k) { return s[k].accel_mps2; });
}

/// Mean specific force of a rest rotated into the world by the attitude `q` (over its still
/// samples, as meanGyro): its direction is the measured up, so levelingCorrection() of it is
/// the tilt correction of that rest.
Eigen::Vector3d meanWorldAccel(const std::vector<ImuMeasurement>& s,
                               const std::vector<Eigen::Quaterniond>& q,
                               const std::vector<bool>& still, const SampleInterval& r) {
  return meanOverRests(still, {r}, [&](std::size_t k) { return Eigen::Vector3d(q[k] * s[k].accel_mps2); });
}

/// Interpolate between two corrections: C0 Exp(u Log(C0⁻¹ C1)), u in [0, 1].
Eigen::Quaterniond blend(const Eigen::Quaterniond& c0, const Eigen::Quaterniond& c1, double u) {
  const Eigen::Vector3d d = rotationVectorFromQuaternion(c0.conjugate() * c1);
  return (c0 * quaternionFromRotationVector(u * d)).normalized();
}

}  // namespace

FusionQuality FusionResult::quality() const {
  if (flags & (kNoFinalRest | kUnconstrained)) return FusionQuality::kUnconstrained;
  if (flags & (kGapInMotion | kAccelSaturated | kGyroSaturated | kInvalidSamplesDropped |
               kClockJumpDropped | kLongMotion | kShortEndRest | kShortCalibrationRest))
    return FusionQuality::kDegraded;
  return FusionQuality::kGood;
}

std::vector<Eigen::Vector3d> FusionResult::positions() const {
  std::vector<Eigen::Vector3d> p;
  p.reserve(points.size());
  for (const auto& pt : points) p.push_back(pt.position_m);
  return p;
}

Eigen::Vector3d FusionResult::displacement() const {
  if (points.empty()) return Eigen::Vector3d::Zero();
  return points.back().position_m - points.front().position_m;
}

std::vector<std::string> describeFlags(uint32_t f) {
  std::vector<std::string> d;
  if (f & kNoFinalRest)
    d.push_back("no final rest: the recording ends moving, end velocity is unconstrained");
  if (f & kGapInMotion) d.push_back("gap in motion: a sample step longer than max_gap_s during a motion");
  if (f & kAccelSaturated) d.push_back("accelerometer saturated during a motion");
  if (f & kGyroSaturated) d.push_back("gyroscope saturated during a motion: attitude suspect");
  if (f & kInvalidSamplesDropped)
    d.push_back("invalid samples were dropped (NaN, infinite, impossible, or held back by the driver as saturated)");
  if (f & kClockJumpDropped) d.push_back("samples with stamps far in the past were dropped");
  if (f & kReordered) d.push_back("out-of-order samples were sorted by stamp");
  if (f & kDuplicateStamps) d.push_back("copies were dropped or samples sharing a stamp were spread in time");
  if (f & kLeadingMotionDropped) d.push_back("samples before the calibration rest were not used");
  if (f & kLongMotion) d.push_back("a motion lasts longer than max_motion_s: error grows fast");
  if (f & kEndPositionApplied) d.push_back("the known end position was imposed");
  if (f & kUnconstrained) d.push_back("naive double integration (no rest constraints)");
  if (f & kQuietMotionKept)
    d.push_back("a quiet run was kept as motion: the speed on entry was too high for a rest");
  if (f & kShortEndRest) d.push_back("the final rest is shorter than pass_end.final_rest_s");
  if (f & kNoMagneticHeading)
    d.push_back("no valid magnetometer field at the calibration rest: heading from the sensor x axis");
  if (f & kShortCalibrationRest)
    d.push_back("the calibration rest is shorter than rest_detector.min_calibration_rest_s: gyro bias suspect");
  return d;
}

TrajectoryFusion::TrajectoryFusion(const FusionConfig& config)
    : config_(config), buffer_(config.input) {
  config_.validateOrThrow("TrajectoryFusion");
}

SampleStatus TrajectoryFusion::addSample(const ImuMeasurement& sample) {
  return buffer_.add(sample);
}

FusionResult TrajectoryFusion::fuse(const std::vector<ImuMeasurement>& samples,
                                    const FusionConfig& config, const ComputeOptions& options) {
  TrajectoryFusion f(config);
  for (const auto& s : samples) f.addSample(s);
  return f.compute(options);
}

FusionResult TrajectoryFusion::compute(const ComputeOptions& options) const {
  FusionResult res;
  const std::vector<ImuMeasurement> all = buffer_.sorted(&res.input);
  uint32_t flags = 0;
  if (res.input.non_finite + res.input.implausible > 0) flags |= kInvalidSamplesDropped;
  if (res.input.clock_jumps > 0) flags |= kClockJumpDropped;
  if (res.input.out_of_order > 0) flags |= kReordered;
  if (res.input.duplicates + res.input.restamped > 0) flags |= kDuplicateStamps;
  if (all.size() < 3)
    throw FusionError("fusion: only " + std::to_string(all.size()) + " usable samples of " +
                      std::to_string(res.input.received) + " received; need a calibration rest");

  // 1. Quiet runs and the calibration rest: the first group of quiet runs that are only
  //    twitches apart (motions shorter than min_motion_s) and last min_initial_rest_s together.
  const RestDetector detector(config_.rest, config_.nominal_gravity_mps2);
  const std::vector<SampleInterval> quiet_all = detector.detect(all);
  std::size_t calib_first = quiet_all.size(), calib_count = 0;  // the group; shrunk in step 3
  double calib_s = 0.0, longest = 0.0;
  for (std::size_t i = 0; i < quiet_all.size() && calib_first == quiet_all.size();) {
    std::size_t j = i + 1;
    double total = quiet_all[i].duration();
    for (; j < quiet_all.size() && quiet_all[j].start_s - quiet_all[j - 1].end_s < config_.rest.min_motion_s; ++j)
      total += quiet_all[j].duration();
    longest = std::max(longest, total);
    if (total >= config_.rest.min_initial_rest_s) {
      calib_first = i;
      calib_count = j - i;
      calib_s = total;
    }
    i = j;
  }
  if (calib_first == quiet_all.size())
    throw FusionError("fusion: no rest of at least rest_detector.min_initial_rest_s = " +
                      fmt(config_.rest.min_initial_rest_s) + " s in " +
                      fmt(all.back().time_s - all.front().time_s) +
                      " s of data (longest quiet run " + fmt(longest) +
                      " s): cannot estimate the gyro bias and gravity");
  const std::size_t s0 = quiet_all[calib_first].begin;
  if (s0 > 0) flags |= kLeadingMotionDropped;
  const std::vector<ImuMeasurement> s(all.begin() + static_cast<std::ptrdiff_t>(s0), all.end());
  const std::size_t n = s.size();
  std::vector<SampleInterval> quiet;
  for (std::size_t i = calib_first; i < quiet_all.size(); ++i) {
    const auto& q = quiet_all[i];
    quiet.push_back({q.begin - s0, q.end - s0, q.start_s, q.end_s});
  }
  std::vector<SampleInterval> calibration(quiet.begin(), quiet.begin() + static_cast<std::ptrdiff_t>(calib_count));

  // 2. Calibration over the still samples of the calibration rest (also still by the strict
  //    calibration gyro threshold: a lax detector for a foot must not learn rotation as bias).
  //    The bias is a sensor-frame quantity, so the runs pool even if a twitch turned the
  //    sensor; |g| is the sample-weighted mean of each run's |mean specific force|.
  const SampleInterval& r0 = quiet.front();
  std::vector<bool> still;
  {
    RestDetectorConfig strict = config_.rest;
    strict.gyro_threshold_radps =
        std::min(strict.gyro_threshold_radps, config_.rest.calibration_gyro_threshold_radps);
    still = RestDetector(strict, config_.nominal_gravity_mps2).quietMask(s);
  }
  Eigen::Vector3d b0;
  double g = 0.0;
  const auto calibrate = [&] {
    b0 = meanGyro(s, still, calibration);
    double weight = 0.0;
    g = 0.0;
    for (const auto& r : calibration) {
      g += static_cast<double>(r.size()) * meanAccel(s, still, r).norm();
      weight += static_cast<double>(r.size());
    }
    g /= weight;
  };
  calibrate();  // over the whole group; again in step 3 if a run of it is not a rest
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const bool constrained = options.use_rest_constraints;
  const auto biasModelled = [&] {
    return config_.attitude.gyro_bias == GyroBiasModel::kNone ? Eigen::Vector3d::Zero() : b0;
  };
  Eigen::Vector3d b_const = biasModelled();
  // Initial alignment from the mean specific force of the calibration rest, each sample
  // first rotated to the rest's first sample by the gyro, so a slight turn during the rest
  // does not tilt the alignment.
  Eigen::Quaterniond q0;
  {
    const SampleInterval head{0, r0.end, r0.start_s, r0.end_s};
    const std::vector<ImuMeasurement> rest0(s.begin(), s.begin() + static_cast<std::ptrdiff_t>(r0.end));
    const std::vector<Eigen::Quaterniond> q_rel =
        integrateGyro(rest0, std::vector<Eigen::Vector3d>(r0.end, b_const), Eigen::Quaterniond::Identity());
    q0 = alignToGravity(meanWorldAccel(s, q_rel, still, head), config_.frame.initial_yaw_rad);
    if (config_.attitude.use_magnetometer) {
      // Tilt-compensated heading: the mean field of the rest in the levelled frame; turn about
      // z so that its horizontal part points along +y (north, ENU).
      Eigen::Vector3d m = Eigen::Vector3d::Zero();
      std::size_t count = 0;
      for (std::size_t k = 0; k < r0.end; ++k)
        if (s[k].mag_valid) {
          m += q0 * (q_rel[k] * s[k].mag_tesla);
          ++count;
        }
      const Eigen::Vector2d h(m.x(), m.y());
      if (count >= 10 && h.norm() > 1e-3 * m.norm() && h.norm() > 0.0) {
        const double turn = std::atan2(h.x(), h.y());  // rotating by +turn puts h on +y
        res.magnetic_heading_rad = turn;
        const Eigen::Quaterniond yaw(
            Eigen::AngleAxisd(config_.frame.initial_yaw_rad, Eigen::Vector3d::UnitZ()));
        q0 = (yaw * Eigen::Quaterniond(Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitZ())) * q0)
                 .normalized();
      } else {
        flags |= kNoMagneticHeading;
      }
    }
  }

  // 3. Accept later quiet runs as rests only when the dead-reckoned speed is low on entry.
  std::vector<SampleInterval> rests{r0};
  if (constrained) {
    const std::vector<Eigen::Quaterniond> qp =
        integrateGyro(s, std::vector<Eigen::Vector3d>(n, b_const), q0);
    Eigen::Quaterniond C = levelingCorrection(meanWorldAccel(s, qp, still, r0));
    auto ae = [&](std::size_t k) { return Eigen::Vector3d(C * (qp[k] * s[k].accel_mps2) - g * up); };
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
    std::size_t cur = r0.end - 1;
    for (std::size_t i = 1; i < quiet.size(); ++i) {
      const SampleInterval& c = quiet[i];
      for (; cur < c.begin; ++cur) v += 0.5 * (ae(cur) + ae(cur + 1)) * (s[cur + 1].time_s - s[cur].time_s);
      // A still sensor keeps the attitude the gyro predicts: if the accelerometer's up moved
      // away from it, the quiet run is a steady acceleration, not a rest.
      const double tilt = rotationVectorFromQuaternion(
                              levelingCorrection(C * meanWorldAccel(s, qp, still, c))).norm();
      const bool slow = v.norm() <= config_.rest.max_entry_speed_mps;
      const bool level = tilt <= config_.rest.max_rest_tilt_rad;
      if ((slow && level) || c.duration() >= config_.rest.long_rest_s) {
        rests.push_back(c);
        C = levelingCorrection(meanWorldAccel(s, qp, still, c));
        v.setZero();
        cur = c.end - 1;
      } else {
        flags |= kQuietMotionKept;
        // the calibration rest ends at the first of its runs that is not a rest (the runs
        // before it are all rests, so rests[0..calib_count) = calibration)
        if (i < calib_count) {
          calib_count = i;
          calibration.resize(calib_count);
        }
      }
    }
  } else {
    flags |= kUnconstrained;
    calib_count = 1;
    calibration.resize(1);
  }
  calib_s = 0.0;
  for (const auto& r : calibration) calib_s += r.duration();
  calibrate();
  b_const = biasModelled();
  if (calib_s < config_.rest.min_calibration_rest_s) flags |= kShortCalibrationRest;
  res.calibration_rests = calib_count;
  res.calibration_rest_s = calib_s;
  res.gyro_bias_radps = b0;
  res.gravity_mps2 = g;

  // 4. Gyro bias per sample.
  std::vector<Eigen::Vector3d> bias(n, b_const);
  if (constrained && config_.attitude.gyro_bias == GyroBiasModel::kPerRest) {
    std::vector<std::pair<SampleInterval, Eigen::Vector3d>> anchors;
    for (std::size_t i = 0; i < rests.size(); ++i)
      if (i < calib_count)
        anchors.emplace_back(rests[i], b0);  // the calibration rest's pooled bias
      else if (rests[i].duration() >= config_.attitude.min_bias_rest_s)
        anchors.emplace_back(rests[i], meanGyro(s, still, rests[i]));
    for (std::size_t j = 0; j < anchors.size(); ++j) {
      const auto& [r, b] = anchors[j];
      for (std::size_t k = r.begin; k < r.end; ++k) bias[k] = b;
      const std::size_t stop = j + 1 < anchors.size() ? anchors[j + 1].first.begin : n;
      const double t_a = s[r.end - 1].time_s;
      for (std::size_t k = r.end; k < stop; ++k) {
        if (j + 1 < anchors.size()) {
          const double t_b = s[stop].time_s;
          const double u = t_b > t_a ? (s[k].time_s - t_a) / (t_b - t_a) : 0.0;
          bias[k] = (1.0 - u) * b + u * anchors[j + 1].second;
        } else {
          bias[k] = b;
        }
      }
    }
  }

  // 5. Attitude: gyro only, re-levelled at rests, correction spread over each motion.
  const std::vector<Eigen::Quaterniond> q = integrateGyro(s, bias, q0);
  std::vector<Eigen::Quaterniond> corr(n, Eigen::Quaterniond::Identity());
  const bool level = constrained && config_.attitude.tilt_correction == TiltCorrection::kPerRest;
  const bool fit = constrained && config_.attitude.tilt_correction == TiltCorrection::kFit;
  res.rest_tilt_rad.assign(rests.size(), 0.0);
  if (fit) {
    // One smooth tilt correction c(u) = sum_j c_j u^j (a rotation vector, horizontal), u the
    // time from the end of the first rest (0) to the start of the last (1), clamped outside.
    // Each rest i measures the tilt e_i of the gyro-only attitude from its mean specific force
    // (at u_i, its middle; 0 and 1 for the first and last); c is the weighted least-squares
    // fit of the e_i, std long_rest_tilt_std_rad for rests of at least min_level_rest_s and
    // short_rest_tilt_std_rad for shorter ones. The accelerometer is used only at rests.
    const auto& ac = config_.attitude;
    const std::size_t m = rests.size();
    const double t_a = rests.front().end_s, t_b = rests.back().start_s;
    auto u_of = [&](double time) {
      return t_b > t_a ? std::clamp((time - t_a) / (t_b - t_a), 0.0, 1.0) : 0.0;
    };
    const int cols = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(ac.tilt_fit_order), m - 1)) + 1;
    Eigen::MatrixXd A(static_cast<Eigen::Index>(m), cols);
    Eigen::MatrixXd y(static_cast<Eigen::Index>(m), 2);
    for (std::size_t i = 0; i < m; ++i) {
      const Eigen::Vector3d e =
          rotationVectorFromQuaternion(levelingCorrection(meanWorldAccel(s, q, still, rests[i])));
      res.rest_tilt_rad[i] = e.norm();
      const double u = i == 0 ? 0.0 : i + 1 == m ? 1.0 : u_of(0.5 * (rests[i].start_s + rests[i].end_s));
      const double w = 1.0 / (i == 0 || rests[i].duration() >= ac.min_level_rest_s
                                  ? ac.long_rest_tilt_std_rad
                                  : ac.short_rest_tilt_std_rad);
      const auto r = static_cast<Eigen::Index>(i);
      for (int j = 0; j < cols; ++j) A(r, j) = w * std::pow(u, j);
      y(r, 0) = w * e.x();
      y(r, 1) = w * e.y();
    }
    const Eigen::MatrixXd c = A.colPivHouseholderQr().solve(y);  // cols x 2
    for (std::size_t k = 0; k < n; ++k) {
      const double u = u_of(s[k].time_s);
      Eigen::Vector3d r = Eigen::Vector3d::Zero();
      for (int j = 0; j < cols; ++j) r.head<2>() += std::pow(u, j) * c.row(j).transpose();
      corr[k] = quaternionFromRotationVector(r);
    }
  } else {
    // Rest-only accelerometer correction (as the old x-io scheme: Kp > 0 at rest, Kp = 0 while
    // moving, docs/FUSION.md §1.2). At rest i the tilt left in the corrected attitude, R_i, is
    // measured from the rest's mean specific force; a fraction alpha_i of it is removed,
    // C_i = Exp(alpha_i Log R_i) C_{i-1}, with alpha_i = 1 for the calibration rest and rests
    // of at least min_level_rest_s, else 1 - exp(-d_i / level_time_constant_s). Between two
    // rests the correction moves linearly from C_{i-1} to C_i (a tilt error from a residual
    // gyro bias grows linearly in time).
    const auto& ac = config_.attitude;
    std::vector<Eigen::Quaterniond> C(rests.size());
    for (std::size_t i = 0; i < rests.size(); ++i) {
      const Eigen::Quaterniond prev = i == 0 ? Eigen::Quaterniond::Identity() : C[i - 1];
      std::vector<Eigen::Quaterniond> qr(q.begin() + static_cast<std::ptrdiff_t>(rests[i].begin),
                                         q.begin() + static_cast<std::ptrdiff_t>(rests[i].end));
      for (auto& x : qr) x = prev * x;
      const std::vector<ImuMeasurement> sr(s.begin() + static_cast<std::ptrdiff_t>(rests[i].begin),
                                           s.begin() + static_cast<std::ptrdiff_t>(rests[i].end));
      const std::vector<bool> still_r(still.begin() + static_cast<std::ptrdiff_t>(rests[i].begin),
                                      still.begin() + static_cast<std::ptrdiff_t>(rests[i].end));
      const SampleInterval local{0, rests[i].size(), rests[i].start_s, rests[i].end_s};
      const Eigen::Quaterniond residual = levelingCorrection(meanWorldAccel(sr, qr, still_r, local));
      res.rest_tilt_rad[i] = rotationVectorFromQuaternion(residual).norm();
      const double d = rests[i].duration();
      const double alpha = !level ? 0.0
                           : (i == 0 || d >= ac.min_level_rest_s)
                               ? 1.0
                               : 1.0 - std::exp(-d / ac.level_time_constant_s);
      C[i] = (quaternionFromRotationVector(alpha * rotationVectorFromQuaternion(residual)) * prev)
                 .normalized();
    }
    for (std::size_t i = 0; i < rests.size() && level; ++i) {
      for (std::size_t k = rests[i].begin; k < rests[i].end; ++k) corr[k] = C[i];
      const bool last = i + 1 == rests.size();
      const std::size_t stop = last ? n : rests[i + 1].begin;
      const double t_a = s[rests[i].end - 1].time_s;
      const double t_b = s[last ? n - 1 : stop].time_s;
      for (std::size_t k = rests[i].end; k < stop; ++k)
        corr[k] = last ? C[i]
                       : blend(C[i], C[i + 1], t_b > t_a ? (s[k].time_s - t_a) / (t_b - t_a) : 0.0);
    }
  }

  // 6. Earth-frame acceleration and the smoother.
  std::vector<double> t(n);
  std::vector<Eigen::Vector3d> acc(n);
  std::vector<Eigen::Quaterniond> qc(n);
  for (std::size_t k = 0; k < n; ++k) {
    t[k] = s[k].time_s;
    qc[k] = (corr[k] * q[k]).normalized();
    acc[k] = qc[k] * s[k].accel_mps2 - g * up;
  }
  std::vector<bool> at_rest(n, false);
  std::vector<KinematicConstraint> cons;
  cons.reserve(n + 1);
  const double zstd = config_.smoother.zupt_velocity_std_mps;
  for (const auto& r : rests)
    for (std::size_t k = r.begin; k < r.end; ++k) {
      at_rest[k] = true;
      cons.push_back({KinematicConstraint::Kind::kVelocity, k, Eigen::Vector3d::Zero(), zstd});
    }
  if (options.end_position_m) {
    if (!options.end_position_m->allFinite())
      throw FusionError("fusion: the known end position is not finite");
    cons.push_back({KinematicConstraint::Kind::kPosition, n - 1,
                    *options.end_position_m - config_.frame.initial_position_m,
                    config_.smoother.end_position_std_m});
    flags |= kEndPositionApplied;
  }
  const KinematicSmoother smoother(config_.smoother);
  const KinematicTrack track = smoother.smooth(t, acc, Eigen::Vector3d::Zero(),
                                               Eigen::Vector3d::Zero(), 1e-9, zstd, cons);

  // 7. Motions and the flags that depend on them.
  for (std::size_t i = 0; i < rests.size(); ++i) {
    const std::size_t b = rests[i].end;
    const std::size_t e = i + 1 < rests.size() ? rests[i + 1].begin : n;
    if (e > b) res.motions.push_back({b, e, s[b].time_s, s[e - 1].time_s});
  }
  if (rests.back().end < n) flags |= kNoFinalRest;
  if (rests.size() > 1 && rests.back().duration() < config_.pass_end.final_rest_s)
    flags |= kShortEndRest;
  for (const auto& m : res.motions) {
    const double t_prev = s[m.begin > 0 ? m.begin - 1 : 0].time_s;
    const double t_next = s[m.end < n ? m.end : n - 1].time_s;
    if (t_next - t_prev > config_.max_motion_s) flags |= kLongMotion;
    for (std::size_t k = m.begin; k < m.end; ++k) {
      if (s[k].accel_saturated) flags |= kAccelSaturated;
      if (s[k].gyro_saturated) flags |= kGyroSaturated;
    }
    for (std::size_t k = std::max<std::size_t>(m.begin, 1); k <= std::min(m.end, n - 1); ++k)
      if (s[k].time_s - s[k - 1].time_s > config_.input.max_gap_s) flags |= kGapInMotion;
  }

  res.rests = rests;
  res.points.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    auto& p = res.points[k];
    p.time_s = t[k];
    p.position_m = config_.frame.initial_position_m + track.position_m[k];
    p.velocity_mps = track.velocity_mps[k];
    p.orientation = qc[k];
    p.position_std_m = track.position_std_m[k];
    p.at_rest = at_rest[k];
  }
  res.flags = flags;
  res.notes = describeFlags(flags);
  return res;
}

}  // namespace soilbin_twin::fusion
