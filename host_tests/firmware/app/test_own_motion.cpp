// OwnMotion (firmware/app/own_motion.hpp): the frame interval and the frames
// missed, the own velocity from the FC's GPS, the radar or the commands (the
// source chosen, its 1-sigma), the yaw rate from the FC's heading.
#include <gtest/gtest.h>

#include <cmath>

#include "avoidance/command_shaper.hpp"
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
  // Our stream on and the last command (previous) valid: the command model's input.
  void stream_on() {
    fc.stream = msp::StreamState::kStreaming;
    previous.valid = true;
  }
  void stream_on(float vx_cmd_mps, float vy_cmd_mps = 0.0F) {
    stream_on();
    previous.vx_cmd_mps = vx_cmd_mps;
    previous.vy_cmd_mps = vy_cmd_mps;
  }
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
  r.config.app.own_velocity_pilot = false;  // the command model alone (on by default)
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
  EXPECT_FLOAT_EQ(m.ego.velocity_sigma_mps, 0.3F);  // own_velocity_pilot off: the model's own sigma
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
  r.stream_on(NAN);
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
  // The whole turn since the last sample in this frame (yaw_turn_per_frame, the default): over the
  // frame's 0.05 s, so that the rate times the frame's interval is the FC's 20 degrees.
  EXPECT_NEAR(m.dt_s, 0.05F, 1e-6F);
  EXPECT_NEAR(m.ego.yaw_rate_rps * m.dt_s, -20.0F * 0.017453292F, 1e-5F);
  // The same heading sample again: no new rate.
  EXPECT_EQ(r.at(1'100'000).ego.yaw_rate_rps, 0.0F);
  // Older than 0.5 s: stale.
  EXPECT_FALSE(r.at(1'500'000).heading_fresh);
}

// Part "abeam" (yaw_turn_per_frame): the FC's heading arrives every other
// frame (the MSP telemetry turns), the vehicle turning left at 30 deg/s for
// 2 s. What the world model and the tracker integrate (the yaw rate times the
// frame's interval, summed) is the FC's turn, 60 degrees, written here; off,
// the rate over the samples' 0.1 s given in one frame of 0.05 s: half of it
// (room with the nose turned: the world model 44 degrees against 97).
TEST(OwnMotion, TheYawIntegratedOverTheFramesIsTheFcsTurnWithYawTurnPerFrame) {
  const auto integrated_deg = [](bool per_frame) {
    OwnMotionRig r;
    r.config.app.yaw_turn_per_frame = per_frame;
    double sum_rad = 0.0;
    for (int f = 0; f <= 40; ++f) {
      const std::uint64_t t_us = 1'000'000U + static_cast<std::uint64_t>(f) * 50'000U;
      if (f % 2 == 0) {  // a new heading sample: compass, clockwise, so turning left lowers it
        r.fc.attitude_us = t_us;
        r.fc.attitude.yaw_deg = std::fmod(360.0F + 10.0F - 30.0F * 0.05F * static_cast<float>(f), 360.0F);
      }
      const OwnMotionFrame m = r.at(t_us);
      sum_rad += static_cast<double>(m.ego.yaw_rate_rps) * static_cast<double>(m.dt_s);
    }
    return sum_rad * 180.0 / 3.14159265358979323846;
  };
  EXPECT_NEAR(integrated_deg(true), 60.0, 0.1);
  EXPECT_NEAR(integrated_deg(false), 30.0, 0.1);  // the old rule: half the turn
}

