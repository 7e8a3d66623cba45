// SPDX-License-Identifier: MIT
// Hardware side over real LCM (udpm in a private network namespace): this test plays the
// host against the virtual_bin program. A pass ends at the section end while heartbeats
// flow, and stops with heartbeat_lost when the host falls silent.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <thread>

#include "soilbin_twin/drivers/lcm_daq.h"
#include "soilbin_twin/sensors/cart_model.h"

namespace {
using soilbin_twin::drivers::LcmDaq;
using soilbin_twin::sensors::StopReason;

struct Host {
  LcmDaq daq{soilbin_twin::drivers::kDefaultLcmUrl};
  std::mutex m;
  soilbin_lcm::cart_state_t state{};
  int states = 0, gauges = 0, imus = 0;
  std::atomic<bool> heartbeat{true}, running{true};
  int32_t seq = 0;
  std::thread io;
  Host() {
    daq.onCartState([this](const soilbin_lcm::cart_state_t& s, double) {
      std::lock_guard<std::mutex> l(m);
      state = s;
      ++states;
    });
    daq.onGauge([this](const soilbin_lcm::strain_gauge_sample_t&, double) { ++gauges; });
    daq.onImu([this](const soilbin_lcm::imu_sample_t&, double) { ++imus; });
    io = std::thread([this] {
      double next_hb = 0;
      while (running) {
        daq.read(0.01);
        if (heartbeat && soilbin_twin::drivers::wallTimeS() > next_hb) {
          soilbin_lcm::heartbeat_t hb{};
          hb.source = "test_host";
          daq.writeHostHeartbeat(hb);
          next_hb = soilbin_twin::drivers::wallTimeS() + 0.1;
        }
      }
    });
  }
  ~Host() {
    running = false;
    io.join();
  }
  void start(double speed, double length) {
    soilbin_lcm::cart_command_t c{};
    c.sequence = ++seq;
    c.command = soilbin_lcm::cart_command_t::START;
    c.tool = "hp_sweep";
    c.speed_mps = speed;
    c.pass_length_m = length;
    c.tool_depth_m = 0.25;
    daq.write(c);
  }
  soilbin_lcm::cart_state_t get() {
    std::lock_guard<std::mutex> l(m);
    return state;
  }
  bool waitFor(const std::function<bool(const soilbin_lcm::cart_state_t&)>& f, double timeout_s) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (std::chrono::steady_clock::now() < end) {
      if (f(get())) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return f(get());
  }
};

pid_t startVirtualBin() {
  const std::string dir = std::getenv("SOILBIN_NODE_DIR");
  const std::string src = SOILBIN_SOURCE_DIR;
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string exe = dir + "/virtual_bin", cfg = src + "/config/daq.yaml",
                      truth = src + "/config/truth/analytic_pass.yaml";
    execl(exe.c_str(), exe.c_str(), "--config", cfg.c_str(), "--truth", truth.c_str(), nullptr);
    _exit(127);
  }
  return pid;
}

TEST(LcmVirtualBin, PassEndsAtTheSectionEndAndStopsWhenTheHeartbeatIsLost) {
  const pid_t bin = startVirtualBin();
  {
    Host host;
    ASSERT_TRUE(host.waitFor([&](const soilbin_lcm::cart_state_t&) { return host.states > 10; }, 10.0));
    host.start(0.5, 0.5);
    ASSERT_TRUE(host.waitFor([](const auto& s) { return s.pass_id == 1 && s.phase == 3; }, 10.0));
    EXPECT_EQ(host.get().stop_reason, static_cast<int8_t>(StopReason::kEndOfSection));
    EXPECT_GT(host.gauges, 100);
    EXPECT_GT(host.imus, 100);

    host.start(0.5, 3.0);
    ASSERT_TRUE(host.waitFor([](const auto& s) { return s.pass_id == 2 && s.phase == 1; }, 5.0));
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    host.heartbeat = false;  // the host dies
    ASSERT_TRUE(host.waitFor([](const auto& s) { return s.phase == 3; }, 3.0));
    const auto s = host.get();
    EXPECT_EQ(s.stop_reason, static_cast<int8_t>(StopReason::kHeartbeatLost));
    EXPECT_LT(s.encoder_ticks / 1.0e4, 1.5);
  }
  kill(bin, SIGINT);
  int status = 0;
  waitpid(bin, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
}

}  // namespace
