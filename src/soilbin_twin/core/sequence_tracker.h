// SPDX-License-Identifier: MIT
#pragma once

#include <bitset>
#include <cstdint>

namespace soilbin_twin::core {

/// Classification of one received sequence number.
enum class SequenceStatus : uint8_t {
  kFirst,       ///< first sample seen
  kInOrder,     ///< exactly the next number
  kAfterGap,    ///< newer than expected: samples in between are missing
  kDuplicate,   ///< seen before: drop it
  kOutOfOrder,  ///< older than the newest but not seen before: late arrival, drop it
};

/// Counts gaps, lost samples, duplicates and out-of-order samples of a stream with a
/// 32-bit wrapping sequence number. Only kFirst, kInOrder and kAfterGap samples should
/// be passed on: the stream they form is strictly increasing.
class SequenceTracker {
 public:
  SequenceStatus update(uint32_t sequence);

  uint64_t received() const { return received_; }
  uint64_t gaps() const { return gaps_; }
  uint64_t lost() const { return lost_; }  ///< missing numbers (late arrivals subtracted)
  uint64_t duplicates() const { return duplicates_; }
  uint64_t outOfOrder() const { return out_of_order_; }
  void reset() { *this = SequenceTracker(); }
  /// The sender restarted (a new boot id): its numbers start again, so the next sample is
  /// a first one. The counts so far are kept; `restarts()` counts the calls.
  void restart() {
    started_ = false;
    ++restarts_;
  }
  uint64_t restarts() const { return restarts_; }

 private:
  static constexpr uint32_t kHistory = 4096;  // how far back duplicates are recognised
  bool started_ = false;
  uint32_t newest_ = 0;
  std::bitset<kHistory> seen_;  // seen_[s % kHistory] for s in (newest_ - kHistory, newest_]
  uint64_t received_ = 0, gaps_ = 0, lost_ = 0, duplicates_ = 0, out_of_order_ = 0, restarts_ = 0;
};

}  // namespace soilbin_twin::core
