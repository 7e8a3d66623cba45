// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// A twin scenario and a measured horizontal pass as a LIGGGHTS job (liggghts_deck.h): the
/// scenario's scene, its tool meshes at the twin's start (tool_start_box_x_m, the box's y
/// centre, the pass's depth or tool_depth_override_m below the settled surface), moved by the
/// measured cart positions over the part of the pass the box replays (passCrossing()).

#include "soilbin_twin/core/pass_record.h"
#include "soilbin_twin/twin/liggghts_deck.h"
#include "soilbin_twin/twin/twin_config.h"

namespace soilbin_twin::twin {

/// Throws LiggghtsRefusal for what the deck cannot replay (tool: vp, the buried sensor) and
/// std::runtime_error when the pass does not cross the box.
LiggghtsJob liggghtsJobForPass(const TwinConfig& config, const core::PassRecord& measured);

}  // namespace soilbin_twin::twin
