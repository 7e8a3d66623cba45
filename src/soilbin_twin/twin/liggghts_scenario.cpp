// SPDX-License-Identifier: MIT
#include "soilbin_twin/twin/liggghts_scenario.h"

#include <cctype>
#include <filesystem>

#include "soilbin_twin/twin/twin_replay.h"

namespace soilbin_twin::twin {

LiggghtsJob liggghtsJobForPass(const TwinConfig& config, const core::PassRecord& measured) {
  if (config.tool == "vp")
    throw LiggghtsRefusal(config.source, "twin.tool", "vp", "the vertical penetrometer's pushes are not mapped yet (hp and sweep are)");
  LiggghtsJob job;
  job.scene = dem::loadSceneConfig(config.scene_file);
  job.source = config.source;
  job.place_sensor = config.tool == "hp" && config.place_sensor;
  const PassCrossing crossing = passCrossing(config, job.scene, measured);
  const double depth_m = config.tool_depth_override_m >= 0 ? config.tool_depth_override_m : measured.passBounds().first.depth_m;
  job.tool_start_m = Eigen::Vector3d(config.tool_start_box_x_m, job.scene.bed.box_m.y() / 2, -depth_m);
  // the tools' meshes: measured first; the STL stem (letters, digits, '_') and the index name each
  const auto files = config.toolMeshFiles();
  for (size_t i = 0; i < files.size(); ++i) {
    std::string name;
    for (char c : std::filesystem::path(files[i]).stem().string()) name += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
    job.tools.push_back({name + "_" + std::to_string(i), dem::TriangleMesh::readStl(files[i]), i < config.measured_meshes.size(), ""});
  }
  // the cart positions from entry on (as TwinReplay::prepare()), shifted to the box
  std::vector<double> t;
  std::vector<Eigen::Vector3d> p;
  for (const auto& c : measured.cart) {
    if (c.time_s < crossing.t_enter_s || c.time_s > crossing.t_leave_s + 0.05) continue;
    if (!t.empty() && c.time_s <= t.back()) continue;
    t.push_back(c.time_s);
    p.push_back(Eigen::Vector3d(c.position_m - crossing.x_enter_m, 0.0, 0.0));
  }
  job.motion = LiggghtsMotion::fromPositions(t, p);
  job.tool_time_s = crossing.t_leave_s - crossing.t_enter_s;
  job.force_period_s = config.output_period_s;
  job.dump_period_s = 10 * config.output_period_s;
  return job;
}

core::TruthRun liggghtsRunRecord(const TwinConfig& config, const core::PassRecord& measured, const LiggghtsDeck& deck,
                                 const std::vector<LiggghtsForceRow>& rows) {
  const PassCrossing crossing = passCrossing(config, dem::loadSceneConfig(config.scene_file), measured);
  core::TruthRun run;
  run.source = "liggghts_twin";
  run.description = "LIGGGHTS twin of " + measured.source + " with " + config.source;
  run.tool_depth_m = config.tool_depth_override_m >= 0 ? config.tool_depth_override_m : measured.passBounds().first.depth_m;
  run.metadata["box_start_bin_x_m"] = config.box_start_bin_x_m;
  run.metadata["spheres"] = deck.particle_count;
  run.metadata["time_step_s"] = deck.time_step_s;
  std::vector<double> x{0.0}, f{0.0};
  for (const auto& r : rows) {
    const double cart_x = crossing.x_enter_m + (r.x_ref_m - config.tool_start_box_x_m);
    if (cart_x <= x.back() + 1e-9) continue;  // x must increase, as in TwinReplay's rows
    x.push_back(cart_x);
    f.push_back(0.0 - r.force_n.x());  // against +x; 0.0 - keeps a zero force +0
  }
  run.setPassColumn("x_m", x);
  run.setPassColumn(config.tool == "hp" ? "hp_cone_force_n" : "sweep_force_n", f);
  return run;
}

}  // namespace soilbin_twin::twin
