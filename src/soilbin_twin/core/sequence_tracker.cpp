// SPDX-License-Identifier: MIT
#include "soilbin_twin/core/sequence_tracker.h"

namespace soilbin_twin::core {

SequenceStatus SequenceTracker::update(uint32_t sequence) {
  ++received_;
  if (!started_) {
    started_ = true;
    newest_ = sequence;
    seen_.reset();
    seen_.set(sequence % kHistory);
    return SequenceStatus::kFirst;
  }
  // Signed distance with wrap-around: > 0 means newer than the newest so far.
  const int32_t ahead = static_cast<int32_t>(sequence - newest_);
  if (ahead > 0) {
    const uint32_t steps = static_cast<uint32_t>(ahead);
    if (steps >= kHistory) {
      seen_.reset();
    } else {
      for (uint32_t k = 1; k <= steps; ++k) seen_.reset((newest_ + k) % kHistory);
    }
    seen_.set(sequence % kHistory);
    newest_ = sequence;
    if (steps == 1) return SequenceStatus::kInOrder;
    ++gaps_;
    lost_ += steps - 1;
    return SequenceStatus::kAfterGap;
  }
  const uint32_t behind = static_cast<uint32_t>(-static_cast<int64_t>(ahead));
  if (behind < kHistory && seen_.test(sequence % kHistory)) {
    ++duplicates_;
    return SequenceStatus::kDuplicate;
  }
  ++out_of_order_;
  if (behind < kHistory) {
    seen_.set(sequence % kHistory);
    if (lost_ > 0) --lost_;
  }
  return SequenceStatus::kOutOfOrder;
}

}  // namespace soilbin_twin::core
