// SPDX-License-Identifier: MIT
// Throughput of the trajectory fusion: samples processed per second and the ratio to real
// time (issue #3 goal: >= 1000x real time). Prints figures; asserts nothing.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "soilbin_twin/fusion/trajectory_fusion.h"
#include "soilbin_twin/sensors/imu_model.h"

namespace {

using soilbin_twin::fusion::ComputeOptions;
using soilbin_twin::fusion::FusionConfig;
using soilbin_twin::fusion::ImuMeasurement;
using soilbin_twin::fusion::TrajectoryFusion;

/// A recording of `passes` rest → drag → rest passes (3 s rest, 2.5 s drag of 0.8 m forward,
/// 50 mm sideways and a 60 mm lift, 3 s rest), through the project's IMU model at 150 Hz.
std::vector<ImuMeasurement> recording(int passes, uint64_t seed) {
  soilbin_twin::sensors::ImuModel model(soilbin_twin::sensors::ImuModelConfig{}, seed);
  const double rate = 150.0, rest = 3.0, move = 2.5, g = 9.80665;
  const double period = rest + move;
  const double total = passes * period + rest;
  std::vector<ImuMeasurement> out;
  for (std::size_t k = 0; k <= static_cast<std::size_t>(total * rate); ++k) {
    const double t = k / rate;
    const double local = std::fmod(t, period) - rest;
    Eigen::Vector3d a = Eigen::Vector3d::Zero();
    if (local > 0.0 && t < passes * period) {
      const double u = local / move;
      const double mj2 = (60 * u - 180 * u * u + 120 * u * u * u) / (move * move);
      const double b2 = 64.0 * (6 * u - 36 * u * u + 60 * u * u * u - 30 * u * u * u * u) / (move * move);
      a = Eigen::Vector3d(0.8, 0.05, 0.0) * mj2 + Eigen::Vector3d(0, 0, 0.06) * b2;
    }
    const auto si = model.toSI(model.measure(t, a + Eigen::Vector3d(0, 0, g),
                                             Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()));
    ImuMeasurement m;
    m.time_s = si.time_s;
    m.accel_mps2 = si.accel_mps2;
    m.gyro_radps = si.gyro_radps;
    m.accel_saturated = si.accel_saturated;
    m.gyro_saturated = si.gyro_saturated;
    out.push_back(m);
  }
  return out;
}

void bench(const char* name, const std::vector<ImuMeasurement>& samples, int repeats) {
  const FusionConfig cfg;
  const double duration = samples.back().time_s - samples.front().time_s;
  double checksum = 0.0;
  std::size_t rests = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int r = 0; r < repeats; ++r) {
    TrajectoryFusion fusion(cfg);  // live pattern: one sample at a time, compute at the end
    for (const auto& s : samples) fusion.addSample(s);
    const auto result = fusion.compute();
    checksum += result.displacement().norm();
    rests = result.rests.size();
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double per_run = wall / repeats;
  const double rate = static_cast<double>(samples.size()) / per_run;
  std::printf("%-34s %7zu samples (%6.1f s): %8.2f ms per run, %10.0f samples/s, %7.0fx real time"
              " (rests %zu, |d| %.3f m)\n",
              name, samples.size(), duration, 1e3 * per_run, rate, duration / per_run, rests,
              checksum / repeats);
}

}  // namespace

int main() {
  bench("one pass (rest, drag, rest)", recording(1, 1), 50);
  bench("10 passes in one recording", recording(10, 2), 10);
  bench("60 passes in one recording", recording(60, 3), 3);
  return 0;
}
