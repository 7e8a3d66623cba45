// SPDX-License-Identifier: MIT
#pragma once

#include <Eigen/Core>

#include <array>
#include <string>

#include "soilbin_twin/core/device_clock_mapper.h"
#include "soilbin_twin/sensors/cart_model.h"
#include "soilbin_twin/sensors/imu_model.h"
#include "soilbin_twin/sensors/strain_gauge_model.h"

namespace soilbin_twin::drivers {

/// Gauge channel numbers on the wire (strain_gauge_sample_t.channel).
enum GaugeChannel : int { kHpCone = 0, kSweep = 1, kVerticalPenetrometer = 2 };
const char* gaugeName(int channel);  ///< hp_cone, sweep, vp
int gaugeChannelFromName(const std::string& name);  ///< -1 if unknown

/// Description of the cart DAQ shared by the drivers and the virtual bin
/// (config/daq.yaml): rates, calibrations, sensor models, cart limits, geometry.
struct DaqConfig {
  double gauge_rate_hz = 100.0;       ///< strain-gauge sampling [Hz] (paper: 100 Hz)
  double cart_state_rate_hz = 100.0;  ///< cart state messages [Hz]
  double heartbeat_rate_hz = 5.0;     ///< host and DAQ heartbeats [Hz]
  std::array<sensors::StrainGaugeConfig, 3> gauges;  ///< by GaugeChannel
  /// Cone projected area of each gauge [m²] (0 for the sweep, which has no cone):
  /// HP 3.33 cm², VP 1 cm² (paper §2.2, §2.5).
  std::array<double, 3> projected_area_m2{3.33e-4, 0.0, 1.0e-4};
  sensors::ImuModelConfig imu;
  sensors::CartConfig cart;
  core::ClockMapperConfig clock;      ///< drivers' device → host time mapping
  /// Sensor pose used when a truth run has no sensor columns (bin frame) [m].
  Eigen::Vector3d sensor_rest_position_m{1.5, 0.0, -0.2};

  // Emulation only (virtual bin): DAQ clock model, seed, truth run.
  double device_clock_offset_s = 1000.0;  ///< DAQ clock − host clock at start [s]
  double device_clock_drift_ppm = 40.0;   ///< DAQ clock rate error [ppm]
  uint64_t seed = 1;                      ///< noise seed (fixed, never from the clock)

  /// Load config/daq.yaml (sections daq, gauges, imu, cart, clock_mapping, sensor,
  /// emulation). Unknown keys, wrong types and out-of-range values throw ConfigError.
  static DaqConfig loadFile(const std::string& path);
};

}  // namespace soilbin_twin::drivers
