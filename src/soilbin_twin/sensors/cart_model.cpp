// SPDX-License-Identifier: MIT
#include "soilbin_twin/sensors/cart_model.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace soilbin_twin::sensors {

const std::vector<std::string> kToolNames = {"hp", "sweep", "hp_sweep", "vp"};

CartConfig CartConfig::load(const core::ConfigNode& n) {
  using core::Range;
  CartConfig c;
  c.encoder_ticks_per_m = n.number("encoder_ticks_per_m", c.encoder_ticks_per_m, Range::closed(1.0, 1e8));
  c.vertical_ticks_per_m = n.number("vertical_ticks_per_m", c.vertical_ticks_per_m, Range::closed(1.0, 1e8));
  c.measuring_section_length_m =
      n.number("measuring_section_length_m", c.measuring_section_length_m, Range::closed(0.1, 100.0));
  c.min_speed_mps = n.number("min_speed_mps", c.min_speed_mps, Range::closed(0.0, 10.0));
  c.max_speed_mps = n.number("max_speed_mps", c.max_speed_mps, Range{0.0, 10.0, true, false});
  c.acceleration_mps2 = n.number("acceleration_mps2", c.acceleration_mps2, Range{0.0, 50.0, true, false});
  c.deceleration_mps2 = n.number("deceleration_mps2", c.deceleration_mps2, Range{0.0, 50.0, true, false});
  c.estop_deceleration_mps2 =
      n.number("estop_deceleration_mps2", c.estop_deceleration_mps2, Range{0.0, 100.0, true, false});
  c.speed_std_mps = n.number("speed_std_mps", c.speed_std_mps, Range::closed(0.0, 1.0));
  c.speed_correlation_time_s =
      n.number("speed_correlation_time_s", c.speed_correlation_time_s, Range{0.0, 100.0, true, false});
  c.min_tool_depth_m = n.number("min_tool_depth_m", c.min_tool_depth_m, Range::closed(0.0, 2.0));
  c.max_tool_depth_m = n.number("max_tool_depth_m", c.max_tool_depth_m, Range::closed(0.0, 2.0));
  c.vp_max_push_speed_mps =
      n.number("vp_max_push_speed_mps", c.vp_max_push_speed_mps, Range{0.0, 1.0, true, false});
  c.vp_transit_speed_mps =
      n.number("vp_transit_speed_mps", c.vp_transit_speed_mps, Range{0.0, 2.0, true, false});
  c.heartbeat_timeout_s = n.number("heartbeat_timeout_s", c.heartbeat_timeout_s, Range{0.0, 60.0, true, false});
  for (const auto& p : c.validate()) throw n.error("", p);
  return c;
}

std::vector<std::string> CartConfig::validate() const {
  std::vector<std::string> problems;
  if (!(min_speed_mps < max_speed_mps)) problems.push_back("min_speed_mps must be < max_speed_mps");
  if (!(min_tool_depth_m <= max_tool_depth_m))
    problems.push_back("min_tool_depth_m must be <= max_tool_depth_m");
  if (!(encoder_ticks_per_m > 0 && vertical_ticks_per_m > 0))
    problems.push_back("encoder resolutions must be > 0");
  if (!(acceleration_mps2 > 0 && deceleration_mps2 > 0 && estop_deceleration_mps2 > 0))
    problems.push_back("accelerations must be > 0");
  return problems;
}

const char* toString(StopReason r) {
  switch (r) {
    case StopReason::kNone: return "none";
    case StopReason::kEndOfSection: return "end_of_section";
    case StopReason::kCommand: return "stop_command";
    case StopReason::kEstop: return "estop";
    case StopReason::kHeartbeatLost: return "heartbeat_lost";
    case StopReason::kFault: return "fault";
  }
  return "unknown";
}

const char* toString(CartPhase p) {
  switch (p) {
    case CartPhase::kIdle: return "idle";
    case CartPhase::kRunning: return "running";
    case CartPhase::kStopping: return "stopping";
    case CartPhase::kStopped: return "stopped";
  }
  return "unknown";
}

