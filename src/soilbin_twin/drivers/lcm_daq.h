// SPDX-License-Identifier: MIT
#pragma once

#include <lcm/lcm-cpp.hpp>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <soilbin_lcm/cart_command_t.hpp>
#include <soilbin_lcm/cart_state_t.hpp>
#include <soilbin_lcm/heartbeat_t.hpp>
#include <soilbin_lcm/imu_sample_t.hpp>
#include <soilbin_lcm/strain_gauge_sample_t.hpp>

namespace soilbin_twin::drivers {

/// LCM channel names of the cart DAQ.
struct LcmChannels {
  static constexpr const char* kGauge = "SOILBIN_GAUGE";
  static constexpr const char* kImu = "SOILBIN_IMU";
  static constexpr const char* kCartState = "SOILBIN_CART_STATE";
  static constexpr const char* kCartCommand = "SOILBIN_CART_COMMAND";
  static constexpr const char* kHeartbeatHost = "SOILBIN_HEARTBEAT_HOST";
  static constexpr const char* kHeartbeatDaq = "SOILBIN_HEARTBEAT_DAQ";
};

/// Default URL: multicast with ttl=0, which never leaves the host. It needs a multicast
/// route on lo; scripts/lcm_netns.sh runs a command in a private network namespace
/// that has one (README, "LCM and the network").
constexpr const char* kDefaultLcmUrl = "udpm://239.255.76.67:7667?ttl=0";

/// The host side of the cart DAQ over LCM (ros_control RobotHW style): callbacks are
/// registered per message type, `read(timeout)` dispatches what arrived, each sample
/// stamped with its host receive time; `write*` sends commands and heartbeats.
/// Used by the ROS drivers and, from the other end, by the virtual bin.
class LcmDaq {
 public:
  /// Throws std::runtime_error naming the URL when LCM cannot be opened.
  explicit LcmDaq(const std::string& url);

  using HostClock = std::function<double()>;  ///< host time [s]
  void setClock(HostClock clock) { clock_ = std::move(clock); }

  void onGauge(std::function<void(const soilbin_lcm::strain_gauge_sample_t&, double)> cb);
  void onImu(std::function<void(const soilbin_lcm::imu_sample_t&, double)> cb);
  void onCartState(std::function<void(const soilbin_lcm::cart_state_t&, double)> cb);
  void onCartCommand(std::function<void(const soilbin_lcm::cart_command_t&, double)> cb);
  void onHostHeartbeat(std::function<void(const soilbin_lcm::heartbeat_t&, double)> cb);
  void onDaqHeartbeat(std::function<void(const soilbin_lcm::heartbeat_t&, double)> cb);

  /// Dispatch messages for up to `timeout_s`; returns the number handled (0 on timeout).
  int read(double timeout_s);

  void write(const soilbin_lcm::cart_command_t& cmd);
  void write(const soilbin_lcm::strain_gauge_sample_t& s);
  void write(const soilbin_lcm::imu_sample_t& s);
  void write(const soilbin_lcm::cart_state_t& s);
  void writeHostHeartbeat(const soilbin_lcm::heartbeat_t& hb);
  void writeDaqHeartbeat(const soilbin_lcm::heartbeat_t& hb);

  double now() const { return clock_(); }
  const std::string& url() const { return url_; }

 private:
  template <typename Msg>
  void subscribe(const char* channel, std::function<void(const Msg&, double)> cb);

  std::string url_;
  HostClock clock_;
  std::vector<std::shared_ptr<void>> handlers_;  // outlive lcm_ (declared before it)
  lcm::LCM lcm_;
};

/// Host wall-clock time [s] (system clock, the same base as ros::WallTime).
double wallTimeS();

}  // namespace soilbin_twin::drivers
