// SPDX-License-Identifier: MIT
// Writes the synthetic HP pass that test/ros/twin_rviz_test.sh replays in the twin:
// RunEvent START/END, CartState at 100 Hz (at rest 1 s, then 0.5 m/s from x = 0 to 1.7 m,
// then at rest), the HP cone gauge at 100 Hz (25 N while the cart moves, 0 at rest) and a
// buried IMU at 100 Hz that is pushed 40 mm forward and 15 mm up by a minimum-jerk motion
// while the cone passes it (x = 1.5 m), at rest otherwise. `--without TOPIC` (repeatable)
// leaves a topic out: the bad bags of twin_bad_input_test.sh.
//   twin_rviz_test OUT.bag [--without TOPIC]...
#include <ros/time.h>
#include <rosbag/bag.h>
#include <sensor_msgs/Imu.h>
#include <soilbin_twin/CartState.h>
#include <soilbin_twin/PenetrationResistance.h>
#include <soilbin_twin/RunEvent.h>

#include <cstdio>
#include <cstring>
#include <exception>
#include <set>
#include <string>

namespace {

constexpr double kT0 = 100.0;          // bag time of START [s]
constexpr double kSpeed = 0.5;         // cart speed [m/s]
constexpr double kLength = 1.7;        // travel [m]
constexpr double kMoveStart = 1.0;     // cart starts after this rest [s]
constexpr double kPushStart = 3.8;     // sensor push starts (cone at x = 1.4 m) [s]
constexpr double kPushDuration = 0.6;  // [s]
constexpr double kEnd = 6.5;           // END event [s]
constexpr double kGravity = 9.80665;   // [m/s^2]
constexpr double kConeForce = 25.0;    // HP cone force while moving [N]
constexpr double kConeArea = 3.33e-4;  // [m^2]

// Second derivative of the minimum-jerk blend s(u) = 10u^3 - 15u^4 + 6u^5 w.r.t. u.
double blendAccel(double u) { return (u <= 0 || u >= 1) ? 0.0 : 60 * u - 180 * u * u + 120 * u * u * u; }

}  // namespace

int main(int argc, char** argv) {
  std::set<std::string> without;
  for (int i = 2; i + 1 < argc && std::strcmp(argv[i], "--without") == 0; i += 2) without.insert(argv[i + 1]);
  if (argc < 2 || argc != 2 + 2 * static_cast<int>(without.size())) {
    std::fprintf(stderr, "usage: twin_rviz_test OUT.bag [--without TOPIC]...\n");
    return 2;
  }
  // Writes `m` on `topic` unless that topic is left out.
  const auto write = [&without](rosbag::Bag& bag, const std::string& topic, const ros::Time& t, const auto& m) {
    if (!without.count(topic)) bag.write(topic, t, m);
  };
  try {
    ros::Time::init();
    rosbag::Bag bag(argv[1], rosbag::bagmode::Write);
    soilbin_twin::RunEvent e;
    e.type = soilbin_twin::RunEvent::START;
    e.pass_id = 1;
    e.tool = "hp";
    e.speed_mps = kSpeed;
    e.distance_m = kLength;
    e.depth_m = 0.25;
    e.header.stamp = ros::Time(kT0);
    write(bag, "/run/events", e.header.stamp, e);
    const double t_travel = kLength / kSpeed;
    for (int k = 0; k <= static_cast<int>(kEnd * 100); ++k) {
      const double t = k * 0.01;
      const ros::Time stamp(kT0 + t);
      soilbin_twin::CartState c;
      c.header.stamp = stamp;
      const double tm = std::min(std::max(t - kMoveStart, 0.0), t_travel);
      c.position_m = kSpeed * tm;
      c.velocity_mps = (t > kMoveStart && t < kMoveStart + t_travel) ? kSpeed : 0.0;
      c.tool_depth_m = 0.25;
      c.tool = "hp";
      c.phase = c.velocity_mps > 0 ? soilbin_twin::CartState::PHASE_RUNNING : soilbin_twin::CartState::PHASE_IDLE;
      c.stop_reason = "none";
      c.pass_id = 1;
      c.vp_point = -1;
      write(bag, "/cart/state", stamp, c);
      soilbin_twin::PenetrationResistance f;
      f.header.stamp = stamp;
      f.force_n = c.velocity_mps > 0 ? kConeForce : 0.0;
      f.depth_m = 0.25;
      f.displacement_m = c.position_m;
      f.resistance_pa = f.force_n / kConeArea;
      f.valid = true;
      write(bag, "/hp/cone/resistance", stamp, f);
      sensor_msgs::Imu imu;
      imu.header.stamp = stamp;
      imu.header.frame_id = "sensor";
      imu.orientation_covariance[0] = -1;  // no orientation estimate
      const double a = blendAccel((t - kPushStart) / kPushDuration) / (kPushDuration * kPushDuration);
      imu.linear_acceleration.x = 0.040 * a;
      imu.linear_acceleration.z = kGravity + 0.015 * a;
      write(bag, "/sensor/imu/data_raw", stamp, imu);
    }
    e.type = soilbin_twin::RunEvent::END;
    e.reason = "end_of_section";
    e.header.stamp = ros::Time(kT0 + kEnd);
    write(bag, "/run/events", e.header.stamp, e);
    bag.close();
  } catch (const std::exception& ex) {
    std::fprintf(stderr, "twin_rviz_test: %s\n", ex.what());
    return 1;
  }
  return 0;
}
