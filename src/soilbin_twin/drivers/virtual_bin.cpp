// SPDX-License-Identifier: MIT
#include "soilbin_twin/drivers/virtual_bin.h"

#include <algorithm>
#include <cmath>

namespace soilbin_twin::drivers {
namespace {
constexpr double kStepS = 1.0e-3;  // emulation step [s]
const Eigen::Vector3d kGravity(0.0, 0.0, -9.80665);
}  // namespace

VirtualBin::VirtualBin(const DaqConfig& config, core::TruthRun truth, int64_t boot_id)
    : config_(config),
      truth_(std::move(truth)),
      cart_(config.cart, config.seed * 7919 + 1),
      imu_(config.imu, config.seed * 7919 + 2),
      boot_id_(boot_id) {
  for (int ch = 0; ch < 3; ++ch)
    gauges_[ch] = std::make_unique<sensors::StrainGaugeModel>(config.gauges[ch],
                                                              config.seed * 7919 + 10 + ch);
  const auto& pts = truth_.vpPoints();
  for (std::size_t i = 1; i < pts.size(); ++i)
    if (!(pts[i].x_m > pts[i - 1].x_m))
      throw core::ConfigError("truth run: vertical_penetrometer.points must have strictly "
                              "increasing x_m (point " + std::to_string(i) + ")");
  if (!pts.empty() && pts.front().x_m < 0.0)
    throw core::ConfigError("truth run: vertical_penetrometer.points[0].x_m must be >= 0");
}

int64_t VirtualBin::deviceTimeUs(double sim_s) const {
  const double device_s =
      config_.device_clock_offset_s + sim_s * (1.0 + 1e-6 * config_.device_clock_drift_ppm);
  return static_cast<int64_t>(std::llround(device_s * 1e6));
}

Eigen::Vector3d VirtualBin::sensorPositionAt(double x_m) const {
  return truth_.hasSensor() ? truth_.sensorPosition(x_m) : config_.sensor_rest_position_m;
}

Eigen::Quaterniond VirtualBin::sensorOrientationAt(double x_m) const {
  return truth_.hasSensor() ? truth_.sensorOrientation(x_m) : Eigen::Quaterniond::Identity();
}

void VirtualBin::noteHost(int64_t host_boot_id) {
  if (host_seen_ && host_boot_id == host_boot_id_) return;
  if (host_seen_) ++host_restarts_;  // a restarted host: its sequence starts again
  host_seen_ = true;
  host_boot_id_ = host_boot_id;
  last_command_sequence_ = -1;
}

void VirtualBin::hostHeartbeat(double now_s, int64_t host_boot_id) {
  noteHost(host_boot_id);
  last_heartbeat_s_ = now_s;
}

void VirtualBin::command(const soilbin_lcm::cart_command_t& cmd, double now_s) {
  noteHost(cmd.boot_id);
  if (cmd.sequence <= last_command_sequence_) return;  // repeat of an old command
  last_command_sequence_ = cmd.sequence;
  using C = soilbin_lcm::cart_command_t;
  const bool busy = cart_.phase() == sensors::CartPhase::kRunning ||
                    cart_.phase() == sensors::CartPhase::kStopping || vp_running_;
  switch (cmd.command) {
    case C::ESTOP:
      estop_ = true;
      cart_.stop(sensors::StopReason::kEstop);
      if (vp_running_) {
        vp_stop_reason_ = sensors::StopReason::kEstop;
        if (vp_stage_ != VpStage::kTransit) vp_stage_ = VpStage::kRetract;
      }
      return;
    case C::RESET:
      if (!busy) estop_ = false;
      return;
    case C::STOP:
      cart_.stop(sensors::StopReason::kCommand);
      if (vp_running_) {
        vp_stop_reason_ = sensors::StopReason::kCommand;
        if (vp_stage_ != VpStage::kTransit) vp_stage_ = VpStage::kRetract;
      }
      return;
    case C::START: {
      sensors::PassRequest req{cmd.tool, cmd.speed_mps, cmd.pass_length_m, cmd.tool_depth_m};
      const bool heartbeat_ok = now_s - last_heartbeat_s_ <= config_.cart.heartbeat_timeout_s;
      const bool vp_without_points = cmd.tool == "vp" && truth_.vpPoints().empty();
      if (estop_ || busy || !heartbeat_ok || vp_without_points ||
          !sensors::checkPassRequest(req, config_.cart).empty()) {
        ++refused_commands_;
        return;
      }
      ++pass_id_;
      tool_ = cmd.tool;
      tool_depth_m_ = cmd.tool_depth_m;
      heartbeat_lost_ = false;
      cart_.place(0.0);  // every pass starts at the start of the measuring section
      imu_poses_.clear();
      if (tool_ == "vp") {
        vp_running_ = true;
        vp_stop_reason_ = sensors::StopReason::kNone;
        vp_index_ = 0;
        vp_depth_m_ = 0.0;
        vp_push_speed_mps_ = cmd.speed_mps;
        vp_max_depth_m_ = cmd.tool_depth_m;
        vp_stage_ = VpStage::kTransit;
        cart_.start(config_.cart.vp_transit_speed_mps,
                    std::max(1e-3, truth_.vpPoints()[0].x_m - cart_.positionM()));
      } else {
        cart_.start(cmd.speed_mps, cmd.pass_length_m);
      }
      return;
    }
    default:
      ++refused_commands_;
  }
}

void VirtualBin::stepVerticalPass() {
  // Transit along the bin to the point, push at the commanded speed to the maximum depth
  // (or the deepest row of the truth run), retract at twice the push speed, next point.
  const auto& points = truth_.vpPoints();
  const bool aborted = vp_stop_reason_ != sensors::StopReason::kNone;
  switch (vp_stage_) {
    case VpStage::kTransit:
      if (cart_.phase() == sensors::CartPhase::kStopped) {
        if (aborted || cart_.stopReason() != sensors::StopReason::kEndOfSection) {
          if (!aborted) vp_stop_reason_ = cart_.stopReason();
          vp_running_ = false;
          vp_stage_ = VpStage::kNone;
        } else {
          vp_stage_ = VpStage::kPush;
        }
      }
      break;
    case VpStage::kPush: {
      const double max_depth = std::min(vp_max_depth_m_, points[vp_index_].depth_m.back());
      vp_depth_m_ = std::min(max_depth, vp_depth_m_ + vp_push_speed_mps_ * kStepS);
      if (vp_depth_m_ >= max_depth || aborted) vp_stage_ = VpStage::kRetract;
      break;
    }
    case VpStage::kRetract:
      vp_depth_m_ = std::max(0.0, vp_depth_m_ - 2.0 * vp_push_speed_mps_ * kStepS);
      if (vp_depth_m_ <= 0.0) {
        if (aborted || vp_index_ + 1 >= points.size()) {
          if (!aborted) vp_stop_reason_ = sensors::StopReason::kEndOfSection;
          vp_running_ = false;
          vp_stage_ = VpStage::kNone;
        } else {
          ++vp_index_;
          vp_stage_ = VpStage::kTransit;
          cart_.start(config_.cart.vp_transit_speed_mps,
                      points[vp_index_].x_m - cart_.positionM());
        }
      }
      break;
    case VpStage::kNone:
      break;
  }
}

void VirtualBin::emitImu(DaqSink& sink) {
  // The IMU sample for t_k is computed when the pose at t_{k+1} is known (one sample
  // of latency): central differences give the world acceleration and the body rate.
  const double h = 1.0 / config_.imu.rate_hz;
  // Cart position at the exact sample time, between the last two 1 ms steps.
  const double t_sample = (next_imu_index_ - 1) * h;
  const double f = std::clamp((t_sample - (sim_time_s_ - kStepS)) / kStepS, 0.0, 1.0);
  const double x = previous_x_m_ + f * (cart_.positionM() - previous_x_m_);
  imu_poses_.emplace_back(sensorPositionAt(x), sensorOrientationAt(x));
  if (imu_poses_.size() < 3) {
    if (imu_poses_.size() == 1) imu_poses_.push_front(imu_poses_.front());  // at rest before
    if (imu_poses_.size() < 3) return;
  }
  while (imu_poses_.size() > 3) imu_poses_.pop_front();
  const auto& [p0, q0] = imu_poses_[0];
  const auto& [p1, q1] = imu_poses_[1];
  const auto& [p2, q2] = imu_poses_[2];
  const Eigen::Vector3d accel_world = (p2 - 2.0 * p1 + p0) / (h * h);
  const Eigen::Vector3d specific_force = q1.conjugate() * (accel_world - kGravity);
  // Body rate: q2 = q0 ⊗ exp(ω·2h/2)  ⇒  ω = angle·axis / (2h) in the body frame.
  Eigen::AngleAxisd delta(q0.conjugate() * q2);
  Eigen::Vector3d rate = delta.angle() * delta.axis() / (2.0 * h);
  if (delta.angle() > M_PI) rate = (delta.angle() - 2.0 * M_PI) * delta.axis() / (2.0 * h);
  const double t_k = t_sample - h;  // time of the centre pose
  const auto raw = imu_.measure(t_k, specific_force, rate, Eigen::Vector3d(2e-5, 0.0, -4e-5));
  soilbin_lcm::imu_sample_t s;
  s.device_time_us = deviceTimeUs(t_k);
  s.sequence = static_cast<int32_t>(raw.sequence);
  for (int i = 0; i < 3; ++i) {
    s.accel_counts[i] = raw.accel_counts[i];
    s.gyro_counts[i] = raw.gyro_counts[i];
    s.mag_counts[i] = raw.mag_counts[i];
  }
  s.flags = static_cast<int8_t>(raw.flags);
  s.boot_id = boot_id_;
  sink.imu(s);
}

void VirtualBin::step(DaqSink& sink) {
  const bool moving = cart_.phase() == sensors::CartPhase::kRunning ||
                      cart_.phase() == sensors::CartPhase::kStopping || vp_running_;
  if (moving && !heartbeat_lost_ &&
      sim_time_s_ - last_heartbeat_s_ > config_.cart.heartbeat_timeout_s) {
    heartbeat_lost_ = true;
    cart_.stop(sensors::StopReason::kHeartbeatLost);
    if (vp_running_) {
      vp_stop_reason_ = sensors::StopReason::kHeartbeatLost;
      if (vp_stage_ != VpStage::kTransit) vp_stage_ = VpStage::kRetract;
    }
  }
  previous_x_m_ = cart_.positionM();
  cart_.step(kStepS);
  if (vp_running_) stepVerticalPass();
  sim_time_s_ += kStepS;
  ++step_index_;

  const double x = cart_.positionM();
  const auto every = [&](double rate_hz) {
    const int64_t n = std::max<int64_t>(1, std::llround(1.0 / (rate_hz * kStepS)));
    return step_index_ % n == 0;
  };
  if (every(config_.gauge_rate_hz)) {
    const bool pushing = vp_running_ && vp_stage_ == VpStage::kPush;
    // Horizontal tools are loaded only while their pass moves the cart; after the end the
    // tools are lifted out and the cart returned, so the next tare sees zero load.
    const bool horizontal_active = !vp_running_ && tool_ != "vp" &&
                                   (cart_.phase() == sensors::CartPhase::kRunning ||
                                    cart_.phase() == sensors::CartPhase::kStopping);
    const double forces[3] = {
        horizontal_active && (tool_ == "hp" || tool_ == "hp_sweep") ? truth_.at("hp_cone_force_n", x) : 0.0,
        horizontal_active && (tool_ == "sweep" || tool_ == "hp_sweep") ? truth_.at("sweep_force_n", x) : 0.0,
        pushing ? truth_.vpForce(vp_index_, vp_depth_m_) : 0.0};
    for (int ch = 0; ch < 3; ++ch) {
      soilbin_lcm::strain_gauge_sample_t g;
      g.device_time_us = deviceTimeUs(sim_time_s_);
      g.sequence = static_cast<int32_t>(gauge_sequence_[ch]++);
      g.channel = static_cast<int8_t>(ch);
      g.raw_counts = gauges_[ch]->measure(forces[ch]);
      g.boot_id = boot_id_;
      sink.gauge(g);
    }
  }
  const double imu_period = 1.0 / config_.imu.rate_hz;
  while (static_cast<double>(next_imu_index_) * imu_period <= sim_time_s_ + 1e-12) {
    ++next_imu_index_;
    emitImu(sink);
  }
  if (every(config_.cart_state_rate_hz)) {
    soilbin_lcm::cart_state_t s;
    s.device_time_us = deviceTimeUs(sim_time_s_);
    s.sequence = static_cast<int32_t>(state_sequence_++);
    s.encoder_ticks = cart_.encoderTicks();
    s.vertical_encoder_ticks =
        static_cast<int64_t>(std::floor(vp_depth_m_ * config_.cart.vertical_ticks_per_m));
    s.velocity_mps = cart_.velocityMps();
    s.tool_depth_m = tool_depth_m_;
    s.limit_start = x <= 0.0;
    s.limit_end = x >= config_.cart.measuring_section_length_m;
    s.estop = estop_;
    if (tool_ == "vp") {
      s.phase = static_cast<int8_t>(vp_running_ ? sensors::CartPhase::kRunning
                                    : pass_id_ > 0 ? sensors::CartPhase::kStopped
                                                   : sensors::CartPhase::kIdle);
      s.stop_reason = static_cast<int8_t>(vp_running_ ? sensors::StopReason::kNone : vp_stop_reason_);
    } else {
      s.phase = static_cast<int8_t>(cart_.phase());
      s.stop_reason = static_cast<int8_t>(cart_.stopReason());
    }
    s.command_sequence = last_command_sequence_;
    s.pass_id = pass_id_;
    s.tool = tool_;
    s.vp_point = static_cast<int8_t>(vp_running_ && vp_stage_ == VpStage::kPush ? vp_index_ : -1);
    s.boot_id = boot_id_;
    s.host_boot_id = host_boot_id_;
    s.host_restarts = host_restarts_;
    s.undecodable_packets = static_cast<int64_t>(undecodable_packets_);
    sink.cartState(s);
  }
  if (every(config_.heartbeat_rate_hz)) {
    soilbin_lcm::heartbeat_t hb;
    hb.time_us = deviceTimeUs(sim_time_s_);
    hb.sequence = static_cast<int32_t>(heartbeat_sequence_++);
    hb.source = "virtual_bin";
    hb.boot_id = boot_id_;
    sink.heartbeat(hb);
  }
}

void VirtualBin::advance(double now_s, DaqSink& sink) {
  while (sim_time_s_ + kStepS <= now_s + 1e-12) step(sink);
}

}  // namespace soilbin_twin::drivers
