// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// What a LIGGGHTS job folder of a twin scenario was written from (issue #16): its
/// `job_inputs.yaml` keeps a content digest of every input, so that a folder run elsewhere (on
/// a cluster, README.md "On a cluster") is brought back only for the scenario and the pass it
/// was written for.

#include <string>
#include <vector>

#include "soilbin_twin/core/pass_record.h"
#include "soilbin_twin/twin/twin_config.h"

namespace soilbin_twin::twin {

/// The inputs of a job folder: every file the scenario reads (TwinConfig::inputFiles()) and
/// the measured pass, each with a content digest.
struct LiggghtsJobInputs {
  struct Part {
    std::string what;    ///< "scenario", "scene", "materials", "mesh 1", "mesh 2", ..., "measured pass"
    std::string file;    ///< where it was read (the pass: its bag)
    std::string digest;  ///< core::fileDigest of the file; the pass: of its cart samples and events
  };
  std::vector<Part> parts;  ///< in a fixed order

  static constexpr const char* kFile = "job_inputs.yaml";

  /// Reads the scenario's files (throws std::runtime_error naming one that cannot be read).
  static LiggghtsJobInputs of(const TwinConfig& config, const core::PassRecord& measured);
  /// One line per part that differs from `written` (the folder's): `what: written for FILE
  /// (digest D), given FILE (digest D)`, or that it is new or no longer used. A part is the same
  /// when its digest is, wherever its file lies now (a copied or moved checkout).
  std::vector<std::string> differencesFrom(const LiggghtsJobInputs& written) const;

  /// Format soilbin_liggghts_job_inputs, version 1.
  void save(const std::string& path) const;
  /// Throws std::runtime_error naming the file when it is missing or not such a file.
  static LiggghtsJobInputs load(const std::string& path);
};

}  // namespace soilbin_twin::twin
