// SPDX-License-Identifier: MIT
#include "soilbin_twin/drivers/lcm_daq.h"

#include <cerrno>
#include <chrono>
#include <cstring>
#include <cmath>
#include <memory>
#include <random>
#include <stdexcept>

namespace soilbin_twin::drivers {

double wallTimeS() {
  using namespace std::chrono;
  return duration<double>(system_clock::now().time_since_epoch()).count();
}

int64_t newBootId() {
  std::random_device device;
  std::mt19937_64 mix((static_cast<uint64_t>(device()) << 32) ^ device() ^
                      static_cast<uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count()));
  int64_t id = 0;
  while (id == 0) id = static_cast<int64_t>(mix() >> 1);  // positive: readable in logs
  return id;
}

LcmDaq::LcmDaq(const std::string& url) : url_(url), clock_(&wallTimeS), lcm_(url) {
  if (!lcm_.good())
    throw std::runtime_error(
        "LCM: cannot open '" + url +
        "' (udpm needs a multicast route; run inside scripts/lcm_netns.sh or pass another "
        "lcm_url)");
}

// LCM has no std::function subscriptions: adapt through a handler object. The raw handler
// decodes the packet itself, so that one that does not decode is counted, not printed.
template <typename Msg>
struct DecodingHandler {
  std::function<void(const Msg&, double)> callback;
  LcmDaq* daq;
  void handle(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    Msg msg;
    if (msg.decode(rbuf->data, 0, rbuf->data_size) < 0) {
      daq->countUndecodable(channel, rbuf->data_size);
      return;
    }
    callback(msg, daq->clock_());
  }
};

template <typename Msg>
void LcmDaq::subscribe(const char* channel, std::function<void(const Msg&, double)> cb) {
  auto handler = std::make_shared<DecodingHandler<Msg>>(DecodingHandler<Msg>{std::move(cb), this});
  lcm_.subscribe(channel, &DecodingHandler<Msg>::handle, handler.get());
  handlers_.push_back(handler);
  std::lock_guard<std::mutex> lock(undecodable_mutex_);
  undecodable_.emplace(channel, 0);
}

void LcmDaq::countUndecodable(const std::string& channel, std::size_t bytes) {
  uint64_t count = 0;
  {
    std::lock_guard<std::mutex> lock(undecodable_mutex_);
    count = ++undecodable_[channel];
  }
  if (on_undecodable_) on_undecodable_(channel, bytes, count);
}

void LcmDaq::onUndecodable(std::function<void(const std::string&, std::size_t, uint64_t)> cb) {
  on_undecodable_ = std::move(cb);
}

uint64_t LcmDaq::undecodable(const std::string& channel) const {
  std::lock_guard<std::mutex> lock(undecodable_mutex_);
  const auto it = undecodable_.find(channel);
  return it == undecodable_.end() ? 0 : it->second;
}

uint64_t LcmDaq::undecodableTotal() const {
  std::lock_guard<std::mutex> lock(undecodable_mutex_);
  uint64_t n = 0;
  for (const auto& [channel, count] : undecodable_) n += count;
  return n;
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
void LcmDaq::writeRaw(const std::string& channel, const void* data, std::size_t size) {
  lcm_.publish(channel, data, static_cast<unsigned int>(size));
}

}  // namespace soilbin_twin::drivers