std::string checkPassRequest(const PassRequest& r, const CartConfig& c) {
  std::ostringstream why;
  if (std::find(kToolNames.begin(), kToolNames.end(), r.tool) == kToolNames.end()) {
    why << "tool '" << r.tool << "' is unknown; allowed: hp, sweep, hp_sweep, vp";
  } else if (r.tool == "vp") {
    if (!(r.speed_mps > 0.0 && r.speed_mps <= c.vp_max_push_speed_mps))
      why << "push speed " << r.speed_mps << " m/s is outside (0, " << c.vp_max_push_speed_mps
          << "] m/s";
  } else if (!(r.speed_mps >= c.min_speed_mps && r.speed_mps <= c.max_speed_mps)) {
    why << "speed " << r.speed_mps << " m/s is outside [" << c.min_speed_mps << ", "
        << c.max_speed_mps << "] m/s";
  } else if (!(r.distance_m > 0.0 && r.distance_m <= c.measuring_section_length_m)) {
    why << "distance " << r.distance_m << " m is outside (0, " << c.measuring_section_length_m
        << "] m (the measuring section)";
  }
  if (why.str().empty() && !(r.depth_m >= c.min_tool_depth_m && r.depth_m <= c.max_tool_depth_m))
    why << "depth " << r.depth_m << " m is outside [" << c.min_tool_depth_m << ", "
        << c.max_tool_depth_m << "] m";
  return why.str();
}

CartMotion::CartMotion(const CartConfig& config, uint64_t seed) : config_(config), rng_(seed) {}

void CartMotion::start(double speed_mps, double distance_m) {
  set_speed_mps_ = speed_mps;
  end_m_ = position_m_ + distance_m;
  speed_deviation_mps_ = 0.0;
  phase_ = CartPhase::kRunning;
  stop_reason_ = StopReason::kNone;
}

void CartMotion::place(double position_m) {
  if (phase_ == CartPhase::kRunning || phase_ == CartPhase::kStopping) return;
  position_m_ = position_m;
  velocity_mps_ = 0.0;
}

void CartMotion::stop(StopReason reason) {
  if (phase_ != CartPhase::kRunning) {
    if (reason == StopReason::kEstop && phase_ == CartPhase::kStopping) {
      stop_reason_ = reason;
      stop_decel_mps2_ = config_.estop_deceleration_mps2;
    }
    return;
  }
  phase_ = CartPhase::kStopping;
  stop_reason_ = reason;
  stop_decel_mps2_ =
      reason == StopReason::kEstop ? config_.estop_deceleration_mps2 : config_.deceleration_mps2;
}

int64_t CartMotion::encoderTicks() const {
  return static_cast<int64_t>(std::floor(position_m_ * config_.encoder_ticks_per_m));
}

void CartMotion::step(double dt_s) {
  if (phase_ == CartPhase::kIdle || phase_ == CartPhase::kStopped) {
    velocity_mps_ = 0.0;
    return;
  }
  if (phase_ == CartPhase::kRunning) {
    // Ornstein–Uhlenbeck speed deviation: stationary std = speed_std_mps.
    const double tau = config_.speed_correlation_time_s;
    speed_deviation_mps_ += -speed_deviation_mps_ * dt_s / tau +
                            config_.speed_std_mps * std::sqrt(2.0 * dt_s / tau) * normal_(rng_);
    const double target = std::max(0.0, set_speed_mps_ + speed_deviation_mps_);
    const double dv_max = config_.acceleration_mps2 * dt_s;
    velocity_mps_ += std::clamp(target - velocity_mps_, -dv_max, dv_max);
    // Brake point: from here the normal deceleration stops the cart at end_m_.
    const double remaining = end_m_ - position_m_;
    if (remaining <= velocity_mps_ * velocity_mps_ / (2.0 * config_.deceleration_mps2) + 1e-9) {
      phase_ = CartPhase::kStopping;
      stop_reason_ = StopReason::kEndOfSection;
      stop_decel_mps2_ = remaining > 1e-6 ? velocity_mps_ * velocity_mps_ / (2.0 * remaining)
                                          : config_.deceleration_mps2;
    }
  } else {  // kStopping
    velocity_mps_ = std::max(0.0, velocity_mps_ - stop_decel_mps2_ * dt_s);
  }
  position_m_ += velocity_mps_ * dt_s;
  if (phase_ == CartPhase::kStopping) {
    if (stop_reason_ == StopReason::kEndOfSection && position_m_ >= end_m_) {
      position_m_ = end_m_;
      velocity_mps_ = 0.0;
    }
    if (velocity_mps_ <= 0.0) {
      velocity_mps_ = 0.0;
      phase_ = CartPhase::kStopped;
    }
  }
}

}  // namespace soilbin_twin::sensors
