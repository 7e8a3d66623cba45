// SPDX-License-Identifier: MIT
// virtual_bin: a plain LCM program (no ROS) that behaves like the cart DAQ and plays a
// truth run through the sensor models. See README "Working without hardware".
#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <string>
#include <thread>

#include "soilbin_twin/drivers/lcm_daq.h"
#include "soilbin_twin/drivers/virtual_bin.h"

namespace {
volatile std::sig_atomic_t g_stop = 0;
void onSignal(int) { g_stop = 1; }

struct LcmSink : soilbin_twin::drivers::DaqSink {
  explicit LcmSink(soilbin_twin::drivers::LcmDaq& d) : daq(d) {}
  void gauge(const soilbin_lcm::strain_gauge_sample_t& s) override { daq.write(s); }
  void imu(const soilbin_lcm::imu_sample_t& s) override { daq.write(s); }
  void cartState(const soilbin_lcm::cart_state_t& s) override { daq.write(s); }
  void heartbeat(const soilbin_lcm::heartbeat_t& s) override { daq.writeDaqHeartbeat(s); }
  soilbin_twin::drivers::LcmDaq& daq;
};

int usage() {
  std::cerr << "usage: virtual_bin --config config/daq.yaml --truth RUN.yaml "
               "[--lcm-url URL] [--duration-s S]\n";
  return 2;
}
}  // namespace

int main(int argc, char** argv) {
  using namespace soilbin_twin;
  std::string config_path, truth_path, url = drivers::kDefaultLcmUrl;
  double duration_s = -1.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("__", 0) == 0) continue;  // roslaunch remapping arguments
    if (i + 1 >= argc) return usage();
    if (a == "--config") config_path = argv[++i];
    else if (a == "--truth") truth_path = argv[++i];
    else if (a == "--lcm-url") url = argv[++i];
    else if (a == "--duration-s") duration_s = std::stod(argv[++i]);
    else return usage();
  }
  if (config_path.empty() || truth_path.empty()) return usage();
  try {
    const auto config = drivers::DaqConfig::loadFile(config_path);
    auto truth = core::TruthRun::load(truth_path);
    drivers::VirtualBin bin(config, std::move(truth));
    drivers::LcmDaq daq(url);
    LcmSink sink(daq);
    const double t0 = drivers::wallTimeS();
    auto now = [&] { return drivers::wallTimeS() - t0; };
    daq.onCartCommand([&](const soilbin_lcm::cart_command_t& c, double) { bin.command(c, now()); });
    daq.onHostHeartbeat([&](const soilbin_lcm::heartbeat_t&, double) { bin.hostHeartbeat(now()); });
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    std::cerr << "virtual_bin: DAQ emulation on " << url << ", truth run " << truth_path << "\n";
    int last_pass = 0;
    while (!g_stop && (duration_s < 0 || now() < duration_s)) {
      daq.read(0.001);
      bin.advance(now(), sink);
      if (bin.passId() != last_pass) {
        last_pass = bin.passId();
        std::cerr << "virtual_bin: pass " << last_pass << " started\n";
      }
    }
    std::cerr << "virtual_bin: stopped (refused commands: " << bin.refusedCommands() << ")\n";
  } catch (const std::exception& e) {
    std::cerr << "virtual_bin: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
