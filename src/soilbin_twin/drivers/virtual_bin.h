// SPDX-License-Identifier: MIT
#pragma once

#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <deque>
#include <memory>
#include <string>

#include <soilbin_lcm/cart_command_t.hpp>
#include <soilbin_lcm/cart_state_t.hpp>
#include <soilbin_lcm/heartbeat_t.hpp>
#include <soilbin_lcm/imu_sample_t.hpp>
#include <soilbin_lcm/strain_gauge_sample_t.hpp>

#include "soilbin_twin/core/truth_run.h"
#include "soilbin_twin/drivers/daq_config.h"
#include "soilbin_twin/sensors/cart_model.h"
#include "soilbin_twin/sensors/imu_model.h"
#include "soilbin_twin/sensors/strain_gauge_model.h"

namespace soilbin_twin::drivers {

/// Where the virtual bin sends what it "measures" (LCM in the program, a vector in tests).
class DaqSink {
 public:
  virtual ~DaqSink() = default;
  virtual void gauge(const soilbin_lcm::strain_gauge_sample_t& s) = 0;
  virtual void imu(const soilbin_lcm::imu_sample_t& s) = 0;
  virtual void cartState(const soilbin_lcm::cart_state_t& s) = 0;
  virtual void heartbeat(const soilbin_lcm::heartbeat_t& s) = 0;
};

/// Emulator of the cart DAQ: obeys cart commands, moves the cart (run-up, the paper's
/// speed spread, braking at the end of the measuring section, e-stop, heartbeat loss),
/// and streams the gauges (100 Hz), the buried IMU (150 Hz) and the cart state (100 Hz)
/// through the sensor models, with what they measure taken from a truth run.
///
/// Time: `advance(now_s)` runs the emulation in 1 ms steps up to `now_s` (host seconds
/// since construction, any origin). Device timestamps run on a DAQ clock with an offset
/// and a drift (DaqConfig) so that the drivers' clock mapping is exercised.
///
/// Restarts: every message carries `boot_id` (one per VirtualBin), so the drivers see a
/// restarted DAQ. A command or heartbeat with a host boot id other than the last one is a
/// restarted (or another) host driver: its command sequence is followed from its start
/// (the old host's count no longer applies) and the change is counted (`hostRestarts()`,
/// and `host_restarts` of the cart state).
class VirtualBin {
 public:
  VirtualBin(const DaqConfig& config, core::TruthRun truth, int64_t boot_id = 1);

  void command(const soilbin_lcm::cart_command_t& cmd, double now_s);
  /// A host heartbeat at `now_s` from the host started as `host_boot_id`.
  void hostHeartbeat(double now_s, int64_t host_boot_id = 0);
  void advance(double now_s, DaqSink& sink);
  /// Packets on the command and heartbeat channels that did not decode (reported in the
  /// cart state; the LCM program sets it from LcmDaq).
  void setUndecodablePackets(uint64_t n) { undecodable_packets_ = n; }

  const sensors::CartMotion& cart() const { return cart_; }
  double simTimeS() const { return sim_time_s_; }
  int passId() const { return pass_id_; }
  bool estopLatched() const { return estop_; }
  /// Commands refused by the DAQ itself (outside its limits, or no host heartbeat).
  int refusedCommands() const { return refused_commands_; }
  int64_t bootId() const { return boot_id_; }
  /// Times a new host boot id replaced the previous one.
  int hostRestarts() const { return host_restarts_; }
  int64_t hostBootId() const { return host_boot_id_; }

 private:
  void step(DaqSink& sink);
  void stepVerticalPass();
  void emitImu(DaqSink& sink);
  int64_t deviceTimeUs(double sim_s) const;
  Eigen::Vector3d sensorPositionAt(double x_m) const;
  Eigen::Quaterniond sensorOrientationAt(double x_m) const;
  void noteHost(int64_t host_boot_id);

  DaqConfig config_;
  core::TruthRun truth_;
  sensors::CartMotion cart_;
  std::array<std::unique_ptr<sensors::StrainGaugeModel>, 3> gauges_;
  sensors::ImuModel imu_;
  double sim_time_s_ = 0.0;
  double last_heartbeat_s_ = -1e9;
  int64_t step_index_ = 0;
  int64_t next_imu_index_ = 0;
  std::array<uint32_t, 3> gauge_sequence_{};
  uint32_t state_sequence_ = 0, heartbeat_sequence_ = 0;
  int32_t last_command_sequence_ = -1;  // of the host `host_boot_id_`
  int64_t boot_id_ = 1;
  int64_t host_boot_id_ = 0;
  bool host_seen_ = false;
  int host_restarts_ = 0;
  uint64_t undecodable_packets_ = 0;
  int pass_id_ = 0;
  int refused_commands_ = 0;
  bool estop_ = false;
  std::string tool_ = "hp_sweep";
  double tool_depth_m_ = 0.25;
  // Vertical penetrometer pass.
  enum class VpStage { kNone, kTransit, kPush, kRetract } vp_stage_ = VpStage::kNone;
  std::size_t vp_index_ = 0;
  double vp_depth_m_ = 0.0, vp_push_speed_mps_ = 0.02, vp_max_depth_m_ = 0.0;
  bool vp_running_ = false;
  sensors::StopReason vp_stop_reason_ = sensors::StopReason::kNone;
  bool heartbeat_lost_ = false;
  double previous_x_m_ = 0.0;  // cart position one emulation step ago
  // IMU history for central differences: pose at t_{k-1}, t_k, t_{k+1}.
  std::deque<std::pair<Eigen::Vector3d, Eigen::Quaterniond>> imu_poses_;
};

}  // namespace soilbin_twin::drivers
