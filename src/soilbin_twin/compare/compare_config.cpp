// SPDX-License-Identifier: MIT
#include "soilbin_twin/compare/compare_config.h"

#include <cmath>
#include <sstream>

namespace soilbin_twin::compare {

using core::ConfigNode;
using core::Range;

int PassWindowConfig::binCount() const {
  if (!(bin_width_m > 0.0) || !(end_m > start_m)) return 0;
  return static_cast<int>(std::ceil((end_m - start_m) / bin_width_m - 1e-9));
}

std::vector<std::string> PassWindowConfig::validate() const {
  std::vector<std::string> p;
  if (!(start_m < ramp_end_m && ramp_end_m < end_wall_start_m && end_wall_start_m < end_m))
    p.push_back("compare.pass: need start_m < ramp_end_m < end_wall_start_m < end_m");
  if (!(bin_width_m > 0.0)) p.push_back("compare.pass.bin_width_m must be > 0");
  else if (binCount() > 200) p.push_back("compare.pass.bin_width_m gives more than 200 bins");
  if (!(grid_step_m > 0.0)) p.push_back("compare.pass.grid_step_m must be > 0");
  else if (grid_step_m > 0.1 * (end_m - start_m))
    p.push_back("compare.pass.grid_step_m must be at most a tenth of the pass length");
  return p;
}

std::vector<std::string> VerticalConfig::validate() const {
  std::vector<std::string> p;
  if (!(depth_min_m >= 0.0 && depth_min_m < depth_max_m))
    p.push_back("compare.vertical: need 0 <= depth_min_m < depth_max_m");
  if (!(grid_step_m > 0.0) || grid_step_m > 0.1 * (depth_max_m - depth_min_m))
    p.push_back("compare.vertical.grid_step_m must be > 0 and at most a tenth of the depth range");
  if (band_edges_m.size() < 2) p.push_back("compare.vertical.band_edges_m needs at least two edges");
  for (std::size_t i = 1; i < band_edges_m.size(); ++i)
    if (!(band_edges_m[i] > band_edges_m[i - 1]))
      p.push_back("compare.vertical.band_edges_m must be strictly increasing");
  if (!band_edges_m.empty() &&
      (band_edges_m.front() < depth_min_m - 1e-12 || band_edges_m.back() > depth_max_m + 1e-12))
    p.push_back("compare.vertical.band_edges_m must lie inside [depth_min_m, depth_max_m]");
  return p;
}

std::vector<std::string> TrajectoryConfig::validate() const {
  std::vector<std::string> p;
  if (!(motion_threshold_m > 0.0)) p.push_back("compare.trajectory.motion_threshold_m must be > 0");
  if (!(grid_step_m > 0.0)) p.push_back("compare.trajectory.grid_step_m must be > 0");
  return p;
}

std::vector<std::string> NoiseConfig::validate() const {
  std::vector<std::string> p;
  if (min_replicates < 2) p.push_back("compare.noise.min_replicates must be >= 2");
  if (!(min_sigma > 0.0)) p.push_back("compare.noise.min_sigma must be > 0");
  if (!(covariance_shrinkage >= 0.0 && covariance_shrinkage <= 1.0))
    p.push_back("compare.noise.covariance_shrinkage must be in [0, 1]");
  if (!(measurement_variance_ratio >= 0.0))
    p.push_back("compare.noise.measurement_variance_ratio must be >= 0");
  return p;
}

std::vector<std::string> AttributionConfig::validate() const {
  std::vector<std::string> p;
  if (!(significance_sigma > 0.0)) p.push_back("compare.attribution.significance_sigma must be > 0");
  if (!(degenerate_cosine > 0.0 && degenerate_cosine < 1.0))
    p.push_back("compare.attribution.degenerate_cosine must be in (0, 1)");
  if (!(min_fingerprint_chi2 >= 0.0)) p.push_back("compare.attribution.min_fingerprint_chi2 must be >= 0");
  return p;
}

std::vector<std::string> CompareConfig::validate() const {
  std::vector<std::string> p;
  if (!(hp_cone_area_m2 > 0.0)) p.push_back("compare.hp_cone_area_m2 must be > 0");
  if (!(vp_cone_area_m2 > 0.0)) p.push_back("compare.vp_cone_area_m2 must be > 0");
  if (table4_average != "mean_of_metrics" && table4_average != "paper_rows")
    p.push_back("compare.table4_average must be mean_of_metrics or paper_rows");
  for (auto part : {pass.validate(), vertical.validate(), trajectory.validate(), noise.validate(),
                    attribution.validate()})
    p.insert(p.end(), part.begin(), part.end());
  return p;
}

void CompareConfig::validateOrThrow(const std::string& source) const {
  const auto problems = validate();
  if (problems.empty()) return;
  std::ostringstream os;
  os << source << ": invalid compare configuration:";
  for (const auto& s : problems) os << "\n  " << s;
  throw core::ConfigError(os.str());
}

CompareConfig CompareConfig::load(const ConfigNode& n) {
  CompareConfig c;
  c.hp_cone_area_m2 = n.number("hp_cone_area_m2", c.hp_cone_area_m2, Range::closed(1e-6, 1e-1));
  c.vp_cone_area_m2 = n.number("vp_cone_area_m2", c.vp_cone_area_m2, Range::closed(1e-6, 1e-1));
  c.table4_average = n.choice("table4_average", c.table4_average, {"mean_of_metrics", "paper_rows"});
  if (n.has("pass")) {
    const auto p = n.child("pass");
    const Range pos = Range::closed(-10.0, 100.0);
    c.pass.start_m = p.number("start_m", c.pass.start_m, pos);
    c.pass.ramp_end_m = p.number("ramp_end_m", c.pass.ramp_end_m, pos);
    c.pass.end_wall_start_m = p.number("end_wall_start_m", c.pass.end_wall_start_m, pos);
    c.pass.end_m = p.number("end_m", c.pass.end_m, pos);
    c.pass.bin_width_m = p.number("bin_width_m", c.pass.bin_width_m, Range::closed(0.01, 10.0));
    c.pass.grid_step_m = p.number("grid_step_m", c.pass.grid_step_m, Range::closed(1e-4, 1.0));
  }
  if (n.has("vertical")) {
    const auto v = n.child("vertical");
    c.vertical.depth_min_m = v.number("depth_min_m", c.vertical.depth_min_m, Range::closed(0.0, 5.0));
    c.vertical.depth_max_m = v.number("depth_max_m", c.vertical.depth_max_m, Range::closed(0.0, 5.0));
    c.vertical.grid_step_m = v.number("grid_step_m", c.vertical.grid_step_m, Range::closed(1e-4, 0.5));
    if (v.has("band_edges_m")) c.vertical.band_edges_m = v.numbers("band_edges_m", -1, Range::closed(0.0, 5.0));
  }
  if (n.has("trajectory")) {
    const auto t = n.child("trajectory");
    c.trajectory.motion_threshold_m =
        t.number("motion_threshold_m", c.trajectory.motion_threshold_m, Range::closed(1e-5, 0.5));
    c.trajectory.grid_step_m = t.number("grid_step_m", c.trajectory.grid_step_m, Range::closed(1e-4, 0.5));
  }
  if (n.has("noise")) {
    const auto z = n.child("noise");
    c.noise.min_replicates =
        static_cast<int>(z.integer("min_replicates", c.noise.min_replicates, Range::closed(2, 1000)));
    c.noise.min_sigma = z.number("min_sigma", c.noise.min_sigma, Range::closed(1e-9, 10.0));
    c.noise.measurement_variance_ratio = z.number(
        "measurement_variance_ratio", c.noise.measurement_variance_ratio, Range::closed(0.0, 100.0));
    c.noise.covariance_shrinkage =
        z.number("covariance_shrinkage", c.noise.covariance_shrinkage, Range::closed(0.0, 1.0));
  }
  if (n.has("attribution")) {
    const auto a = n.child("attribution");
    c.attribution.significance_sigma =
        a.number("significance_sigma", c.attribution.significance_sigma, Range::closed(0.5, 10.0));
    c.attribution.degenerate_cosine = a.number("degenerate_cosine", c.attribution.degenerate_cosine,
                                               {0.5, 1.0, false, true});
    c.attribution.min_fingerprint_chi2 =
        a.number("min_fingerprint_chi2", c.attribution.min_fingerprint_chi2, Range::closed(0.0, 1e6));
  }
  return c;
}

CompareConfig CompareConfig::loadFile(const std::string& path) {
  auto root = ConfigNode::loadFile(path);
  CompareConfig c = load(root.child("compare"));
  root.finish();
  c.validateOrThrow(path);
  return c;
}

}  // namespace soilbin_twin::compare
