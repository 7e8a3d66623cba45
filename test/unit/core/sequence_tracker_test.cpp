// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include "soilbin_twin/core/sequence_tracker.h"

namespace soilbin_twin::core {
namespace {

TEST(SequenceTracker, CountsGapsDuplicatesAndLateSamples) {
  SequenceTracker t;
  EXPECT_EQ(t.update(10), SequenceStatus::kFirst);
  EXPECT_EQ(t.update(11), SequenceStatus::kInOrder);
  EXPECT_EQ(t.update(15), SequenceStatus::kAfterGap);  // 12, 13, 14 missing
  EXPECT_EQ(t.lost(), 3u);
  EXPECT_EQ(t.update(15), SequenceStatus::kDuplicate);
  EXPECT_EQ(t.update(11), SequenceStatus::kDuplicate);
  EXPECT_EQ(t.update(13), SequenceStatus::kOutOfOrder);  // late, not lost after all
  EXPECT_EQ(t.lost(), 2u);
  EXPECT_EQ(t.update(13), SequenceStatus::kDuplicate);
  EXPECT_EQ(t.update(16), SequenceStatus::kInOrder);
  EXPECT_EQ(t.gaps(), 1u);
  EXPECT_EQ(t.duplicates(), 3u);
  EXPECT_EQ(t.outOfOrder(), 1u);
  EXPECT_EQ(t.received(), 8u);
}

TEST(SequenceTracker, WrapsAroundThe32BitCounter) {
  SequenceTracker t;
  t.update(0xFFFFFFFEu);
  EXPECT_EQ(t.update(0xFFFFFFFFu), SequenceStatus::kInOrder);
  EXPECT_EQ(t.update(0u), SequenceStatus::kInOrder);
  EXPECT_EQ(t.update(2u), SequenceStatus::kAfterGap);
  EXPECT_EQ(t.update(0xFFFFFFFFu), SequenceStatus::kDuplicate);
  EXPECT_EQ(t.lost(), 1u);
}

TEST(SequenceTracker, LongGapForgetsHistory) {
  SequenceTracker t;
  t.update(1);
  EXPECT_EQ(t.update(100000), SequenceStatus::kAfterGap);
  EXPECT_EQ(t.lost(), 99998u);
  EXPECT_EQ(t.update(1), SequenceStatus::kOutOfOrder);  // too old to know: counted as late
}

TEST(SequenceTracker, ARestartedSenderIsFollowedFromItsFirstNumberAndTheCountsAreKept) {
  SequenceTracker t;
  for (uint32_t k = 1000; k < 1010; ++k) t.update(k);
  t.update(1012);  // one gap before the restart
  // Without restart() every number of the new sender would be "late" and dropped.
  EXPECT_EQ(t.update(0), SequenceStatus::kOutOfOrder);
  t.restart();
  EXPECT_EQ(t.update(1), SequenceStatus::kFirst);
  EXPECT_EQ(t.update(2), SequenceStatus::kInOrder);
  EXPECT_EQ(t.restarts(), 1u);
  EXPECT_EQ(t.gaps(), 1u);
  EXPECT_EQ(t.received(), 14u);
}

}  // namespace
}  // namespace soilbin_twin::core
