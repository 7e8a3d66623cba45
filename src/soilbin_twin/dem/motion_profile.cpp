// SPDX-License-Identifier: MIT
#include "soilbin_twin/dem/motion_profile.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace soilbin_twin::dem {

MotionProfile::MotionProfile(std::vector<Waypoint> w) : w_(std::move(w)) {
  if (w_.empty()) throw std::invalid_argument("motion profile needs at least one waypoint");
  for (size_t k = 0; k < w_.size(); ++k) {
    if (!std::isfinite(w_[k].time_s) || !w_[k].position_m.allFinite())
      throw std::invalid_argument("motion profile waypoint " + std::to_string(k) + " is not finite");
    if (k > 0 && !(w_[k].time_s > w_[k - 1].time_s))
      throw std::invalid_argument("motion profile times must increase (waypoint " + std::to_string(k) + ")");
    w_[k].orientation.normalize();
  }
}

MotionProfile MotionProfile::linear(const Eigen::Vector3d& start, const Eigen::Vector3d& v, double t0, double t1) {
  return MotionProfile({{t0, start}, {t1, start + v * (t1 - t0)}});
}

BodyKinematics MotionProfile::at(double t) const {
  BodyKinematics k;
  if (t <= w_.front().time_s || w_.size() == 1) {
    k.position = w_.front().position_m;
    k.orientation = w_.front().orientation;
    return k;
  }
  if (t >= w_.back().time_s) {
    k.position = w_.back().position_m;
    k.orientation = w_.back().orientation;
    return k;
  }
  const auto it = std::upper_bound(w_.begin(), w_.end(), t, [](double x, const Waypoint& p) { return x < p.time_s; });
  const Waypoint& b = *it;
  const Waypoint& a = *(it - 1);
  const double h = b.time_s - a.time_s, s = (t - a.time_s) / h;
  k.position = a.position_m + s * (b.position_m - a.position_m);
  k.velocity = (b.position_m - a.position_m) / h;
  k.orientation = a.orientation.slerp(s, b.orientation);
  const Eigen::AngleAxisd d(a.orientation.inverse() * b.orientation);  // body-frame rotation of the segment
  k.angular_velocity = a.orientation * (d.axis() * (d.angle() / h));
  return k;
}

}  // namespace soilbin_twin::dem
