// SPDX-License-Identifier: MIT
#include "synthetic_pass.h"

#include <cmath>

#include "soilbin_twin/fusion/attitude_math.h"

namespace soilbin_twin::fusion::testdata {
namespace {

// Minimum-jerk step and the bump with their first and second derivatives in u.
double mj(double u) { return u * u * u * (10.0 - 15.0 * u + 6.0 * u * u); }
double mj1(double u) { return 30.0 * u * u * (1.0 - u) * (1.0 - u); }
double mj2(double u) { return 60.0 * u - 180.0 * u * u + 120.0 * u * u * u; }
double bp(double u) { return 64.0 * std::pow(u * (1.0 - u), 3); }
double bp1(double u) { return 192.0 * u * u * (1.0 - u) * (1.0 - u) * (1.0 - 2.0 * u); }
double bp2(double u) {
  return 64.0 * (6.0 * u - 36.0 * u * u + 60.0 * u * u * u - 30.0 * u * u * u * u);
}

}  // namespace

std::vector<TruthSample> generatePass(const PassSpec& p) {
  std::vector<TruthSample> out;
  const double total = p.rest_before_s + p.motion_s + p.rest_after_s;
  const std::size_t n = static_cast<std::size_t>(std::floor(total * p.rate_hz)) + 1;
  const double T = p.motion_s;
  const Eigen::Vector3d d = p.displacement_m;
  const double hb = p.lift_peak_m - 0.5 * d.z();  // bump amplitude so the peak is ~lift_peak_m
  const Eigen::Vector3d a1 = p.turn_axis.normalized(), a2 = p.wobble_axis.normalized();
  for (std::size_t k = 0; k < n; ++k) {
    TruthSample s;
    s.time_s = static_cast<double>(k) / p.rate_hz;
    const double u = std::clamp((s.time_s - p.rest_before_s) / T, 0.0, 1.0);
    const bool moving = u > 0.0 && u < 1.0;
    const double m0 = mj(u), m1 = moving ? mj1(u) / T : 0.0, m2 = moving ? mj2(u) / (T * T) : 0.0;
    const double b0 = bp(u), b1 = moving ? bp1(u) / T : 0.0, b2 = moving ? bp2(u) / (T * T) : 0.0;
    s.position_m = d * m0 + Eigen::Vector3d(0, 0, hb * b0);
    s.velocity_mps = d * m1 + Eigen::Vector3d(0, 0, hb * b1);
    s.accel_mps2 = d * m2 + Eigen::Vector3d(0, 0, hb * b2);
    if (p.vibration_amplitude_m > 0.0 && moving) {
      // x_v = A sin(w t') E(u), E = sin²(π u): product rule for velocity and acceleration.
      const double w = 2.0 * M_PI * p.vibration_hz, tp = s.time_s - p.rest_before_s;
      const double E = std::pow(std::sin(M_PI * u), 2);
      const double E1 = M_PI * std::sin(2.0 * M_PI * u) / T;
      const double E2 = 2.0 * M_PI * M_PI * std::cos(2.0 * M_PI * u) / (T * T);
      const double sn = std::sin(w * tp), cs = std::cos(w * tp);
      const Eigen::Vector3d ax = p.vibration_axis.normalized() * p.vibration_amplitude_m;
      s.position_m += ax * (sn * E);
      s.velocity_mps += ax * (w * cs * E + sn * E1);
      s.accel_mps2 += ax * (-w * w * sn * E + 2.0 * w * cs * E1 + sn * E2);
    }
    const Eigen::Quaterniond Q1 = quaternionFromRotationVector(a1 * p.turn_rad * m0);
    const Eigen::Quaterniond Q2 = quaternionFromRotationVector(a2 * p.wobble_rad * b0);
    s.q_ws = (Q1 * Q2 * p.q0_ws).normalized();
    const Eigen::Vector3d w_world = a1 * p.turn_rad * m1 + Q1 * (a2 * p.wobble_rad * b1);
    s.gyro_radps = s.q_ws.conjugate() * w_world;
    s.specific_force_mps2 =
        s.q_ws.conjugate() * (s.accel_mps2 + Eigen::Vector3d(0, 0, p.gravity_mps2));
    out.push_back(s);
  }
  return out;
}

PassSpec randomPass(std::mt19937& rng) {
  auto U = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  PassSpec p;
  const double forward = U(0.4, 1.1);
  const double side = U(0.04, 0.07) * (U(0.0, 1.0) < 0.5 ? -1.0 : 1.0);
  p.lift_peak_m = U(0.02, 0.14);
  const double up_end = p.lift_peak_m * U(0.3, 1.0);
  p.displacement_m = Eigen::Vector3d(forward, side, up_end);
  p.motion_s = forward / U(0.3, 0.5);
  p.rest_before_s = 3.0;
  p.rest_after_s = 2.0;
  const double az = U(-M_PI, M_PI);
  p.turn_axis = Eigen::Vector3d(U(-1, 1), U(-1, 1), U(-0.3, 0.3));
  p.turn_rad = U(0.0, 15.0) * M_PI / 180.0;
  p.wobble_axis = Eigen::Vector3d(U(-1, 1), U(-1, 1), U(-1, 1));
  p.wobble_rad = U(0.0, 10.0) * M_PI / 180.0;
  const Eigen::Vector3d tilt_axis(std::cos(az), std::sin(az), 0.0);
  p.q0_ws = Eigen::Quaterniond(Eigen::AngleAxisd(U(-M_PI, M_PI), Eigen::Vector3d::UnitZ())) *
            Eigen::Quaterniond(Eigen::AngleAxisd(U(0.0, 20.0) * M_PI / 180.0, tilt_axis));
  return p;
}

std::vector<ImuMeasurement> idealImu(const std::vector<TruthSample>& truth) {
  std::vector<ImuMeasurement> out;
  for (const auto& t : truth) {
    ImuMeasurement m;
    m.time_s = t.time_s;
    m.accel_mps2 = t.specific_force_mps2;
    m.gyro_radps = t.gyro_radps;
    out.push_back(m);
  }
  return out;
}

std::vector<Eigen::Vector3d> truthInFusionFrame(const std::vector<TruthSample>& truth) {
  const Eigen::Vector3d x = truth.front().q_ws * Eigen::Vector3d::UnitX();
  const double yaw = std::atan2(x.y(), x.x());
  const Eigen::Matrix3d R = Eigen::AngleAxisd(-yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  std::vector<Eigen::Vector3d> out;
  for (const auto& t : truth) out.push_back(R * (t.position_m - truth.front().position_m));
  return out;
}

}  // namespace soilbin_twin::fusion::testdata
