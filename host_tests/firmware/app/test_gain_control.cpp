// The IF gain control: one 6 dB step down at the first clipped codes, back
// up only when the echo that clipped has moved away. The raise condition
// comes from the radar equation: the echo amplitude goes as R^-2, so one
// gain step (x2 in amplitude) plus a step of margin needs (R / R_clip)^2 >= 4.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "firmware/app/gain_control.hpp"

namespace radavoid::fw {
namespace {

constexpr float kNone = std::numeric_limits<float>::infinity();

GainControl make(std::uint8_t max_code = 4, std::uint8_t min_code = 0, std::uint16_t hold = 5) {
  GainControl g;
  GainControlConfig c;
  c.max_gain_code = max_code;
  c.min_gain_code = min_code;
  c.hold_frames = hold;
  EXPECT_EQ(g.init(c), GainControlStatus::kOk);
  return g;
}

TEST(GainControl, StartsAtTheConfiguredGainAndStepsDownOnClippingToTheFloor) {
  GainControl g = make(4, 2);
  EXPECT_EQ(g.gain_code(), 4);
  EXPECT_EQ(g.update(false, 3.0F), 4);
  EXPECT_EQ(g.update(true, 0.6F), 3);
  EXPECT_EQ(g.update(true, 0.5F), 2);
  EXPECT_EQ(g.update(true, 0.4F), 2);  // never below agc_min_gain_code
  EXPECT_EQ(g.changes(), 2U);
}

TEST(GainControl, RaisesOnlyAfterTheHoldAndWhenTheClippingEchoIsTwiceAsFar) {
  constexpr float kClip_m = 0.6F;
  // Echo at gain g+1 relative to the level that clipped, dB: amplitude ~ R^-2.
  const auto headroom_db = [](float r_m) { return 40.0F * std::log10(r_m / kClip_m); };
  GainControl g = make(4, 0, 5);
  ASSERT_EQ(g.update(true, kClip_m), 3);
  // Closer than twice the clipping range: raising would come within 6 dB of clipping.
  for (int i = 0; i < 20; ++i) EXPECT_EQ(g.update(false, 1.1F), 3);
  EXPECT_LT(headroom_db(1.1F), 12.04F);
  // Farther: after the hold the gain goes back up, and not a frame earlier.
  EXPECT_GT(headroom_db(1.3F), 12.04F);
  GainControl h = make(4, 0, 5);
  ASSERT_EQ(h.update(true, kClip_m), 3);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(h.update(false, 1.3F), 3);
  EXPECT_EQ(h.update(false, 1.3F), 4);
  EXPECT_EQ(h.update(false, 1.3F), 4);  // never above the configured gain
}

TEST(GainControl, ARejectedFrameUsesTheLastKnownRangeAndAnEmptyViewAllowsTheRaise) {
  GainControl g = make(4, 0, 3);
  EXPECT_EQ(g.update(false, 0.7F), 4);
  EXPECT_EQ(g.update(true, kNone), 3);                              // rejected: no detections; the clip range is 0.7 m
  for (int i = 0; i < 5; ++i) EXPECT_EQ(g.update(false, 1.3F), 3);  // 1.3 < 2 x 0.7
  EXPECT_EQ(g.update(false, 1.5F), 4);
  // Nothing detected at all (NaN or none): nothing close enough to clip is in view.
  GainControl h = make(4, 0, 3);
  ASSERT_EQ(h.update(true, 0.5F), 3);
  EXPECT_EQ(h.update(false, std::nanf("")), 3);
  EXPECT_EQ(h.update(false, kNone), 3);
  EXPECT_EQ(h.update(false, kNone), 4);
}

TEST(GainControl, DisabledKeepsTheGainAndBadConfigurationsAreRefused) {
  GainControl g;
  GainControlConfig c;
  c.enabled = false;
  ASSERT_EQ(g.init(c), GainControlStatus::kOk);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(g.update(true, 0.3F), c.max_gain_code);
  EXPECT_EQ(g.changes(), 0U);
  GainControlConfig bad;
  bad.min_gain_code = 5;
  bad.max_gain_code = 4;
  EXPECT_EQ(g.init(bad), GainControlStatus::kInvalidConfig);
  bad = {};
  bad.max_gain_code = 8;
  EXPECT_EQ(g.init(bad), GainControlStatus::kInvalidConfig);
  bad = {};
  bad.hold_frames = 0;
  EXPECT_EQ(g.init(bad), GainControlStatus::kInvalidConfig);
  bad = {};
  bad.raise_range_factor = 1.0F;
  EXPECT_EQ(g.init(bad), GainControlStatus::kInvalidConfig);
  bad.raise_range_factor = std::nanf("");
  EXPECT_EQ(g.init(bad), GainControlStatus::kInvalidConfig);
}

}  // namespace
}  // namespace radavoid::fw
