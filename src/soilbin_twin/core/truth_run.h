// SPDX-License-Identifier: MIT
#pragma once

#include <Eigen/Geometry>

#include <map>
#include <string>
#include <vector>

namespace soilbin_twin::core {

/// A truth run: what the soil does during one pass, as functions of the cart position.
/// The virtual bin plays it through the sensor models; the DEM twin writes its results
/// in the same format, so a twin run can itself be played as a measurement.
///
/// File format `soilbin_truth_run`, version 1 (YAML):
/// ```yaml
/// format: soilbin_truth_run
/// version: 1
/// description: free text
/// source: analytic            # who made it: analytic, dem_twin, measurement, ...
/// tool_depth_m: 0.25          # depth of the HP cone / sweep below the surface [m]
/// metadata: {bulk_density_kg_per_m3: 1402.0}   # optional numbers, passed through
/// pass:                       # horizontal pass, rows sorted by strictly increasing x_m
///   columns: [x_m, hp_cone_force_n, sweep_force_n,
///             sensor_x_m, sensor_y_m, sensor_z_m, sensor_qw, sensor_qx, sensor_qy, sensor_qz]
///   rows: [[0.0, 0.0, 0.0, 1.5, 0.0, -0.2, 1, 0, 0, 0], ...]
/// vertical_penetrometer:      # optional: force vs depth at each push point
///   points:
///     - {x_m: 0.5, y_m: 0.0, columns: [depth_m, force_n], rows: [[0.0, 0.0], ...]}
/// ```
/// Frames and signs: `bin` frame (REP-103: x along the bin from the start of the
/// measuring section, y left, z up, z = 0 at the soil surface); x_m is the cart (tool)
/// position; forces are the magnitudes resisting the tool motion [N] (cone force along
/// −x on the cone, sweep draught force, VP force along +z on the cone); the sensor pose
/// is its centre and orientation (Hamilton quaternion, sensor → bin) in the bin frame.
/// Only x_m is required in `pass`; a missing force column means no load on that gauge,
/// missing sensor columns mean the sensor does not move (pose from sensor_* at rest
/// is then required from config). Values between rows are interpolated linearly
/// (orientation by slerp), the sensor position by a cubic Hermite curve (Catmull-Rom tangents),
/// and held constant outside the first/last row: the virtual bin differentiates the sensor
/// position twice for its accelerometer, and a polyline would put a velocity step, i.e. an
/// impulse of acceleration that saturates the IMU, at every row.
class TruthRun {
 public:
  static constexpr int kVersion = 1;
  static const std::vector<std::string>& passColumnNames();

  struct VpPoint {
    double x_m = 0.0, y_m = 0.0;
    std::vector<double> depth_m, force_n;  ///< strictly increasing depth [m], force [N]
  };

  /// Load and validate; throws core::ConfigError naming file, key and value.
  static TruthRun load(const std::string& path);
  static TruthRun fromYaml(const std::string& text, const std::string& source_name);
  void save(const std::string& path) const;
  std::string toYaml() const;

  bool hasColumn(const std::string& name) const { return columns_.count(name) > 0; }
  /// Linear interpolation of `column` at cart position x_m (held outside the range).
  double at(const std::string& column, double x_m) const;
  bool hasSensor() const { return hasColumn("sensor_x_m"); }
  /// Sensor centre at cart position x_m: C1 cubic Hermite through the rows, tangents by
  /// central differences (one-sided at the first and last row) [m].
  Eigen::Vector3d sensorPosition(double x_m) const;
  Eigen::Quaterniond sensorOrientation(double x_m) const;
  /// VP force [N] at `depth_m` of point `index` (0 above the first row's depth).
  double vpForce(std::size_t index, double depth_m) const;

  // Building (used by tests and by the DEM twin when it writes a run record).
  void setPassColumn(const std::string& name, std::vector<double> values);
  void addVpPoint(VpPoint p) { vp_points_.push_back(std::move(p)); }
  /// The seven sensor_* columns from poses (one per row of x_m).
  void setSensorPoses(const std::vector<Eigen::Vector3d>& positions_m, const std::vector<Eigen::Quaterniond>& orientations);

  std::string description, source = "analytic";
  double tool_depth_m = 0.25;
  std::map<std::string, double> metadata;

  const std::vector<double>& x() const { return x_m_; }
  const std::vector<VpPoint>& vpPoints() const { return vp_points_; }
  const std::vector<double>& column(const std::string& name) const;

 private:
  void validate(const std::string& source_name) const;
  std::vector<double> x_m_;
  std::map<std::string, std::vector<double>> columns_;
  std::vector<VpPoint> vp_points_;
};

}  // namespace soilbin_twin::core
