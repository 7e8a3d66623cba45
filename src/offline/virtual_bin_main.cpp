// SPDX-License-Identifier: MIT
// virtual_bin: a plain LCM program (no ROS) that behaves like the cart DAQ and plays a
// truth run through the sensor models. See README "Operating the cart" (without hardware)
// and "Faults and recovery". Exit status: 0 stopped by a signal or --duration-s, 1 a bad
// config, truth run or LCM URL, 2 a bad command line.
#include <CLI/CLI.hpp>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <string>
#include <thread>

#include "cli_checks.h"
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

/// roslaunch appends `__name:=...` and `__log:=...` to a node's command line: not ours.
std::vector<std::string> withoutRosArguments(int argc, char** argv) {
  std::vector<std::string> out;
  for (int i = argc - 1; i >= 1; --i) {  // CLI11 takes the arguments in reverse order
    const std::string a = argv[i];
    if (a.rfind("__", 0) == 0 && a.find(":=") != std::string::npos) continue;
    out.push_back(a);
  }
  return out;
}
}  // namespace

int main(int argc, char** argv) {
  using namespace soilbin_twin;
  namespace cli = soilbin_twin::cli;
  std::string config_path, truth_path, url = drivers::kDefaultLcmUrl;
  double duration_s = 0.0;
  CLI::App app{
      "virtual_bin: emulates the cart DAQ over LCM (cart commands, gauges at 100 Hz, IMU at 150 Hz, cart state at "
      "100 Hz) and plays a truth run through the sensor models. Stops on SIGINT or SIGTERM.",
      "virtual_bin"};
  app.add_option("--config", config_path, "DAQ description (YAML, config/daq.yaml): rates, calibrations, cart limits")
      ->required()->check(CLI::ExistingFile);
  app.add_option("--truth", truth_path, "truth run to play (YAML, soilbin_truth_run v1; e.g. config/truth/analytic_pass.yaml)")
      ->required()->check(CLI::ExistingFile);
  app.add_option("--lcm-url", url, "LCM URL of the DAQ link (udpm needs a multicast route: scripts/lcm_netns.sh)")
      ->capture_default_str();
  app.add_option("--duration-s", duration_s, "stop after this much emulated time [s]; default: run until stopped")
      ->check(cli::finiteIn(1.0e-3, 1.0e7, "s"));
  try {
    app.parse(withoutRosArguments(argc, argv));
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;  // 2: bad command line
  }
  try {
    const auto config = drivers::DaqConfig::loadFile(config_path);
    auto truth = core::TruthRun::load(truth_path);
    drivers::VirtualBin bin(config, std::move(truth), drivers::newBootId());
    drivers::LcmDaq daq(url);
    LcmSink sink(daq);
    const double t0 = drivers::wallTimeS();
    auto now = [&] { return drivers::wallTimeS() - t0; };
    daq.onCartCommand([&](const soilbin_lcm::cart_command_t& c, double) { bin.command(c, now()); });
    daq.onHostHeartbeat([&](const soilbin_lcm::heartbeat_t& h, double) { bin.hostHeartbeat(now(), h.boot_id); });
    // One line for the first packet that does not decode, then at most one every 5 s.
    double next_report_s = 0.0;
    daq.onUndecodable([&](const std::string& channel, std::size_t bytes, uint64_t count) {
      if (now() < next_report_s) return;
      next_report_s = now() + 5.0;
      std::cerr << "virtual_bin: " << count << " packet(s) on " << channel << " did not decode (latest " << bytes
                << " bytes); dropped (next report in 5 s at the earliest)\n";
    });
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    std::cerr << "virtual_bin: DAQ emulation on " << url << ", truth run " << truth_path << ", boot id "
              << bin.bootId() << "\n";
    int last_pass = 0, last_host_restarts = 0;
    while (!g_stop && (duration_s <= 0.0 || now() < duration_s)) {
      daq.read(0.001);
      bin.setUndecodablePackets(daq.undecodableTotal());
      bin.advance(now(), sink);
      if (bin.hostRestarts() != last_host_restarts) {
        last_host_restarts = bin.hostRestarts();
        std::cerr << "virtual_bin: a new host driver (boot id " << bin.hostBootId()
                  << "): its command sequence is followed from its start (host restarts: " << last_host_restarts
                  << ")\n";
      }
      if (bin.passId() != last_pass) {
        last_pass = bin.passId();
        std::cerr << "virtual_bin: pass " << last_pass << " started\n";
      }
    }
    std::cerr << "virtual_bin: stopped (refused commands: " << bin.refusedCommands()
              << ", undecodable packets: " << daq.undecodableTotal() << ")\n";
  } catch (const std::exception& e) {
    std::cerr << "virtual_bin: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
