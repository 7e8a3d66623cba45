// SPDX-License-Identifier: MIT
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

#include "soilbin_twin/core/pass_record.h"
#include "soilbin_twin/core/truth_run.h"

namespace soilbin_twin::compare {

/// The signals of one pass set that the comparison works on, in plain SI types; the same
/// struct holds a measurement (from a PassRecord) or a twin run (from a TruthRun). Frames as
/// core::TruthRun: bin frame, x along the bin, z up, z = 0 at the soil surface.
struct PassSignals {
  /// One vertical-penetrometer push: cone resistance against depth.
  struct VpCurve {
    double x_m = 0.0, y_m = 0.0;            ///< push point in the bin frame [m]
    std::vector<double> depth_m, cpr_pa;    ///< depth below the surface [m], CPR [Pa]
  };

  std::vector<double> hp_x_m;       ///< HP cone (tool) position along the bin [m]
  std::vector<double> hp_cpr_pa;    ///< horizontal CPR = cone force / cone area [Pa]
  std::vector<double> sweep_x_m;    ///< sweep position along the bin [m]
  std::vector<double> sweep_force_n;///< sweep draught force [N]
  std::vector<VpCurve> vp;          ///< vertical penetrometer pushes
  std::vector<double> sensor_cart_x_m;              ///< HP position at each sensor sample [m]
  std::vector<Eigen::Vector3d> sensor_position_m;   ///< displacement-sensor centre [m]
  /// Why a measured sensor trajectory is not in these signals (one sentence each: the
  /// fusion's doubts, or that the pass has none); empty when it is, or for a twin run. The
  /// comparison then leaves the trajectory out, and the terminal, the report and
  /// /twin/metrics say so.
  std::vector<std::string> trajectory_left_out;

  bool hasHp() const { return hp_x_m.size() >= 2; }
  bool hasSweep() const { return sweep_x_m.size() >= 2; }
  bool hasVp() const { return !vp.empty(); }
  bool hasTrajectory() const { return sensor_position_m.size() >= 2; }

  /// Throws std::invalid_argument naming the field when lengths disagree or values are not
  /// finite.
  void check(const std::string& what) const;

  /// A twin run or analytic truth (TruthRun format): HP CPR = hp_cone_force_n / cone area,
  /// sweep = sweep_force_n, trajectory = sensor_x/y/z_m against x_m, VP = force / VP area.
  static PassSignals fromTruthRun(const core::TruthRun& run, double hp_cone_area_m2,
                                  double vp_cone_area_m2);

  /// A recorded measurement: HP and sweep samples (invalid ones dropped) against their
  /// cart position, VP samples grouped by the cart's vp_point at their time. The sensor
  /// trajectory comes from the fusion and is added with setTrajectory().
  /// CPR is taken from the readings' resistance_pa (force / area when that is 0).
  static PassSignals fromPassRecord(const core::PassRecord& record, double hp_cone_area_m2,
                                    double vp_cone_area_m2);

  /// YAML for the report (format `soilbin_pass_signals`, version 1; all SI, bin frame):
  /// ```yaml
  /// format: soilbin_pass_signals
  /// version: 1
  /// label: measured            # or the model version id
  /// description: "..."
  /// hp: {x_m: [...], cpr_pa: [...]}
  /// sweep: {x_m: [...], force_n: [...]}
  /// vp: [{x_m: 0.5, y_m: 0.0, depth_m: [...], cpr_pa: [...]}, ...]
  /// trajectory: {cart_x_m: [...], position_m: [[x, y, z], ...], left_out: ["reason", ...]}
  /// ```
  /// `digits`: significant digits of the numbers (17 round-trips a double exactly).
  std::string toYaml(const std::string& label, const std::string& description, int digits = 9) const;
  /// Writes toYaml() to `path`; throws std::runtime_error naming it when it cannot.
  void save(const std::string& path, const std::string& label, const std::string& description) const;
  /// Reads what toYaml() wrote (every key required); throws std::runtime_error naming
  /// `source` and the key when the text is not such a file.
  static PassSignals fromYaml(const std::string& text, const std::string& source);
  static PassSignals load(const std::string& path);

  /// Set the sensor trajectory from fused positions at ROS times `time_s`, mapping each time
  /// to the HP position by linear interpolation of the record's cart samples.
  void setTrajectory(const core::PassRecord& record, const std::vector<double>& time_s,
                     const std::vector<Eigen::Vector3d>& position_m);
};

}  // namespace soilbin_twin::compare
