// The applied-values check on its own: MSP_RC replies against the last two
// frames sent, conclusive only with a deflected value, "not applied" after
// the configured mismatches in a row, the tolerance, and the throttle rules.
#include <gtest/gtest.h>

#include <initializer_list>
#include <vector>

#include "firmware/msp/apply_check.hpp"

namespace radavoid::fw::msp {
namespace {

// MSP_RC payload: u16 per channel, the FC's internal order (roll, pitch, yaw, throttle, aux...).
std::vector<std::uint8_t> rc_payload(std::initializer_list<std::uint16_t> us) {
  std::vector<std::uint8_t> p;
  for (const std::uint16_t v : us) {
    p.push_back(static_cast<std::uint8_t>(v & 0xFFU));
    p.push_back(static_cast<std::uint8_t>(v >> 8U));
  }
  return p;
}

struct Rig {
  explicit Rig(const ApplyCheckParams& p = {}) { check.configure(p); }
  void expect(StickValues newest, std::size_t count = 1, StickValues older = {}) {
    check.expect({newest, older}, count);
  }
  void reply(std::initializer_list<std::uint16_t> us) {
    const auto p = rc_payload(us);
    check.on_rc_reply(p, ++now_us, t, counters);
  }
  ApplyCheck check;
  Telemetry t;
  LinkCounters counters;
  std::uint64_t now_us = 0;
};

constexpr StickValues kDeflected = {1600, 1450, 1500};
constexpr StickValues kNeutral = {1500, 1500, 1500};

TEST(MspApplyCheck, AnEchoOfDeflectedValuesProvesTheOverride) {
  Rig r;
  r.expect(kDeflected);
  r.reply({1600, 1450, 1500, 1000, 1800});
  EXPECT_EQ(r.t.applied, ApplyState::kApplied);
  EXPECT_EQ(r.t.fc_rc.count, 5U);
  EXPECT_EQ(r.t.fc_rc.us[4], 1800);
  EXPECT_EQ(r.t.fc_rc_us, 1U);
}

TEST(MspApplyCheck, WithinTheToleranceOnly) {
  Rig r;  // 5 us
  r.expect(kDeflected);
  r.reply({1605, 1445, 1500, 1000});
  EXPECT_EQ(r.t.applied, ApplyState::kApplied);
  Rig off;
  off.expect(kDeflected);
  off.reply({1606, 1450, 1500, 1000});
  EXPECT_EQ(off.t.applied, ApplyState::kUnknown);
  EXPECT_EQ(off.check.mismatches(), 1U);
}

TEST(MspApplyCheck, NotAppliedAfterTheMismatchesInARow) {
  Rig r;  // 3 in a row
  r.expect(kDeflected);
  r.reply({1500, 1500, 1500, 1000});  // the pilot's centred sticks
  r.reply({1500, 1500, 1500, 1000});
  EXPECT_EQ(r.t.applied, ApplyState::kUnknown);
  r.reply({1500, 1500, 1500, 1000});
  EXPECT_EQ(r.t.applied, ApplyState::kNotApplied);
  // One conclusive match clears it.
  r.reply({1600, 1450, 1500, 1000});
  EXPECT_EQ(r.t.applied, ApplyState::kApplied);
  EXPECT_EQ(r.check.mismatches(), 0U);
}

TEST(MspApplyCheck, NeutralValuesProveNothing) {
  Rig r;
  r.expect(kDeflected);
  r.reply({1500, 1500, 1500, 1000});
  r.reply({1500, 1500, 1500, 1000});
  r.expect(kNeutral);
  r.reply({1500, 1500, 1500, 1000});  // matches, but the pilot's sticks would too
  EXPECT_EQ(r.t.applied, ApplyState::kUnknown);
  EXPECT_EQ(r.check.mismatches(), 2U);  // not reset by an inconclusive match
  // Deflection below the minimum (30 us) is no proof either.
  r.expect({1529, 1500, 1471});
  r.reply({1529, 1500, 1471, 1000});
  EXPECT_EQ(r.t.applied, ApplyState::kUnknown);
  r.expect({1500, 1500, 1470});
  r.reply({1500, 1500, 1470, 1000});
  EXPECT_EQ(r.t.applied, ApplyState::kApplied);
}

TEST(MspApplyCheck, EitherOfTheLastTwoFramesMatches) {
  Rig r;
  r.expect({1700, 1500, 1500}, 2, kDeflected);
  r.reply({1600, 1450, 1500, 1000});  // the FC still shows the older frame
  EXPECT_EQ(r.t.applied, ApplyState::kApplied);
  Rig one;
  one.expect({1700, 1500, 1500}, 1, kDeflected);  // only the newest counts
  one.reply({1600, 1450, 1500, 1000});
  EXPECT_EQ(one.check.mismatches(), 1U);
}

TEST(MspApplyCheck, NothingExpectedNothingConcluded) {
  Rig r;
  r.check.expect({kDeflected, kDeflected}, 0);
  for (int i = 0; i < 5; ++i) r.reply({1500, 1500, 1500, 1000});
  EXPECT_EQ(r.t.applied, ApplyState::kUnknown);
  EXPECT_EQ(r.check.mismatches(), 0U);
  EXPECT_EQ(r.t.fc_rc_us, 5U);  // but the channels are reported
  r.expect(kDeflected);
  r.check.clear();
  r.reply({1500, 1500, 1500, 1000});
  EXPECT_EQ(r.check.mismatches(), 0U);
}

TEST(MspApplyCheck, NoRcSourceIsAMismatch) {
  ApplyCheckParams p;
  p.mismatches = 1;
  Rig r(p);
  r.expect(kDeflected);
  r.reply({});  // the FC has no receiver: empty MSP_RC
  EXPECT_EQ(r.t.applied, ApplyState::kNotApplied);
  EXPECT_EQ(r.t.fc_rc.count, 0U);
}

TEST(MspApplyCheck, AMalformedReplyIsCountedAndIgnored) {
  Rig r;
  r.expect(kDeflected);
  const std::vector<std::uint8_t> odd = {0x40, 0x06, 0xaa};
  r.check.on_rc_reply(odd, 7, r.t, r.counters);
  EXPECT_EQ(r.counters.malformed_replies, 1U);
  EXPECT_EQ(r.t.fc_rc_us, 0U);
  EXPECT_EQ(r.check.mismatches(), 0U);
}

TEST(MspApplyCheck, AFixedThrottleMustMatchToo) {
  ApplyCheckParams p;
  p.throttle_fixed = true;
  p.throttle_us = 1300;
  p.throttle_sent = true;
  Rig r(p);
  r.expect(kDeflected);
  r.reply({1600, 1450, 1500, 1000});
  EXPECT_EQ(r.check.mismatches(), 1U);
  r.reply({1600, 1450, 1500, 1303});
  EXPECT_EQ(r.t.applied, ApplyState::kApplied);
  EXPECT_FALSE(r.t.throttle_placeholder_seen);  // only with the placeholder policy
}

TEST(MspApplyCheck, TheThrottlePlaceholderReachingTheFcIsReported) {
  ApplyCheckParams p;  // not commanded: the placeholder 1000 us
  p.throttle_sent = true;
  Rig r(p);
  r.expect(kDeflected);
  r.reply({1600, 1450, 1500, 1000});  // the FC's mask includes throttle
  EXPECT_TRUE(r.t.throttle_placeholder_seen);
  r.reply({1600, 1450, 1500, 1320});  // the pilot's throttle
  EXPECT_FALSE(r.t.throttle_placeholder_seen);
  ApplyCheckParams q;
  q.throttle_sent = false;  // throttle beyond the channels sent: cannot be ours
  Rig s(q);
  s.expect(kDeflected);
  s.reply({1600, 1450, 1500, 1000});
  EXPECT_FALSE(s.t.throttle_placeholder_seen);
}

}  // namespace
}  // namespace radavoid::fw::msp
