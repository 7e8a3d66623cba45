// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// A pass set of the twin: the scenarios that replay one measured horizontal pass (HP with
/// the buried sensor, sweep) and one vertical-penetrometer pass, merged into one run record
/// (truth-run format) — what the comparison and the diagnosis work on.

#include <functional>
#include <optional>
#include <string>

#include "soilbin_twin/compare/diagnosis.h"
#include "soilbin_twin/compare/diagnosis_loop.h"
#include "soilbin_twin/compare/model_ledger.h"
#include "soilbin_twin/compare/pass_signals.h"
#include "soilbin_twin/core/pass_record.h"
#include "soilbin_twin/core/truth_run.h"
#include "soilbin_twin/twin/twin_config.h"
#include "soilbin_twin/twin/twin_replay.h"

namespace soilbin_twin::twin {

/// config/twin/set_*.yaml, section `pass_set:` — each scenario optional, at least one:
/// ```yaml
/// pass_set:
///   hp: set_small_hp.yaml        # replays the horizontal pass (tool hp)
///   sweep: set_small_sweep.yaml  # replays the horizontal pass (tool sweep)
///   vp: set_small_vp.yaml        # replays the vertical pass (tool vp)
/// ```
struct PassSetConfig {
  std::string source;
  std::optional<TwinConfig> hp, sweep, vp;
  /// Throws core::ConfigError naming file, key and value (a scenario of the wrong tool too).
  static PassSetConfig loadFile(const std::string& path);
};

/// One run record from the scenarios' records: the HP's rows (x, cone force, sensor pose),
/// the sweep's force interpolated on them (or the sweep's rows when there is no HP), the VP
/// points. Metadata keys get the scenario as prefix (hp.bulk_density_kg_per_m3, ...).
core::TruthRun mergeRuns(const core::TruthRun* hp, const core::TruthRun* sweep, const core::TruthRun* vp);

/// Replays every scenario of `set` (horizontal ones on `horizontal`, the VP on `vertical`;
/// a pass may be null when the set has no scenario for it) with `model`.
core::TruthRun replayPassSet(const PassSetConfig& set, const core::PassRecord* horizontal,
                             const core::PassRecord* vertical, const TwinModel& model,
                             const std::function<void(const std::string& scenario, const TwinProgress&)>& progress = {});

/// The engine's effect registry as the diagnosis config's check
/// (compare::DiagnosisSetup::loadFile): an unknown effect, an unknown parameter or a value
/// outside its range is refused when the config loads, not at its first DEM run.
compare::DiagnosisSetup::EffectCheck effectRegistryCheck();

/// The DEM twin as the diagnosis sees it (compare::TwinRunner): effects and a bed seed in,
/// the signals of the replayed pass set out, with the comparison's cone areas.
compare::TwinRunner demTwinRunner(const PassSetConfig& set, const core::PassRecord* horizontal,
                                  const core::PassRecord* vertical, double hp_cone_area_m2, double vp_cone_area_m2,
                                  const std::function<void(const std::string&)>& progress = {});

}  // namespace soilbin_twin::twin
