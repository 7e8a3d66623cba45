// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "soilbin_twin/core/yaml_config.h"

namespace soilbin_twin::sensors {

/// Limits and dynamics of the soil-bin cart (paper §2.2: mean speed 0.5 m/s with a
/// standard deviation of 0.043 m/s over the pass).
struct CartConfig {
  double encoder_ticks_per_m = 1.0e4;      ///< horizontal encoder resolution [ticks/m]
  double vertical_ticks_per_m = 1.0e5;     ///< vertical-penetrometer axis encoder [ticks/m]
  double measuring_section_length_m = 3.0; ///< usable pass length [m]
  double min_speed_mps = 0.05;             ///< slowest accepted set-point [m/s]
  double max_speed_mps = 1.0;              ///< fastest accepted set-point [m/s]
  double acceleration_mps2 = 0.5;          ///< run-up acceleration [m/s²]
  double deceleration_mps2 = 1.0;          ///< normal stop [m/s²]
  double estop_deceleration_mps2 = 5.0;    ///< emergency stop [m/s²]
  double speed_std_mps = 0.043;            ///< speed spread around the set-point [m/s]
  double speed_correlation_time_s = 0.3;   ///< correlation time of the spread [s]
  double min_tool_depth_m = 0.0;           ///< shallowest tool depth [m]
  double max_tool_depth_m = 0.35;          ///< deepest tool depth [m]
  double vp_max_push_speed_mps = 0.1;      ///< vertical penetrometer push limit [m/s]
  double vp_transit_speed_mps = 0.2;       ///< cart speed between VP points [m/s]
  double heartbeat_timeout_s = 0.5;        ///< the DAQ stops the cart after this silence [s]

  static CartConfig load(const core::ConfigNode& node);
  std::vector<std::string> validate() const;
};

/// Why a pass ended (also carried in RunEvent and the LCM cart state).
enum class StopReason : uint8_t {
  kNone = 0,
  kEndOfSection = 1,
  kCommand = 2,
  kEstop = 3,
  kHeartbeatLost = 4,
  kFault = 5,
};
const char* toString(StopReason r);

enum class CartPhase : uint8_t { kIdle = 0, kRunning = 1, kStopping = 2, kStopped = 3 };
const char* toString(CartPhase p);

/// A pass request, checked against CartConfig before it is sent.
struct PassRequest {
  std::string tool = "hp_sweep";  ///< hp, sweep, hp_sweep or vp
  double speed_mps = 0.5;         ///< horizontal set-point (vp: push speed) [m/s]
  double distance_m = 3.0;        ///< pass length (vp: unused, points come from the bin) [m]
  double depth_m = 0.25;          ///< tool depth (vp: maximum push depth) [m]
};
/// Empty when the request is inside the limits, else the reason it is refused.
std::string checkPassRequest(const PassRequest& request, const CartConfig& config);
extern const std::vector<std::string> kToolNames;

/// Horizontal cart kinematics: accelerate to the set-point, follow it with a correlated
/// (Ornstein–Uhlenbeck) speed spread, brake so that it stops exactly at the pass end.
class CartMotion {
 public:
  CartMotion(const CartConfig& config, uint64_t seed);
  void start(double speed_mps, double distance_m);
  /// Put the idle or stopped cart at `position_m` (returned to the start between passes).
  void place(double position_m);
  /// Controlled stop (kCommand, kHeartbeatLost) or emergency stop (kEstop).
  void stop(StopReason reason);
  void step(double dt_s);

  double positionM() const { return position_m_; }
  double velocityMps() const { return velocity_mps_; }
  CartPhase phase() const { return phase_; }
  StopReason stopReason() const { return stop_reason_; }
  int64_t encoderTicks() const;

 private:
  CartConfig config_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  double position_m_ = 0.0, velocity_mps_ = 0.0;
  double set_speed_mps_ = 0.0, end_m_ = 0.0, speed_deviation_mps_ = 0.0;
  double stop_decel_mps2_ = 0.0;
  CartPhase phase_ = CartPhase::kIdle;
  StopReason stop_reason_ = StopReason::kNone;
};

}  // namespace soilbin_twin::sensors
