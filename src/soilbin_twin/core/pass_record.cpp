// SPDX-License-Identifier: MIT
#include "soilbin_twin/core/pass_record.h"

#include <stdexcept>

namespace soilbin_twin::core {

std::pair<PassRecord::Event, PassRecord::Event> PassRecord::passBounds() const {
  const Event* start = nullptr;
  for (const auto& e : events) {
    if (e.type == 0 && !start) start = &e;
    if (e.type == 1 && start && e.pass_id == start->pass_id) return {*start, e};
  }
  throw std::runtime_error(source + ": no complete pass (needs a RunEvent START and its END on /run/events)");
}

}  // namespace soilbin_twin::core
