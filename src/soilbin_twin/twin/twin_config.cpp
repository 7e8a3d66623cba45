// SPDX-License-Identifier: MIT
#include "soilbin_twin/twin/twin_config.h"

#include <yaml-cpp/yaml.h>

#include <filesystem>

#include "soilbin_twin/core/yaml_config.h"

namespace soilbin_twin::twin {
namespace fs = std::filesystem;

std::vector<std::pair<std::string, std::string>> TwinConfig::inputFiles() const {
  std::vector<std::pair<std::string, std::string>> files{{"scenario", source}, {"scene", scene_file}};
  // the materials file the scene reads (dem.materials_file, relative to the scene)
  const YAML::Node materials = YAML::LoadFile(scene_file)["dem"]["materials_file"];
  if (materials) {
    const fs::path p(materials.as<std::string>());
    files.emplace_back("materials", (p.is_absolute() ? p : fs::path(scene_file).parent_path() / p).lexically_normal().string());
  }
  for (const auto& m : toolMeshFiles()) files.emplace_back("mesh", m);
  return files;
}

TwinConfig TwinConfig::loadFile(const std::string& path) {
  using core::Range;
  auto root = core::ConfigNode::loadFile(path);
  auto n = root.child("twin");
  TwinConfig c;
  c.source = path;
  const fs::path base = fs::path(path).parent_path();
  auto resolve = [&](const std::string& key, const std::string& p) {
    const fs::path full = fs::path(p).is_absolute() ? fs::path(p) : base / p;
    if (!fs::is_regular_file(full)) throw n.error(key, "= '" + p + "' is not a readable file (looked for " + full.string() + ")");
    return full.lexically_normal().string();
  };
  c.scene_file = resolve("scene_file", n.text("scene_file"));
  c.bed_cache_dir = n.text("bed_cache_dir", c.bed_cache_dir);
  c.tool = n.choice("tool", {"hp", "sweep", "vp"});
  auto meshes = [&](const std::string& key, bool required) {
    std::vector<std::string> out;
    if (!required && !n.has(key)) return out;  // absent: nothing for finish() to report
    if (!n.raw(key).IsSequence()) throw n.error(key, required ? "must be a non-empty list of STL files" : "must be a list of STL files");
    const auto files = n.texts(key);  // a map or a list among the entries is named with its line
    if (required && files.empty()) throw n.error(key, "must be a non-empty list of STL files");
    for (const auto& f : files) out.push_back(resolve(key, f));
    return out;
  };
  c.measured_meshes = meshes("measured_meshes", true);
  c.other_meshes = meshes("other_meshes", false);
  c.box_start_bin_x_m = n.number("box_start_bin_x_m", Range::closed(-10.0, 10.0));
  c.tool_start_box_x_m = n.number("tool_start_box_x_m", c.tool_start_box_x_m, Range::closed(0.0, 10.0));
  c.tool_end_margin_m = n.number("tool_end_margin_m", c.tool_end_margin_m, Range::closed(0.0, 10.0));
  c.tool_depth_override_m = n.number("tool_depth_override_m", c.tool_depth_override_m, Range::closed(-1.0, 2.0));
  c.output_period_s = n.number("output_period_s", c.output_period_s, Range::closed(1e-4, 1.0));
  c.place_sensor = n.boolean("place_sensor", c.place_sensor);
  c.vp_push_speed_mps = n.number("vp_push_speed_mps", c.vp_push_speed_mps, Range::closed(1e-3, 1.0));
  c.vp_max_depth_m = n.number("vp_max_depth_m", c.vp_max_depth_m, Range::closed(-1.0, 2.0));
  c.vp_wall_margin_m = n.number("vp_wall_margin_m", c.vp_wall_margin_m, Range::closed(0.0, 1.0));
  c.vp_cone_area_m2 = n.number("vp_cone_area_m2", c.vp_cone_area_m2, Range::closed(1e-6, 0.1));
  c.vp_record_cone_area_m2 = n.number("vp_record_cone_area_m2", c.vp_record_cone_area_m2, Range::closed(1e-6, 0.1));
  c.replay_time_step_s = n.number("replay_time_step_s", c.replay_time_step_s, Range::closed(0.0, 1e-3));
  if (n.has("active_region")) {
    auto a = n.child("active_region");
    auto& r = c.active_region;
    r.enabled = true;
    r.ahead_m = a.number("ahead_m", Range{0.0, 10.0, true, false});
    r.behind_m = a.number("behind_m", Range::closed(0.0, 10.0));
    r.half_width_m = a.number("half_width_m", Range{0.0, 10.0, true, false});
    r.below_m = a.number("below_m", Range::closed(0.0, 10.0));
    r.wake_margin_m = a.number("wake_margin_m", r.wake_margin_m, Range::closed(0.0, 1.0));
    r.refreeze_below_speed_mps = a.number("refreeze_below_speed_mps", r.refreeze_below_speed_mps, Range::closed(0.0, 10.0));
    r.wake_neighbor_speed_mps = a.number("wake_neighbor_speed_mps", r.wake_neighbor_speed_mps, Range::closed(0.0, 10.0));
  }
  root.finish();
  return c;
}

}  // namespace soilbin_twin::twin
