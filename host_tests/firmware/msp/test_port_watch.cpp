// The port watch on its own: a draining queue is no stall, kTxStallUs without
// a byte leaving is one (reported once), and the port moves again only when
// everything queued has left.
#include <gtest/gtest.h>

#include "firmware/msp/port_watch.hpp"

namespace radavoid::fw::msp {
namespace {

constexpr std::size_t kEmpty = 512;  // tx_free() of the empty queue

TEST(MspPortWatch, ADrainingQueueIsNoStall) {
  PortWatch w;
  w.reset(kEmpty, 0);
  w.wrote(kEmpty - 100);  // a frame queued
  std::size_t free = kEmpty - 100;
  for (std::uint64_t t = 1000; free < kEmpty; t += 1000) {
    free += 10;  // ten bytes a millisecond leave
    if (free > kEmpty) free = kEmpty;
    EXPECT_EQ(w.check(free, t), PortEvent::kNone);
  }
  EXPECT_FALSE(w.stalled());
}

TEST(MspPortWatch, NoByteLeavingForTheStallTimeIsAStallReportedOnce) {
  PortWatch w;
  w.reset(kEmpty, 0);
  w.wrote(kEmpty - 50);
  EXPECT_EQ(w.check(kEmpty - 50, kTxStallUs), PortEvent::kNone);
  EXPECT_EQ(w.check(kEmpty - 50, kTxStallUs + 1), PortEvent::kStalled);
  EXPECT_TRUE(w.stalled());
  EXPECT_EQ(w.check(kEmpty - 50, 3 * kTxStallUs), PortEvent::kNone);
  // Moving again, but not yet empty: still stalled.
  EXPECT_EQ(w.check(kEmpty - 10, 3 * kTxStallUs + 1), PortEvent::kNone);
  EXPECT_TRUE(w.stalled());
  EXPECT_EQ(w.check(kEmpty, 3 * kTxStallUs + 2), PortEvent::kMoving);
  EXPECT_FALSE(w.stalled());
}

TEST(MspPortWatch, OurOwnWriteIsNotProgressNorAStall) {
  PortWatch w;
  w.reset(kEmpty, 0);
  w.wrote(kEmpty - 50);
  EXPECT_EQ(w.check(kEmpty - 40, 5000), PortEvent::kNone);  // ten bytes left: progress at 5 ms
  // Another frame: tx_free() falls, and no byte left.
  w.wrote(kEmpty - 90);
  EXPECT_EQ(w.check(kEmpty - 90, 5000 + kTxStallUs), PortEvent::kNone);
  EXPECT_EQ(w.check(kEmpty - 90, 5000 + kTxStallUs + 1), PortEvent::kStalled);
}

TEST(MspPortWatch, TheLargestFreeSpaceSeenIsTheEmptyQueue) {
  PortWatch w;
  // Bytes were queued at reset.
  w.reset(kEmpty - 20, 0);
  EXPECT_EQ(w.check(kEmpty - 20, kTxStallUs + 1), PortEvent::kNone);  // looks empty: nothing known to wait
  EXPECT_EQ(w.check(kEmpty, kTxStallUs + 2), PortEvent::kNone);       // the real empty queue
  EXPECT_EQ(w.check(kEmpty - 20, 2 * kTxStallUs + 3), PortEvent::kStalled);
}

}  // namespace
}  // namespace radavoid::fw::msp