// Part "lookfirst": the command model while the nose turns. The physics, written here: the FC holds a
// velocity over ground, v_w' = (R(psi) c - v_w) / tau (its set-point the body command c turned with the
// nose), integrated in 1 ms steps from rest; the body-frame velocity is R(-psi) v_w. The nose turns left
// (MSP yaw decreasing) at 40 deg/s for 1.5 s, then holds; the heading is reported every frame.
TEST(OwnMotion, TheCommandModelTurnsWithTheNoseAsTheFcsVelocityLagDoes) {
  OwnMotionRig r;
  r.stream_on(0.8F, 0.3F);
  const double tau = static_cast<double>(r.config.app.fc_velocity_lag_s);
  const double rate = 40.0 * 3.14159265358979323846 / 180.0;  // rad/s, counter-clockwise
  const auto psi_at = [&](double t) { return rate * (t < 1.5 ? t : 1.5); };
  double vwx = 0.0;
  double vwy = 0.0;
  double t = 0.0;
  double worst = 0.0;
  double worst_unturned = 0.0;  // a model that ignores the turn: the plain lag toward c
  double ux = 0.0;
  double uy = 0.0;
  for (int k = 1; k <= 50; ++k) {
    for (int j = 0; j < 50; ++j) {  // 50 ms of physics
      const double p = psi_at(t);
      const double sx = std::cos(p) * 0.8 - std::sin(p) * 0.3;
      const double sy = std::sin(p) * 0.8 + std::cos(p) * 0.3;
      vwx += (sx - vwx) * 0.001 / tau;
      vwy += (sy - vwy) * 0.001 / tau;
      t += 0.001;
    }
    const double p = psi_at(t);
    const double bx = std::cos(p) * vwx + std::sin(p) * vwy;
    const double by = -std::sin(p) * vwx + std::cos(p) * vwy;
    const auto t_us = static_cast<std::uint64_t>(1'000'000 + 50'000 * k);
    r.fc.attitude_us = t_us;
    r.fc.attitude.yaw_deg = static_cast<float>(std::fmod(720.0 - p * 180.0 / 3.14159265358979323846, 360.0));
    const OwnMotionFrame m = r.at(t_us);
    ASSERT_EQ(m.velocity_source, VelocitySource::kCommand);
    ux += (0.8 - ux) * 0.125;
    uy += (0.3 - uy) * 0.125;
    if (k < 3) continue;  // the first headings give no rate yet
    worst =
        std::fmax(worst, std::hypot(static_cast<double>(m.ego.vx_mps) - bx, static_cast<double>(m.ego.vy_mps) - by));
    worst_unturned = std::fmax(worst_unturned, std::hypot(ux - bx, uy - by));
  }
  EXPECT_LT(worst, 0.05) << "the command model leaves the FC's velocity lag under a turn";
  EXPECT_GT(worst_unturned, 0.15);  // what the test would see of a model that ignores the turn
  // After the turn (1 s of holding), both agree with the command again.
  EXPECT_NEAR(r.motion.velocity_mps().x, 0.8F, 0.03F);
  EXPECT_NEAR(r.motion.velocity_mps().y, 0.3F, 0.03F);
}

// --- the FC's own velocity (MSP_RAW_GPS) ---------------------------------------------

// The FC reports a GPS solution and a heading, both received at t_us.
void fc_reports(msp::Telemetry& fc, std::uint64_t t_us, float speed_mps, float course_deg, float heading_deg,
                float dop = 1.0F) {
  fc.gps = {2, 10, speed_mps, course_deg, dop};
  fc.gps_us = t_us;
  fc.attitude.yaw_deg = heading_deg;
  fc.attitude_us = t_us;
}

// Static returns with alternating Doppler errors: a radar estimate with a real spread.
dsp::DetectionList noisy_static_scene(float vx_mps, float vy_mps, float error_mps) {
  dsp::DetectionList d = static_scene(vx_mps, vy_mps);
  for (std::size_t i = 0; i < d.count; ++i) d.items[i].radial_velocity_mps += (i % 2 == 0 ? 1.0F : -1.0F) * error_mps;
  return d;
}

TEST(OwnMotion, TakesTheFcsGpsVelocityTurnedIntoTheBodyFrame) {
  OwnMotionRig r;
  // Facing 30 deg (north-north-east), moving toward 75 deg: 45 deg to the right of the nose.
  fc_reports(r.fc, 990'000, 2.0F, 75.0F, 30.0F);
  const OwnMotionFrame m = r.at(1'000'000);
  ASSERT_TRUE(m.ego.valid);
  EXPECT_EQ(m.velocity_source, VelocitySource::kFc);
  const float rel = 45.0F * 0.017453292F;
  EXPECT_NEAR(m.ego.vx_mps, 2.0F * std::cos(rel), 1e-4F);   // forward
  EXPECT_NEAR(m.ego.vy_mps, -2.0F * std::sin(rel), 1e-4F);  // to the right: negative y (left positive)
  EXPECT_EQ(r.motion.velocity_source(), VelocitySource::kFc);
  EXPECT_EQ(r.motion.frames_from_fc(), 1U);
  EXPECT_NEAR(r.motion.velocity_mps().x, m.ego.vx_mps, 1e-6F);
  // Across north: facing 350, moving toward 10: 20 deg right.
  fc_reports(r.fc, 1'040'000, 1.0F, 10.0F, 350.0F);
  const OwnMotionFrame n = r.at(1'050'000);
  EXPECT_NEAR(n.ego.vx_mps, std::cos(20.0F * 0.017453292F), 1e-4F);
  EXPECT_NEAR(n.ego.vy_mps, -std::sin(20.0F * 0.017453292F), 1e-4F);
  EXPECT_EQ(r.health.ego_from_radar, 0U);
}

TEST(OwnMotion, ReportsTheUncertaintyOfEachSource) {
  OwnMotionRig r;
  // Nothing at all: unknown, with the planner's margin.
  OwnMotionFrame m = r.at(1'000'000);
  EXPECT_EQ(m.velocity_source, VelocitySource::kNone);
  EXPECT_FLOAT_EQ(m.velocity_sigma_mps, kUnknownVelocitySigma_mps);
  EXPECT_FLOAT_EQ(r.motion.velocity_sigma_mps(), kUnknownVelocitySigma_mps);
  // The FC's: at least the receiver's accuracy, growing with the DOP, the speed and the age.
  fc_reports(r.fc, 1'049'000, 1.0F, 0.0F, 0.0F);
  m = r.at(1'050'000);
  ASSERT_EQ(m.velocity_source, VelocitySource::kFc);
  const float fresh = m.velocity_sigma_mps;
  EXPECT_GE(fresh, kGpsVelocitySigma_mps);
  EXPECT_LT(fresh, 0.3F);
  EXPECT_FLOAT_EQ(r.motion.velocity_sigma_mps(), fresh);
  EXPECT_FLOAT_EQ(m.ego.velocity_sigma_mps, fresh);  // the tracker gets the same
  fc_reports(r.fc, 1'099'000, 1.0F, 0.0F, 0.0F, 3.0F);
  EXPECT_GT(r.at(1'100'000).velocity_sigma_mps, fresh + 0.2F);  // DOP 3
  fc_reports(r.fc, 1'149'000, 3.0F, 0.0F, 0.0F);
  EXPECT_GT(r.at(1'150'000).velocity_sigma_mps, fresh);  // faster: the heading's error counts more
  fc_reports(r.fc, 1'000'000, 1.0F, 0.0F, 0.0F);
  r.fc.attitude_us = 1'199'000;
  const float aged = r.at(1'200'000).velocity_sigma_mps;  // the GPS reply 0.2 s old
  EXPECT_GT(aged, fresh + 0.1F);
  // The command model's.
  r.config.app.own_velocity_pilot = false;  // (on by default)
  r.fc = msp::Telemetry{};
  r.stream_on();
  m = r.at(1'250'000);
  EXPECT_EQ(m.velocity_source, VelocitySource::kCommand);
  EXPECT_FLOAT_EQ(m.velocity_sigma_mps, kCommandedVelocitySigma_mps);  // own_velocity_pilot off
}

TEST(OwnMotion, WithThePilotsSticksTheModelsSigmaCarriesWhatTheLagStartedFrom) {
  OwnMotionRig r;
  r.config.app.own_velocity_pilot = true;
  fc_reports(r.fc, 999'000, 1.0F, 0.0F, 0.0F);
  const float gps = r.at(1'000'000).velocity_sigma_mps;
  // The GPS stops; our commands: the model's own sigma and the GPS's it started from, 50 ms of a 0.4 s lag later.
  r.fc = msp::Telemetry{};
  r.stream_on();
  const OwnMotionFrame m = r.at(1'050'000);
  EXPECT_EQ(m.velocity_source, VelocitySource::kCommand);
  const float kept = 1.0F - 0.05F / 0.4F;
  EXPECT_FLOAT_EQ(m.velocity_sigma_mps,
                  std::sqrt(kCommandedVelocitySigma_mps * kCommandedVelocitySigma_mps + kept * kept * gps * gps));
  // Long after (a gap longer than the lag), the model's own.
  EXPECT_NEAR(r.at(3'050'000).velocity_sigma_mps, kCommandedVelocitySigma_mps, 1e-6F);
  // Unknown in between (no source): the lag starts again from the unknown's 1 m/s.
  r.previous.valid = false;
  EXPECT_EQ(r.at(3'100'000).velocity_source, VelocitySource::kNone);
  r.previous.valid = true;
  EXPECT_FLOAT_EQ(r.at(3'150'000).velocity_sigma_mps,
                  std::sqrt(kCommandedVelocitySigma_mps * kCommandedVelocitySigma_mps + kept * kept));
}

TEST(OwnMotion, StaleFcVelocityFallsBackToTheRadarThenTheCommands) {
  OwnMotionRig r;
  r.stream_on(0.5F);
  fc_reports(r.fc, 1'000'000, 1.0F, 0.0F, 0.0F);
  EXPECT_EQ(r.at(1'000'000).velocity_source, VelocitySource::kFc);
  EXPECT_FLOAT_EQ(r.motion.velocity_mps().x, 1.0F);
  // The GPS reply 0.5 s old (the poll stopped, the FC lost): the commands, from the last velocity.
  r.fc.gps_us = 550'000;
  r.fc.attitude_us = 1'050'000;
  const OwnMotionFrame cmd = r.at(1'050'000);
  EXPECT_EQ(cmd.velocity_source, VelocitySource::kCommand);
  EXPECT_LT(cmd.ego.vx_mps, 1.0F);
  EXPECT_GT(cmd.ego.vx_mps, 0.5F);
  // With static returns in view: the radar.
  EXPECT_EQ(r.at(1'550'000, static_scene(0.7F, 0.0F)).velocity_source, VelocitySource::kRadar);
  // A fresh GPS but a stale heading: the velocity cannot be turned into the body frame.
  fc_reports(r.fc, 1'600'000, 1.0F, 0.0F, 0.0F);
  r.fc.attitude_us = 1'000'000;
  EXPECT_EQ(r.at(1'600'000).velocity_source, VelocitySource::kCommand);
  // No fix, or too few satellites.
  fc_reports(r.fc, 1'650'000, 1.0F, 0.0F, 0.0F);
  r.fc.gps.fix = 0;
  EXPECT_EQ(r.at(1'650'000).velocity_source, VelocitySource::kCommand);
  fc_reports(r.fc, 1'700'000, 1.0F, 0.0F, 0.0F);
  r.fc.gps.satellites = kMinGpsSatellites - 1;
  EXPECT_EQ(r.at(1'700'000).velocity_source, VelocitySource::kCommand);
  fc_reports(r.fc, 1'750'000, 1.0F, 0.0F, 0.0F);
  EXPECT_EQ(r.at(1'750'000).velocity_source, VelocitySource::kFc);
  EXPECT_EQ(r.motion.frames_from_fc(), 2U);
}

TEST(OwnMotion, TheMeasurementWithTheSmallerSigmaWins) {
  OwnMotionRig radar_only;
  const dsp::DetectionList noisy = noisy_static_scene(0.8F, 0.0F, 0.3F);
  const OwnMotionFrame alone = radar_only.at(1'000'000, noisy);
  ASSERT_EQ(alone.velocity_source, VelocitySource::kRadar);
  const float radar_sigma = alone.velocity_sigma_mps;

  OwnMotionRig good_gps;
  fc_reports(good_gps.fc, 1'000'000, 0.8F, 0.0F, 0.0F);
  const OwnMotionFrame g = good_gps.at(1'000'000, noisy);
  ASSERT_LT(g.velocity_sigma_mps, radar_sigma) << "the scene's Doppler errors must make the radar worse than a GPS";
  EXPECT_EQ(g.velocity_source, VelocitySource::kFc);

  OwnMotionRig poor_gps;
  fc_reports(poor_gps.fc, 1'000'000, 0.8F, 0.0F, 0.0F, 20.0F);  // DOP 20
  const OwnMotionFrame p = poor_gps.at(1'000'000, noisy);
  EXPECT_EQ(p.velocity_source, VelocitySource::kRadar);
  EXPECT_FLOAT_EQ(p.velocity_sigma_mps, radar_sigma);
  EXPECT_EQ(poor_gps.health.ego_from_radar, 1U);
}

// The FC reports the sticks it flies (MSP_RC, internal order roll, pitch, yaw, throttle) at t_us.
void fc_flies(msp::Telemetry& fc, std::uint64_t t_us, std::uint16_t roll_us, std::uint16_t pitch_us) {
  fc.fc_rc.count = 4;
  fc.fc_rc.us[0] = roll_us;
  fc.fc_rc.us[1] = pitch_us;
  fc.fc_rc.us[2] = 1500;
  fc.fc_rc.us[3] = 1500;
  fc.fc_rc_us = t_us;
}

TEST(OwnMotion, BeforeOurStreamTheVelocityFollowsThePilotsSticksThroughTheFcsLag) {
  OwnMotionRig r;
  r.config.app.own_velocity_pilot = true;
  r.config.shaper.fc_max_speed_mps = 2.0F;
  r.config.shaper.stick_deadband_us = 20;
  // Pitch 1720: 200 us beyond the 20 us deadband of 480: 2 m/s x 200 / 480 forward; roll 1400 (left): 80 / 480.
  const float vx_set = 2.0F * 200.0F / 480.0F;
  const float vy_set = 2.0F * 80.0F / 480.0F;
  fc_flies(r.fc, 990'000, 1400, 1720);
  r.fc.stream = msp::StreamState::kSilent;
  OwnMotionFrame m = r.at(1'000'000);
  ASSERT_EQ(m.velocity_source, VelocitySource::kPilot);
  // Nothing known before: the sticks taken as held, the vehicle at their set-point, the start unknown.
  EXPECT_NEAR(m.ego.vx_mps, vx_set, 1e-5F);
  EXPECT_NEAR(m.ego.vy_mps, vy_set, 1e-5F);
  const float kept = 1.0F - 0.05F / 0.4F;
  EXPECT_FLOAT_EQ(m.velocity_sigma_mps, std::sqrt(0.09F + kept * kept * 1.0F));
  // The pilot lets go (centred sticks, inside the deadband): a first-order lag of 0.4 s toward rest,
  // v(t) = v0 exp(-t / 0.4) for the FC; the model's steps of 50 ms are (1 - 0.05 / 0.4) each.
  fc_flies(r.fc, 1'040'000, 1510, 1490);
  float vx_ref = vx_set;
  for (std::uint64_t t = 1'050'000; t <= 1'400'000; t += 50'000) {
    m = r.at(t);
    vx_ref *= kept;
    if (t % 200'000 == 0) fc_flies(r.fc, t, 1510, 1490);  // the next poll
    ASSERT_EQ(m.velocity_source, VelocitySource::kPilot) << t;
    EXPECT_NEAR(m.ego.vx_mps, vx_ref, 1e-5F);
  }
  const double exact = static_cast<double>(vx_set) * std::exp(-0.4 / 0.4);
  EXPECT_NEAR(static_cast<double>(r.motion.velocity_mps().x), exact, 0.03);  // the FC's own exponential
  EXPECT_EQ(r.motion.frames_from_pilot(), 9U);
  // Our stream starts: the commands take over from the lag state, not from 0.
  const float v0 = r.motion.velocity_mps().x;
  r.stream_on(1.0F);
  m = r.at(1'450'000);
  EXPECT_EQ(m.velocity_source, VelocitySource::kCommand);
  EXPECT_NEAR(m.ego.vx_mps, v0 + (1.0F - v0) * 0.125F, 1e-5F);
  // The FC ignores our stream (the switch off): the pilot's sticks again.
  r.fc.override_switch = msp::OverrideSwitch::kOff;
  EXPECT_EQ(r.at(1'500'000).velocity_source, VelocitySource::kPilot);
  r.fc.override_switch = msp::OverrideSwitch::kOn;
  r.fc.applied = msp::ApplyState::kNotApplied;
  EXPECT_EQ(r.at(1'550'000).velocity_source, VelocitySource::kPilot);
}

// The first sticks while the FC is still getting to their set-point (a pilot who just pushed them, the
// simulator's trials from rest): the FC's velocity loop dv/dt = (set-point - v) / tau shows its acceleration as
// the tilt, a = g tan(tilt), so the vehicle is at set-point - tau a, not at the set-point.
TEST(OwnMotion, ThePilotsFirstSticksStartFromWhatTheFcsTiltSaysTheVehicleIsAt) {
  OwnMotionRig r;
  r.config.app.own_velocity_pilot = true;
  r.config.shaper.fc_max_speed_mps = 2.0F;
  fc_flies(r.fc, 990'000, 1400, 1750);  // 1 m/s forward, 0.4 m/s left
  r.fc.stream = msp::StreamState::kSilent;
  // Accelerating forward at 1.5 m/s^2 and left at 0.5 m/s^2: nose down, left wing down (MSP: nose up and right
  // wing down positive).
  const double g = 9.80665;
  const double tau = 0.4;
  const double ax = 1.5;
  const double ay = 0.5;
  r.fc.attitude.pitch_deg = static_cast<float>(-std::atan(ax / g) * 180.0 / 3.141592653589793);
  r.fc.attitude.roll_deg = static_cast<float>(-std::atan(ay / g) * 180.0 / 3.141592653589793);
  r.fc.attitude_us = 990'000;
  const OwnMotionFrame m = r.at(1'000'000);
  ASSERT_EQ(m.velocity_source, VelocitySource::kPilot);
  // v0 = set-point - tau a, then the lag's first step of 50 ms toward the set-point: (1 - 0.05 / 0.4) of the rest.
  const double kept = 1.0 - 0.05 / tau;
  EXPECT_NEAR(m.ego.vx_mps, 1.0 - kept * tau * ax, 1e-4);
  EXPECT_NEAR(m.ego.vy_mps, 0.4 - kept * tau * ay, 1e-4);
  // A stale attitude (0.5 s old): the sticks taken as held.
  OwnMotionRig stale;
  stale.config.app.own_velocity_pilot = true;
  stale.config.shaper.fc_max_speed_mps = 2.0F;
  stale.fc = r.fc;
  stale.fc.attitude_us = 500'000;
  EXPECT_NEAR(stale.at(1'000'000).ego.vx_mps, 1.0F, 1e-5F);
}

TEST(OwnMotion, ThePilotsSticksOnlyFreshInVelocityModeAndWithTheKeyOn) {
  const auto source = [](auto&& change) {
    OwnMotionRig r;
    r.config.app.own_velocity_pilot = true;
    fc_flies(r.fc, 990'000, 1500, 1800);
    change(r);
    return r.at(1'000'000).velocity_source;
  };
  EXPECT_EQ(source([](OwnMotionRig&) {}), VelocitySource::kPilot);
  EXPECT_EQ(source([](OwnMotionRig& r) { r.fc.fc_rc_us = 490'000; }), VelocitySource::kNone);  // 0.51 s old
  EXPECT_EQ(source([](OwnMotionRig& r) { r.fc.fc_rc.count = 2; }), VelocitySource::kNone);     // no roll/pitch/yaw
  EXPECT_EQ(source([](OwnMotionRig& r) { r.config.shaper.mode = avoidance::CommandMode::kAttitude; }),
            VelocitySource::kNone);  // angle mode: the sticks are tilts, not velocities
  EXPECT_EQ(source([](OwnMotionRig& r) { r.config.app.own_velocity_pilot = false; }), VelocitySource::kNone);
  // A measurement wins over the model.
  OwnMotionRig r;
  r.config.app.own_velocity_pilot = true;
  fc_flies(r.fc, 990'000, 1500, 1800);
  EXPECT_EQ(r.at(1'000'000, static_scene(0.5F, 0.0F)).velocity_source, VelocitySource::kRadar);
}

TEST(OwnMotion, ThePilotsSetPointIsWhatTheShapersSticksAskFor) {
  // The inverse of the shaper's velocity-mode mapping (deadband compensation included), to the microsecond.
  OwnMotionRig r;
  r.config.app.own_velocity_pilot = true;
  r.config.shaper.fc_max_speed_mps = 2.0F;
  r.config.shaper.stick_deadband_us = 30;
  avoidance::CommandShaper shaper;
  ASSERT_EQ(shaper.init(r.config.shaper), avoidance::ShaperStatus::kOk);
  const float per_us = 2.0F / 470.0F;
  std::uint64_t t = 1'000'000;
  for (const avoidance::Vec2 v : {avoidance::Vec2{0.7F, -0.3F}, avoidance::Vec2{-1.2F, 0.9F}, avoidance::Vec2{}}) {
    avoidance::ShaperInput in{};
    in.velocity.vx_mps = v.x;
    in.velocity.vy_mps = v.y;
    in.velocity.valid = true;
    in.dt_s = 0.05F;
    avoidance::StickCommand sticks;
    ASSERT_EQ(shaper.process(in, sticks), avoidance::ShaperStatus::kOk);
    fc_flies(r.fc, t - 1000, sticks.roll_us, sticks.pitch_us);
    OwnMotionRig fresh;  // nothing known: the set-point itself
    fresh.config.shaper = r.config.shaper;
    fresh.config.app.own_velocity_pilot = true;
    fresh.fc = r.fc;
    const OwnMotionFrame m = fresh.at(t);
    EXPECT_NEAR(m.ego.vx_mps, v.x, per_us);
    EXPECT_NEAR(m.ego.vy_mps, v.y, per_us);
    t += 50'000;
  }
}

}  // namespace
}  // namespace radavoid::fw
