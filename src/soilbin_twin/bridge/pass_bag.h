// SPDX-License-Identifier: MIT
#pragma once

#include <string>

#include "soilbin_twin/core/pass_record.h"

namespace soilbin_twin::bridge {

/// Topics of a recorded pass (as written by record.launch).
struct PassTopics {
  std::string events = "/run/events", cart = "/cart/state", hp_cone = "/hp/cone/resistance",
              sweep = "/sweep/force", vp = "/vp/resistance", imu = "/sensor/imu/data_raw",
              imu_raw = "/sensor/imu/raw", config = "/run/config";
};

/// Read a pass bag into plain types. Throws std::runtime_error naming the file when it
/// cannot be opened (an unindexed `.bag.active` from a killed recorder: run
/// `rosbag reindex` first) or lacks /run/events.
core::PassRecord readPassBag(const std::string& path, const PassTopics& topics = {});

}  // namespace soilbin_twin::bridge
