// Command shaping: stick values from physics (a = g tan(theta)), the FC's
// scaling, sign conventions of AETR sticks, limits, and "no command".
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "avoidance/command_shaper.hpp"
#include "avoidance/planner.hpp"

namespace radavoid::avoidance {
namespace {

const float kNan = std::numeric_limits<float>::quiet_NaN();
constexpr double kG = 9.80665;
constexpr double kRadToDeg = 57.29577951308232;

ShaperInput input(float vx, float vy, float dt = 0.02F) {
  ShaperInput in;
  in.velocity.vx_mps = vx;
  in.velocity.vy_mps = vy;
  in.velocity.valid = true;
  in.dt_s = dt;
  in.velocity.timestamp_us = 1234;
  return in;
}

TEST(CommandShaperConfig, RejectsBadRanges) {
  CommandShaper s;
  ShaperConfig c;
  EXPECT_EQ(s.init(c), ShaperStatus::kOk);
  c.rc_min_us = 1600;  // above centre
  EXPECT_EQ(s.init(c), ShaperStatus::kInvalidConfig);
  c = {};
  c.bank_limit_deg = 40.0F;  // beyond the FC's maximum inclination (30)
  EXPECT_EQ(s.init(c), ShaperStatus::kInvalidConfig);
  c = {};
  c.fc_max_speed_mps = kNan;
  EXPECT_EQ(s.init(c), ShaperStatus::kInvalidConfig);
}

TEST(CommandShaperVelocity, DeflectionIsVelocityOverTheFcMaximumSpeed) {
  CommandShaper s;
  ShaperConfig c;
  c.fc_max_speed_mps = 2.0F;
  ASSERT_EQ(s.init(c), ShaperStatus::kOk);
  StickCommand out;
  // 0.5 m/s forward, 0.25 m/s left: pitch +0.25 * 500, roll -0.125 * 500.
  ASSERT_EQ(s.process(input(0.5F, 0.25F), out), ShaperStatus::kOk);
  EXPECT_TRUE(out.valid);
  EXPECT_EQ(out.mode, CommandMode::kVelocity);
  EXPECT_EQ(out.pitch_us, 1625);
  EXPECT_EQ(out.roll_us, 1438);  // 1500 - 62.5, rounded half away from zero
  EXPECT_EQ(out.yaw_us, 1500);
  EXPECT_FLOAT_EQ(out.vx_cmd_mps, 0.5F);
  EXPECT_EQ(out.timestamp_us, 1234U);
}

TEST(CommandShaperVelocity, DeadbandIsSkippedOver) {
  CommandShaper s;
  ShaperConfig c;
  c.fc_max_speed_mps = 5.0F;
  c.stick_deadband_us = 10;
  ASSERT_EQ(s.init(c), ShaperStatus::kOk);
  StickCommand out;
  // 0.05 m/s = 1 % of full scale: 10 + 0.01 * 490 = 14.9 us.
  ASSERT_EQ(s.process(input(0.05F, 0.0F), out), ShaperStatus::kOk);
  EXPECT_EQ(out.pitch_us, 1515);
  ASSERT_EQ(s.process(input(0.0F, 0.0F), out), ShaperStatus::kOk);
  EXPECT_EQ(out.pitch_us, 1500);
}

TEST(CommandShaperVelocity, SaturatesAtTheConfiguredRcLimits) {
  CommandShaper s;
  ShaperConfig c;
  c.rc_min_us = 1200;
  c.rc_max_us = 1800;  // the reference's limits
  c.fc_max_speed_mps = 1.0F;
  ASSERT_EQ(s.init(c), ShaperStatus::kOk);
  StickCommand out;
  ASSERT_EQ(s.process(input(5.0F, 5.0F), out), ShaperStatus::kOk);
  EXPECT_EQ(out.pitch_us, 1800);
  EXPECT_EQ(out.roll_us, 1200);
  EXPECT_GT(s.counters().saturated, 0U);
}

TEST(CommandShaperAttitude, SteadyTiltIsAtanOfAccelerationOverG) {
  // Error 1 m/s forward, gain 1 /s: a = 1 m/s^2, pitch = atan(1 / g) = 5.82 deg
  // nose down; reached after the rate limit (60 deg/s * 0.02 s per step).
  CommandShaper s;
  ShaperConfig c;
  c.mode = CommandMode::kAttitude;
  ASSERT_EQ(s.init(c), ShaperStatus::kOk);
  StickCommand out;
  ShaperInput in = input(1.0F, 0.0F);
  for (int k = 0; k < 10; ++k) ASSERT_EQ(s.process(in, out), ShaperStatus::kOk);
  const double pitch_deg = std::atan(1.0 / kG) * kRadToDeg;
  EXPECT_EQ(out.pitch_us, static_cast<std::uint16_t>(std::lround(1500.0 + pitch_deg / 30.0 * 500.0)));
  EXPECT_EQ(out.roll_us, 1500);
  // Leftward velocity error: roll left, stick below centre.
  in = input(0.0F, 1.0F);
  for (int k = 0; k < 20; ++k) ASSERT_EQ(s.process(in, out), ShaperStatus::kOk);
  EXPECT_EQ(out.roll_us, static_cast<std::uint16_t>(std::lround(1500.0 - pitch_deg / 30.0 * 500.0)));
}

TEST(CommandShaperAttitude, TiltRateIsLimited) {
  CommandShaper s;
  ShaperConfig c;
  c.mode = CommandMode::kAttitude;
  c.tilt_rate_limit_dps = 50.0F;
  ASSERT_EQ(s.init(c), ShaperStatus::kOk);
  StickCommand out;
  // A huge error asks for the bank limit at once; one 20 ms step allows 1 deg.
  ASSERT_EQ(s.process(input(10.0F, 0.0F), out), ShaperStatus::kOk);
  EXPECT_EQ(out.pitch_us, static_cast<std::uint16_t>(std::lround(1500.0 + 1.0 / 30.0 * 500.0)));
}

TEST(CommandShaperAttitude, TotalTiltStaysInsideTheBankLimit) {
  CommandShaper s;
  ShaperConfig c;
  c.mode = CommandMode::kAttitude;
  c.bank_limit_deg = 10.0F;
  ASSERT_EQ(s.init(c), ShaperStatus::kOk);
  StickCommand out;
  for (int k = 0; k < 100; ++k) ASSERT_EQ(s.process(input(20.0F, -20.0F), out), ShaperStatus::kOk);
  const double pitch = (out.pitch_us - 1500.0) / 500.0 * 30.0;
  const double roll = (out.roll_us - 1500.0) / 500.0 * 30.0;
  EXPECT_LE(std::hypot(pitch, roll), 10.0 + 0.1);  // 0.1 deg: one microsecond of rounding
  EXPECT_GT(std::hypot(pitch, roll), 9.8);
}

// The yaw tests' set-up: a shaper with the default configuration, standing
// still, engaged at a heading (the reference it then holds).
class CommandShaperYaw : public ::testing::Test {
 protected:
  void engage(float heading_deg) {
    ASSERT_EQ(s.init(ShaperConfig{}), ShaperStatus::kOk);
    in.heading_valid = true;
    step(heading_deg);
  }
  void step(float heading_deg) {
    in.heading_deg = heading_deg;
    ASSERT_EQ(s.process(in, out), ShaperStatus::kOk);
  }
  CommandShaper s;
  StickCommand out;
  ShaperInput in = input(0.0F, 0.0F);
};

TEST_F(CommandShaperYaw, HoldsTheHeadingFoundAtEngagementInDegrees) {
  // Reference 90 deg, heading drifts to 100 deg (clockwise): error -10 deg,
  // gain 1 /s -> +10 deg/s counter-clockwise -> yaw stick below centre by
  // 10 / 200 * 500 = 25 us. (In rad/s units by mistake it would be 0.17 deg/s.)
  engage(90.0F);
  EXPECT_EQ(out.yaw_us, 1500);
  step(100.0F);
  EXPECT_FLOAT_EQ(out.yaw_rate_cmd_dps, 10.0F);
  EXPECT_EQ(out.yaw_us, 1475);
}

TEST_F(CommandShaperYaw, HeadingErrorWrapsAcrossNorth) {
  engage(355.0F);
  step(5.0F);  // 10 deg clockwise of the reference, not 350 the other way
  EXPECT_NEAR(out.yaw_rate_cmd_dps, 10.0F, 1e-3F);
}

TEST_F(CommandShaperYaw, RateIsLimited) {
  engage(0.0F);
  step(270.0F);  // 90 deg counter-clockwise of the reference
  EXPECT_FLOAT_EQ(out.yaw_rate_cmd_dps, -30.0F);
}

TEST_F(CommandShaperYaw, ALookRequestTurnsTheNoseAndTheHeldHeadingStaysTheReference) {
  // Held 90 deg. The planner asks the nose 0.3 rad (17.19 deg) to the left
  // (counter-clockwise): +17.19 deg/s at 1 /s. Turned 10 deg left (heading
  // 80 deg) the nose is 10 deg off the held heading; the request gone, the
  // hold turns it back clockwise at 10 deg/s.
  engage(90.0F);
  EXPECT_FLOAT_EQ(s.nose_offset_rad(90.0F), 0.0F);
  in.velocity.look = true;
  in.velocity.look_rad = 0.3F;
  step(90.0F);
  EXPECT_NEAR(out.yaw_rate_cmd_dps, 0.3 * 180.0 / 3.14159265358979, 1e-3);
  EXPECT_NEAR(s.nose_offset_rad(80.0F), 10.0 * 3.14159265358979 / 180.0, 1e-5);
  in.velocity.look = false;
  step(80.0F);
  EXPECT_NEAR(out.yaw_rate_cmd_dps, -10.0F, 1e-3F);
  // A request beyond 90 degrees or not finite is no request: the hold.
  in.velocity.look = true;
  in.velocity.look_rad = 2.0F;
  step(80.0F);
  EXPECT_NEAR(out.yaw_rate_cmd_dps, -10.0F, 1e-3F);
}

TEST(CommandShaperInput, NoCommandUpstreamGivesNoCommandAndResets) {
  CommandShaper s;
  ShaperConfig c;
  c.mode = CommandMode::kAttitude;
  ASSERT_EQ(s.init(c), ShaperStatus::kOk);
  StickCommand out;
  for (int k = 0; k < 50; ++k) ASSERT_EQ(s.process(input(3.0F, 0.0F), out), ShaperStatus::kOk);
  ASSERT_GT(out.pitch_us, 1550);
  ShaperInput none = input(3.0F, 0.0F);
  none.velocity.valid = false;
  EXPECT_EQ(s.process(none, out), ShaperStatus::kNoCommand);
  EXPECT_FALSE(out.valid);
  // Nothing latched: the rate limiter starts again from level.
  ASSERT_EQ(s.process(input(3.0F, 0.0F), out), ShaperStatus::kOk);
  EXPECT_EQ(out.pitch_us, static_cast<std::uint16_t>(std::lround(1500.0 + 1.2 / 30.0 * 500.0)));
}

TEST(CommandShaperInput, NanAnywhereGivesNoCommand) {
  CommandShaper s;
  ShaperConfig c;
  c.mode = CommandMode::kAttitude;
  ASSERT_EQ(s.init(c), ShaperStatus::kOk);
  StickCommand out;
  ShaperInput in = input(kNan, 0.0F);
  EXPECT_EQ(s.process(in, out), ShaperStatus::kInvalidInput);
  EXPECT_FALSE(out.valid);
  in = input(0.5F, 0.0F);
  in.own_velocity_mps.y = kNan;
  EXPECT_EQ(s.process(in, out), ShaperStatus::kInvalidInput);
  in = input(0.5F, 0.0F);
  in.heading_valid = true;
  in.heading_deg = kNan;
  EXPECT_EQ(s.process(in, out), ShaperStatus::kInvalidInput);
  in = input(0.5F, 0.0F, 0.0F);
  EXPECT_EQ(s.process(in, out), ShaperStatus::kInvalidInput);
  EXPECT_EQ(s.counters().invalid_input, 4U);
}

TEST(CommandShaperProperty, RandomInputStaysFiniteAndInsideLimits) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<float> u(-1.0F, 1.0F);
  std::uniform_real_distribution<float> u01(0.0F, 1.0F);
  for (int mode = 0; mode < 2; ++mode) {
    ShaperConfig c;
    c.mode = mode == 0 ? CommandMode::kVelocity : CommandMode::kAttitude;
    c.rc_min_us = 1200;
    c.rc_max_us = 1800;
    CommandShaper s;
    ASSERT_EQ(s.init(c), ShaperStatus::kOk);
    for (int k = 0; k < 5000; ++k) {
      ShaperInput in = input(30.0F * u(rng), 30.0F * u(rng), 0.001F + 0.2F * u01(rng));
      in.own_velocity_mps = {10.0F * u(rng), 10.0F * u(rng)};
      in.heading_valid = u01(rng) < 0.8F;
      in.heading_deg = 720.0F * u(rng);
      const bool poison = u01(rng) < 0.02F;
      if (poison) in.velocity.vy_mps = kNan;
      StickCommand out;
      const ShaperStatus st = s.process(in, out);
      if (poison) {
        ASSERT_EQ(st, ShaperStatus::kInvalidInput);
        ASSERT_FALSE(out.valid);
        continue;
      }
      ASSERT_EQ(st, ShaperStatus::kOk);
      for (const std::uint16_t v : {out.roll_us, out.pitch_us, out.yaw_us}) {
        ASSERT_GE(v, 1200);
        ASSERT_LE(v, 1800);
      }
      ASSERT_TRUE(std::isfinite(out.yaw_rate_cmd_dps));
      ASSERT_LE(std::fabs(out.yaw_rate_cmd_dps), c.yaw_rate_limit_dps);
    }
  }
}

TEST(PlannerShaperChain, NanTrackStopsTheStream) {
  // The defect of the reference: the last RC values kept going out after a
  // NaN. Here a NaN upstream gives "no command" at the end of the chain.
  Planner planner;
  CommandShaper shaper;
  ASSERT_EQ(planner.init(PlannerConfig{}), PlannerStatus::kOk);
  ASSERT_EQ(shaper.init(ShaperConfig{}), ShaperStatus::kOk);
  tracking::TrackList l;
  l.count = 1;
  l.items[0].state = tracking::TrackState::kConfirmed;
  l.items[0].x_m = 2.0F;
  ShaperInput in = input(0.0F, 0.0F);
  StickCommand out;
  ASSERT_EQ(planner.process(l, {0.8F, 0.0F}, {0.8F, 0.0F}, 0.02F, in.velocity), PlannerStatus::kOk);
  ASSERT_EQ(shaper.process(in, out), ShaperStatus::kOk);
  ASSERT_TRUE(out.valid);
  l.items[0].x_m = kNan;
  EXPECT_EQ(planner.process(l, {0.8F, 0.0F}, {0.8F, 0.0F}, 0.02F, in.velocity), PlannerStatus::kInvalidInput);
  EXPECT_EQ(shaper.process(in, out), ShaperStatus::kNoCommand);
  EXPECT_FALSE(out.valid);
}

}  // namespace
}  // namespace radavoid::avoidance
