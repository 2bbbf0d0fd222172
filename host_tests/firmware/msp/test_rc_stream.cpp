// The RC stream on its own: resumption after good commands, the steady rate,
// the channel map, the failsafe (neutral period, then silence) and its reasons,
// the command timeout, and the port stall holding the neutral period.
#include <gtest/gtest.h>

#include "firmware/msp/rc_stream.hpp"

namespace radavoid::fw::msp {
namespace {

constexpr std::uint64_t kMs = 1000;

avoidance::StickCommand stick(std::uint16_t roll, std::uint16_t pitch, std::uint16_t yaw) {
  avoidance::StickCommand c;
  c.valid = true;
  c.roll_us = roll;
  c.pitch_us = pitch;
  c.yaw_us = yaw;
  return c;
}

struct Rig {
  explicit Rig(const RcStreamParams& p = {}) {
    stream.configure(p, 0);
    t.stream = StreamState::kSilent;  // the handshake is done
  }
  // `n` good commands, one per 50 ms control step from now_us; then a turn.
  void good_commands(int n) {
    for (int i = 0; i < n; ++i) {
      stream.submit(stick(1600, 1450, 1500), kFaultNone, now_us, t, counters);
      now_us += 50 * kMs;
    }
    now_us -= 50 * kMs;
    update();
  }
  bool update(bool identified = true, bool stalled = false) {
    return stream.update(now_us, identified, stalled, any_tx, last_tx_us, t);
  }
  // Takes the due frame, if any, as written.
  bool send(RcFrame& frame) {
    if (!stream.due(now_us, t)) return false;
    stream.next_frame(now_us, t, frame);
    stream.frame_sent(frame, counters);
    any_tx = true;
    last_tx_us = now_us;
    return true;
  }
  RcStream stream;
  Telemetry t;
  LinkCounters counters;
  std::uint64_t now_us = 0;
  bool any_tx = false;
  std::uint64_t last_tx_us = 0;
};

TEST(MspRcStream, StreamsAfterTheGoodCommandsInARow) {
  Rig r;
  r.good_commands(9);
  EXPECT_EQ(r.t.stream, StreamState::kSilent);
  RcFrame f;
  EXPECT_FALSE(r.send(f));
  r.good_commands(1);
  EXPECT_EQ(r.t.stream, StreamState::kStreaming);
  ASSERT_TRUE(r.send(f));  // at once
  EXPECT_FALSE(f.neutral);
  EXPECT_EQ(f.values.roll_us, 1600);
  EXPECT_EQ(f.values.pitch_us, 1450);
  EXPECT_EQ(f.values.yaw_us, 1500);
  EXPECT_EQ(r.counters.rc_frames_sent, 1U);
  // Default AETR: roll, pitch, throttle placeholder, yaw.
  ASSERT_EQ(r.stream.last_rc_sent(r.t).size(), 4U);
  EXPECT_EQ(r.stream.last_rc_sent(r.t)[0], 1600);
  EXPECT_EQ(r.stream.last_rc_sent(r.t)[1], 1450);
  EXPECT_EQ(r.stream.last_rc_sent(r.t)[2], 1000);
  EXPECT_EQ(r.stream.last_rc_sent(r.t)[3], 1500);
}

TEST(MspRcStream, AStaleCommandDoesNotStartTheStream) {
  Rig r;
  r.good_commands(10);
  ASSERT_EQ(r.t.stream, StreamState::kStreaming);
  Rig late;
  late.good_commands(9);
  late.stream.submit(stick(1600, 1450, 1500), kFaultNone, late.now_us, late.t, late.counters);
  late.now_us += 100 * kMs + 1;  // the 10th command is older than the command timeout
  late.update();
  EXPECT_EQ(late.t.stream, StreamState::kSilent);
}

TEST(MspRcStream, KeepsASteadyRateAndNeverCatchesUp) {
  Rig r;  // 50 Hz: 20 ms
  r.good_commands(10);
  RcFrame f;
  ASSERT_TRUE(r.send(f));
  const std::uint64_t first = r.now_us;
  r.now_us = first + 19 * kMs;
  EXPECT_FALSE(r.send(f));
  r.now_us = first + 20 * kMs;
  EXPECT_TRUE(r.send(f));
  // A late turn, one period late (the 40 ms slot missed): one frame, no burst, then one period on.
  r.now_us = first + 60 * kMs;
  EXPECT_TRUE(r.send(f));
  EXPECT_FALSE(r.send(f));
  r.now_us = first + 79 * kMs;
  EXPECT_FALSE(r.send(f));
  r.now_us = first + 80 * kMs;
  EXPECT_TRUE(r.send(f));
  // Later still (the 100 and 120 ms slots missed).
  r.now_us = first + 125 * kMs;
  EXPECT_TRUE(r.send(f));
  r.now_us = first + 144 * kMs;
  EXPECT_FALSE(r.send(f));
  r.now_us = first + 145 * kMs;
  EXPECT_TRUE(r.send(f));
  EXPECT_EQ(r.counters.rc_frames_sent, 6U);
}

TEST(MspRcStream, TheFirstFrameKeepsTheMinimumGapToTheFrameBefore) {
  Rig r;
  r.good_commands(9);
  r.any_tx = true;
  r.last_tx_us = r.now_us - 2 * kMs;  // a poll went 2 ms before the 10th command's turn
  r.good_commands(1);
  ASSERT_EQ(r.t.stream, StreamState::kStreaming);
  RcFrame f;
  EXPECT_FALSE(r.stream.due(r.now_us + 2 * kMs, r.t));
  EXPECT_TRUE(r.stream.due(r.now_us + 3 * kMs, r.t));  // 5 ms after it
  EXPECT_TRUE(r.stream.slot_near(r.now_us, r.t));
  EXPECT_FALSE(r.stream.slot_near(r.now_us - 3 * kMs, r.t));
}

TEST(MspRcStream, MapsTheSticksToTheChannelOrder) {
  RcStreamParams p;
  // TAER: throttle, roll, pitch, yaw; with a fixed throttle all four go out.
  p.throttle_index = 0;
  p.roll_index = 1;
  p.pitch_index = 2;
  p.yaw_index = 3;
  p.throttle_us = 1234;
  Rig r(p);
  r.good_commands(10);
  RcFrame f;
  ASSERT_TRUE(r.send(f));
  const auto ch = r.stream.last_rc_sent(r.t);
  ASSERT_EQ(ch.size(), 4U);
  EXPECT_EQ(ch[0], 1234);
  EXPECT_EQ(ch[1], 1600);
  EXPECT_EQ(ch[2], 1450);
  EXPECT_EQ(ch[3], 1500);
  EXPECT_EQ(f.channels[4], 1500);  // beyond the channels sent: neutral
}

TEST(MspRcStream, AFaultSendsNeutralForTheNeutralPeriodThenSilence) {
  Rig r;
  r.good_commands(10);
  RcFrame f;
  ASSERT_TRUE(r.send(f));
  r.now_us += 10 * kMs;
  r.stream.submit(stick(1600, 1450, 1500), kFaultStageError, r.now_us, r.t, r.counters);
  const std::uint64_t fault_us = r.now_us;
  EXPECT_EQ(r.t.stream, StreamState::kNeutral);
  EXPECT_EQ(r.t.last_failsafe, FailsafeReason::kStageError);
  EXPECT_EQ(r.counters.failsafe_entries, 1U);
  EXPECT_EQ(r.counters.faults_reported, 1U);
  r.now_us = fault_us + 10 * kMs;
  ASSERT_TRUE(r.send(f));
  EXPECT_TRUE(f.neutral);
  EXPECT_EQ(f.values.roll_us, 1500);
  EXPECT_EQ(f.values.pitch_us, 1500);
  EXPECT_EQ(r.counters.neutral_frames_sent, 1U);
  r.now_us = fault_us + 99 * kMs;
  EXPECT_FALSE(r.update());
  EXPECT_EQ(r.t.stream, StreamState::kNeutral);
  r.now_us = fault_us + 100 * kMs;
  EXPECT_TRUE(r.update());  // the neutral period is over
  EXPECT_EQ(r.t.stream, StreamState::kSilent);
  EXPECT_EQ(r.stream.sent_count(), 0U);
  EXPECT_TRUE(r.stream.last_rc_sent(r.t).empty());
  EXPECT_FALSE(r.stream.due(r.now_us + 100 * kMs, r.t));
  // A second fault while silent is no new failsafe entry.
  r.stream.submit(stick(1600, 1450, 1500), kFaultRadarTimeout, r.now_us, r.t, r.counters);
  EXPECT_EQ(r.counters.failsafe_entries, 1U);
  EXPECT_EQ(r.t.last_failsafe, FailsafeReason::kStageError);
}

TEST(MspRcStream, FailsafeReasons) {
  struct Case {
    avoidance::StickCommand command;
    std::uint8_t faults;
    FailsafeReason why;
  };
  avoidance::StickCommand none;
  none.valid = false;
  const Case cases[] = {
      {stick(1600, 1450, 1500), kFaultRadarTimeout | kFaultRadarFault | kFaultStageError,
       FailsafeReason::kRadarTimeout},
      {stick(1600, 1450, 1500), kFaultRadarFault | kFaultStageError, FailsafeReason::kRadarFault},
      {stick(1600, 1450, 1500), kFaultStageError, FailsafeReason::kStageError},
      {none, kFaultNone, FailsafeReason::kNoCommand},
      {stick(999, 1450, 1500), kFaultNone, FailsafeReason::kInvalidCommand},
      {stick(1600, 2001, 1500), kFaultNone, FailsafeReason::kInvalidCommand},
  };
  for (const Case& c : cases) {
    Rig r;
    r.good_commands(10);
    r.stream.submit(c.command, c.faults, r.now_us, r.t, r.counters);
    EXPECT_EQ(r.t.stream, StreamState::kNeutral);
    EXPECT_EQ(r.t.last_failsafe, c.why);
    EXPECT_EQ(r.counters.invalid_commands, c.why == FailsafeReason::kInvalidCommand ? 1U : 0U);
    // The good commands count from zero again.
    r.now_us += 100 * kMs;
    r.update();
    ASSERT_EQ(r.t.stream, StreamState::kSilent);
    r.now_us += 50 * kMs;
    r.good_commands(9);
    EXPECT_EQ(r.t.stream, StreamState::kSilent);
    r.now_us += 50 * kMs;
    r.good_commands(1);
    EXPECT_EQ(r.t.stream, StreamState::kStreaming);
  }
}

TEST(MspRcStream, NoCommandForTheTimeoutIsStaleOnce) {
  Rig r;
  r.good_commands(10);
  r.now_us += 100 * kMs;
  r.stream.check_stale(r.now_us, r.t, r.counters);
  EXPECT_EQ(r.t.stream, StreamState::kStreaming);
  r.now_us += 1;
  r.stream.check_stale(r.now_us, r.t, r.counters);
  EXPECT_EQ(r.t.stream, StreamState::kNeutral);
  EXPECT_EQ(r.t.last_failsafe, FailsafeReason::kCommandStale);
  r.now_us += 500 * kMs;
  r.stream.check_stale(r.now_us, r.t, r.counters);
  EXPECT_EQ(r.counters.stale_commands, 1U);
}

TEST(MspRcStream, AStalledPortHoldsTheNeutralPeriodAndRestartsIt) {
  Rig r;
  r.good_commands(10);
  r.stream.enter_failsafe(FailsafeReason::kPortStalled, r.now_us, r.t, r.counters);
  const std::uint64_t fault_us = r.now_us;
  r.now_us = fault_us + 500 * kMs;
  EXPECT_FALSE(r.update(true, true));  // stalled: the neutral period does not end
  EXPECT_EQ(r.t.stream, StreamState::kNeutral);
  r.stream.restart_neutral_period(r.now_us, r.t);  // the port moves again
  r.now_us += 99 * kMs;
  EXPECT_FALSE(r.update());
  r.now_us += 1 * kMs;
  EXPECT_TRUE(r.update());
}

TEST(MspRcStream, TheNeutralPeriodEndsInIdentifyingWhileTheHandshakeRuns) {
  Rig r;
  r.good_commands(10);
  r.stream.enter_failsafe(FailsafeReason::kFcNotAnswering, r.now_us, r.t, r.counters);
  r.now_us += 100 * kMs;
  EXPECT_TRUE(r.update(false));
  EXPECT_EQ(r.t.stream, StreamState::kIdentifying);
}

TEST(MspRcStream, RemembersTheLastTwoFramesSent) {
  Rig r;
  r.good_commands(10);
  RcFrame f;
  ASSERT_TRUE(r.send(f));
  EXPECT_EQ(r.stream.sent_count(), 1U);
  r.now_us += 20 * kMs;
  r.stream.submit(stick(1700, 1300, 1400), kFaultNone, r.now_us, r.t, r.counters);
  ASSERT_TRUE(r.send(f));
  r.now_us += 20 * kMs;
  ASSERT_TRUE(r.send(f));
  EXPECT_EQ(r.stream.sent_count(), 2U);
  EXPECT_EQ(r.stream.sent_history()[0].roll_us, 1700);
  EXPECT_EQ(r.stream.sent_history()[1].roll_us, 1700);
  EXPECT_EQ(r.stream.sent_history()[1].yaw_us, 1400);
  EXPECT_EQ(r.counters.rc_frames_sent, 3U);
}

}  // namespace
}  // namespace radavoid::fw::msp
