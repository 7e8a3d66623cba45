// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// A twin scenario and a measured horizontal pass as a LIGGGHTS job (liggghts_deck.h): the
/// scenario's scene, its tool meshes at the twin's start (tool_start_box_x_m, the box's y
/// centre, the pass's depth or tool_depth_override_m below the settled surface), moved by the
/// measured cart positions over the part of the pass the box replays (passCrossing()).

#include <vector>

#include "soilbin_twin/core/pass_record.h"
#include "soilbin_twin/core/truth_run.h"
#include "soilbin_twin/twin/liggghts_deck.h"
#include "soilbin_twin/twin/liggghts_run.h"
#include "soilbin_twin/twin/twin_config.h"

namespace soilbin_twin::twin {

/// Throws LiggghtsRefusal for what the deck cannot replay (tool: vp, the buried sensor) and
/// std::runtime_error when the pass does not cross the box.
LiggghtsJob liggghtsJobForPass(const TwinConfig& config, const core::PassRecord& measured);

/// The force rows of that job's run as a run record in the truth-run format, as
/// TwinReplay::record() writes one (without the sensor): x_m the cart's bin x (the entry x plus
/// the reference point's travel), the measured meshes' force against +x (-Fx) as
/// hp_cone_force_n or sweep_force_n, a row at rest at x = 0, source "liggghts_twin".
core::TruthRun liggghtsRunRecord(const TwinConfig& config, const core::PassRecord& measured, const LiggghtsDeck& deck,
                                 const std::vector<LiggghtsForceRow>& rows);

}  // namespace soilbin_twin::twin
