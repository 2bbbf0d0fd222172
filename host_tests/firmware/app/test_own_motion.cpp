// OwnMotion (firmware/app/own_motion.hpp): the frame interval and the frames
// missed, the own velocity from the radar or from the commands, the yaw rate
// from the FC's heading.
#include <gtest/gtest.h>

#include <cmath>

#include "firmware/app/application.hpp"
#include "firmware/app/own_motion.hpp"

namespace radavoid::fw {
namespace {

struct OwnMotionRig {
  config::FirmwareConfig config = config::FirmwareConfig{}.derived();
  AppHealth health;
  OwnMotion motion{config, health};
  dsp::DetectionList none{};
  msp::Telemetry fc{};
  avoidance::StickCommand previous{};
  OwnMotionRig() { EXPECT_EQ(motion.init(), tracking::EgoVelocityStatus::kOk); }
  OwnMotionFrame at(std::uint64_t t_us, const dsp::DetectionList& d, bool accepted = true) {
    return motion.update(d, accepted, fc, previous, t_us);
  }
  OwnMotionFrame at(std::uint64_t t_us) { return at(t_us, none); }
};

// Static objects seen from a vehicle moving at (vx, vy): v_r = -(vx cos b + vy sin b).
dsp::DetectionList static_scene(float vx_mps, float vy_mps) {
  dsp::DetectionList d{};
  const float bearings[] = {-0.6F, -0.35F, -0.1F, 0.15F, 0.4F, 0.65F, 0.9F};
  for (float b : bearings) {
    dsp::Detection& x = d.items[d.count++];
    x.range_m = 4.0F;
    x.bearing_rad = b;
    x.radial_velocity_mps = -(vx_mps * std::cos(b) + vy_mps * std::sin(b));
    x.snr_db = 20.0F;
  }
  return d;
}

TEST(OwnMotion, FrameIntervalIsTheFramePeriodFirstThenTheTimestampsGap) {
  OwnMotionRig r;
  EXPECT_FLOAT_EQ(r.at(1'000'000).dt_s, 0.05F);  // first frame: the configured 50 ms
  EXPECT_FLOAT_EQ(r.at(1'060'000).dt_s, 0.06F);
  EXPECT_EQ(r.health.frames_missed, 0U);         // 1.2 periods: none missing
  EXPECT_FLOAT_EQ(r.at(1'060'000).dt_s, 0.05F);  // not later than the last one: the period again
}

TEST(OwnMotion, CountsTheFramesMissingBetweenTwoTimestamps) {
  OwnMotionRig r;
  (void)r.at(1'000'000);
  (void)r.at(1'200'000);  // 4 periods: 3 missing
  EXPECT_EQ(r.health.frames_missed, 3U);
  (void)r.at(1'275'000);  // 1.5 periods exactly: not counted
  EXPECT_EQ(r.health.frames_missed, 3U);
  (void)r.at(1'355'000);  // 1.6 periods: rounds to 2, one missing
  EXPECT_EQ(r.health.frames_missed, 4U);
}

TEST(OwnMotion, TakesTheRadarsEstimateWhenTheFrameWasAccepted) {
  OwnMotionRig r;
  const dsp::DetectionList scene = static_scene(0.8F, -0.2F);
  const OwnMotionFrame m = r.at(1'000'000, scene);
  ASSERT_TRUE(m.ego.valid);
  EXPECT_NEAR(m.ego.vx_mps, 0.8F, 1e-3F);
  EXPECT_NEAR(m.ego.vy_mps, -0.2F, 1e-3F);
  EXPECT_GT(m.ego.velocity_sigma_mps, 0.0F);
  EXPECT_EQ(r.health.ego_from_radar, 1U);
  EXPECT_NEAR(r.motion.velocity_mps().x, 0.8F, 1e-3F);
  // A rejected frame's detections are not used (and nothing streams): unknown.
  const OwnMotionFrame rejected = r.at(1'050'000, scene, false);
  EXPECT_FALSE(rejected.ego.valid);
  EXPECT_EQ(r.health.ego_from_radar, 1U);
}

TEST(OwnMotion, FollowsTheCommandsThroughTheFcsVelocityLagWhileStreaming) {
  OwnMotionRig r;
  r.previous.valid = true;
  r.previous.vx_cmd_mps = 1.0F;
  r.previous.vy_cmd_mps = -0.4F;
  // Not streaming: the commands do not move the vehicle.
  EXPECT_FALSE(r.at(1'000'000).ego.valid);
  r.fc.stream = msp::StreamState::kStreaming;
  const OwnMotionFrame m = r.at(1'100'000);  // dt 0.1 s, lag 0.4 s: a quarter of the way
  ASSERT_TRUE(m.ego.valid);
  EXPECT_FLOAT_EQ(m.ego.vx_mps, 0.25F);
  EXPECT_FLOAT_EQ(m.ego.vy_mps, -0.1F);
  EXPECT_FLOAT_EQ(m.ego.velocity_sigma_mps, 0.3F);
  EXPECT_FLOAT_EQ(r.motion.velocity_mps().x, 0.25F);
  // A gap longer than the lag: all the way.
  EXPECT_FLOAT_EQ(r.at(2'100'000).ego.vx_mps, 1.0F);
  EXPECT_EQ(r.health.ego_from_radar, 0U);
  // An invalid previous command: unknown, the last velocity kept.
  r.previous.valid = false;
  EXPECT_FALSE(r.at(2'150'000).ego.valid);
  EXPECT_FLOAT_EQ(r.motion.velocity_mps().x, 1.0F);
}

TEST(OwnMotion, NonFiniteVelocityIsZeroForThePlannerAndTheShaper) {
  OwnMotionRig r;
  r.fc.stream = msp::StreamState::kStreaming;
  r.previous.valid = true;
  r.previous.vx_cmd_mps = NAN;
  (void)r.at(1'000'000);
  EXPECT_TRUE(std::isnan(r.motion.velocity_mps().x));
  EXPECT_EQ(r.motion.finite_velocity_mps().x, 0.0F);
  EXPECT_EQ(r.motion.finite_velocity_mps().y, 0.0F);
}

TEST(OwnMotion, YawRateFromTheHeadingWhileItIsFresh) {
  OwnMotionRig r;
  r.fc.attitude_us = 900'000;
  r.fc.attitude.yaw_deg = 350.0F;
  OwnMotionFrame m = r.at(1'000'000);
  EXPECT_TRUE(m.heading_fresh);
  EXPECT_EQ(m.ego.yaw_rate_rps, 0.0F);  // one heading: no rate yet
  r.fc.attitude_us = 1'000'000;
  r.fc.attitude.yaw_deg = 10.0F;  // 20 deg clockwise in 0.1 s across north: turning right
  m = r.at(1'050'000);
  EXPECT_TRUE(m.heading_fresh);
  EXPECT_NEAR(m.ego.yaw_rate_rps, -20.0F * 0.017453292F / 0.1F, 1e-4F);
  // The same heading sample again: no new rate.
  EXPECT_EQ(r.at(1'100'000).ego.yaw_rate_rps, 0.0F);
  // Older than 0.5 s: stale.
  EXPECT_FALSE(r.at(1'500'000).heading_fresh);
}

}  // namespace
}  // namespace radavoid::fw
