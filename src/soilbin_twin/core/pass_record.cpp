// SPDX-License-Identifier: MIT
#include "soilbin_twin/core/pass_record.h"

#include <algorithm>
#include <stdexcept>

namespace soilbin_twin::core {

void PassRecord::markDroppedImu(std::vector<double> raw_stamps_s) {
  imu_dropped_s.clear();
  if (imu.empty()) return;  // no calibrated stream recorded: nothing to tell apart
  std::vector<double> good;
  good.reserve(imu.size());
  for (const auto& s : imu) good.push_back(s.time_s);
  std::sort(good.begin(), good.end());
  std::sort(raw_stamps_s.begin(), raw_stamps_s.end());
  for (double t : raw_stamps_s)
    if (!std::binary_search(good.begin(), good.end(), t)) imu_dropped_s.push_back(t);
}

std::pair<PassRecord::Event, PassRecord::Event> PassRecord::passBounds() const {
  const Event* start = nullptr;
  for (const auto& e : events) {
    if (e.type == 0 && !start) start = &e;
    if (e.type == 1 && start && e.pass_id == start->pass_id) return {*start, e};
  }
  throw std::runtime_error(source + ": no complete pass (needs a RunEvent START and its END on /run/events)");
}

}  // namespace soilbin_twin::core
