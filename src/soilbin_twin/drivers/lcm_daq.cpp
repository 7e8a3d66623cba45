// SPDX-License-Identifier: MIT
#include "soilbin_twin/drivers/lcm_daq.h"

#include <cerrno>
#include <chrono>
#include <cstring>
#include <cmath>
#include <memory>
#include <stdexcept>

namespace soilbin_twin::drivers {

double wallTimeS() {
  using namespace std::chrono;
  return duration<double>(system_clock::now().time_since_epoch()).count();
}

LcmDaq::LcmDaq(const std::string& url) : url_(url), clock_(&wallTimeS), lcm_(url) {
  if (!lcm_.good())
    throw std::runtime_error(
        "LCM: cannot open '" + url +
        "' (udpm needs a multicast route; run inside scripts/lcm_netns.sh or pass another "
        "lcm_url)");
}

namespace {
// LCM 1.3.1 has no std::function subscriptions: adapt through a handler object.
template <typename Msg>
struct CallbackHandler {
  std::function<void(const Msg&, double)> callback;
  const LcmDaq::HostClock* clock;
  void handle(const lcm::ReceiveBuffer*, const std::string&, const Msg* msg) {
    callback(*msg, (*clock)());
  }
};
}  // namespace

template <typename Msg>
void LcmDaq::subscribe(const char* channel, std::function<void(const Msg&, double)> cb) {
  auto handler = std::make_shared<CallbackHandler<Msg>>(CallbackHandler<Msg>{std::move(cb), &clock_});
  lcm_.subscribe(channel, &CallbackHandler<Msg>::handle, handler.get());
  handlers_.push_back(handler);
}

void LcmDaq::onGauge(std::function<void(const soilbin_lcm::strain_gauge_sample_t&, double)> cb) {
  subscribe(LcmChannels::kGauge, std::move(cb));
}
void LcmDaq::onImu(std::function<void(const soilbin_lcm::imu_sample_t&, double)> cb) {
  subscribe(LcmChannels::kImu, std::move(cb));
}
void LcmDaq::onCartState(std::function<void(const soilbin_lcm::cart_state_t&, double)> cb) {
  subscribe(LcmChannels::kCartState, std::move(cb));
}
void LcmDaq::onCartCommand(std::function<void(const soilbin_lcm::cart_command_t&, double)> cb) {
  subscribe(LcmChannels::kCartCommand, std::move(cb));
}
void LcmDaq::onHostHeartbeat(std::function<void(const soilbin_lcm::heartbeat_t&, double)> cb) {
  subscribe(LcmChannels::kHeartbeatHost, std::move(cb));
}
void LcmDaq::onDaqHeartbeat(std::function<void(const soilbin_lcm::heartbeat_t&, double)> cb) {
  subscribe(LcmChannels::kHeartbeatDaq, std::move(cb));
}

int LcmDaq::read(double timeout_s) {
  const int ms = static_cast<int>(std::ceil(std::max(0.0, timeout_s) * 1000.0));
  int n = 0;
  int r = lcm_.handleTimeout(ms);
  while (r > 0) {
    ++n;
    r = lcm_.handleTimeout(0);
  }
  if (r < 0 && errno != EINTR)  // a signal (SIGINT at shutdown) is not an error
    throw std::runtime_error("LCM: receive error on '" + url_ + "': " + std::strerror(errno));
  return n;
}

void LcmDaq::write(const soilbin_lcm::cart_command_t& m) { lcm_.publish(LcmChannels::kCartCommand, &m); }
void LcmDaq::write(const soilbin_lcm::strain_gauge_sample_t& m) { lcm_.publish(LcmChannels::kGauge, &m); }
void LcmDaq::write(const soilbin_lcm::imu_sample_t& m) { lcm_.publish(LcmChannels::kImu, &m); }
void LcmDaq::write(const soilbin_lcm::cart_state_t& m) { lcm_.publish(LcmChannels::kCartState, &m); }
void LcmDaq::writeHostHeartbeat(const soilbin_lcm::heartbeat_t& m) {
  lcm_.publish(LcmChannels::kHeartbeatHost, &m);
}
void LcmDaq::writeDaqHeartbeat(const soilbin_lcm::heartbeat_t& m) {
  lcm_.publish(LcmChannels::kHeartbeatDaq, &m);
}

}  // namespace soilbin_twin::drivers
