// SPDX-License-Identifier: MIT
#include "soilbin_twin/fusion/attitude_math.h"

#include <cmath>
#include <stdexcept>

namespace soilbin_twin::fusion {

Eigen::Quaterniond quaternionFromRotationVector(const Eigen::Vector3d& r) {
  const double angle = r.norm();
  if (angle < 1e-12) {
    // First-order series, exact to double precision at this size.
    Eigen::Quaterniond q(1.0, 0.5 * r.x(), 0.5 * r.y(), 0.5 * r.z());
    return q.normalized();
  }
  const Eigen::Vector3d axis = r / angle;
  const double s = std::sin(0.5 * angle);
  return Eigen::Quaterniond(std::cos(0.5 * angle), s * axis.x(), s * axis.y(), s * axis.z());
}

Eigen::Vector3d rotationVectorFromQuaternion(const Eigen::Quaterniond& q_in) {
  Eigen::Quaterniond q = q_in.normalized();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const Eigen::Vector3d v = q.vec();
  const double s = v.norm();
  if (s < 1e-12) return 2.0 * v;
  const double angle = 2.0 * std::atan2(s, q.w());
  return v * (angle / s);
}

Eigen::Quaterniond alignToGravity(const Eigen::Vector3d& a, double yaw_rad) {
  if (!a.allFinite() || a.norm() < 1e-6)
    throw std::invalid_argument("alignToGravity: the mean acceleration is zero or not finite");
  const Eigen::Vector3d z_s = a.normalized();  // world up, in sensor coordinates
  Eigen::Vector3d ref = Eigen::Vector3d::UnitX();
  if (std::abs(z_s.dot(ref)) > std::cos(10.0 * M_PI / 180.0)) ref = Eigen::Vector3d::UnitY();
  const Eigen::Vector3d x_s = (ref - ref.dot(z_s) * z_s).normalized();
  const Eigen::Vector3d y_s = z_s.cross(x_s);
  Eigen::Matrix3d R_ws;  // rows: world axes in sensor coordinates
  R_ws.row(0) = x_s.transpose();
  R_ws.row(1) = y_s.transpose();
  R_ws.row(2) = z_s.transpose();
  const Eigen::Quaterniond yaw(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()));
  return (yaw * Eigen::Quaterniond(R_ws)).normalized();
}

Eigen::Quaterniond levelingCorrection(const Eigen::Vector3d& measured_up) {
  if (!measured_up.allFinite() || measured_up.norm() < 1e-9) return Eigen::Quaterniond::Identity();
  return Eigen::Quaterniond::FromTwoVectors(measured_up.normalized(), Eigen::Vector3d::UnitZ());
}

std::vector<Eigen::Quaterniond> integrateGyro(const std::vector<ImuMeasurement>& s,
                                              const std::vector<Eigen::Vector3d>& bias,
                                              const Eigen::Quaterniond& q0) {
  if (bias.size() != s.size())
    throw std::invalid_argument("integrateGyro: one bias per sample is required");
  std::vector<Eigen::Quaterniond> q(s.size());
  if (s.empty()) return q;
  q[0] = q0.normalized();
  for (std::size_t k = 1; k < s.size(); ++k) {
    const double dt = s[k].time_s - s[k - 1].time_s;
    const Eigen::Vector3d w =
        0.5 * (s[k].gyro_radps + s[k - 1].gyro_radps) - 0.5 * (bias[k] + bias[k - 1]);
    q[k] = (q[k - 1] * quaternionFromRotationVector(w * dt)).normalized();
  }
  return q;
}

}  // namespace soilbin_twin::fusion
