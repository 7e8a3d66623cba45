// SPDX-License-Identifier: MIT
#pragma once

#include <lcm/lcm-cpp.hpp>

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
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
///
/// A packet that does not decode as its channel's type (random bytes, a truncated packet,
/// another type's fingerprint) is dropped and counted per channel (`undecodable()`);
/// `onUndecodable` is told of each one, so that the caller can log at the rate it likes.
/// LCM's own typed handlers would print "error -1 decoding" for every such packet.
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
  /// Called (on the reading thread) for each packet that did not decode: its channel, its
  /// size [bytes] and that channel's count so far.
  void onUndecodable(std::function<void(const std::string& channel, std::size_t bytes, uint64_t count)> cb);
  /// Packets of `channel` that did not decode so far (thread-safe).
  uint64_t undecodable(const std::string& channel) const;
  /// Sum over the channels subscribed here (thread-safe).
  uint64_t undecodableTotal() const;

  /// Dispatch messages for up to `timeout_s`; returns the number handled (0 on timeout).
  int read(double timeout_s);

  void write(const soilbin_lcm::cart_command_t& cmd);
  void write(const soilbin_lcm::strain_gauge_sample_t& s);
  void write(const soilbin_lcm::imu_sample_t& s);
  void write(const soilbin_lcm::cart_state_t& s);
  void writeHostHeartbeat(const soilbin_lcm::heartbeat_t& hb);
  void writeDaqHeartbeat(const soilbin_lcm::heartbeat_t& hb);
  /// Sends `size` bytes on `channel` as they are (fault injection: garbage or truncated
  /// packets, in the tests and bench/reliability).
  void writeRaw(const std::string& channel, const void* data, std::size_t size);

  double now() const { return clock_(); }
  const std::string& url() const { return url_; }

 private:
  template <typename Msg>
  void subscribe(const char* channel, std::function<void(const Msg&, double)> cb);
  template <typename Msg>
  friend struct DecodingHandler;
  void countUndecodable(const std::string& channel, std::size_t bytes);

  std::string url_;
  mutable std::mutex undecodable_mutex_;
  std::map<std::string, uint64_t> undecodable_;
  std::function<void(const std::string&, std::size_t, uint64_t)> on_undecodable_;
  HostClock clock_;
  std::vector<std::shared_ptr<void>> handlers_;  // outlive lcm_ (declared before it)
  lcm::LCM lcm_;
};

/// Host wall-clock time [s] (system clock, the same base as ros::WallTime).
double wallTimeS();

/// A random non-zero 64-bit id for one start of a program (the `boot_id` of the LCM
/// types): a peer that sees it change knows that the sender restarted and that its
/// sequence numbers and clock start again.
int64_t newBootId();

}  // namespace soilbin_twin::drivers
