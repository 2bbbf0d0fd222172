// The own velocity and the mission's position across the takeover, in the
// closed loop (sim::ScenarioLoop): the pilot flies the vehicle before our
// commands stream (the FC link's handshake, the first good commands), so the
// firmware's own velocity and the mission's position must start from that
// flight, not from rest. Checked against the flight plant's true state (the
// vehicle's physics), never against the firmware's own figures.
#include <gtest/gtest.h>

#include <cmath>

#include "firmware/app/application.hpp"
#include "sim/scenario_loop.hpp"
#include "sim/vehicle_model.hpp"

namespace radavoid::sim {
namespace {

struct Takeover {
  double first_stream_s = -1.0;
  double v_error_first_mps = 1e9;  ///< |own - true| on the first frame our commands fly (body frame)
  double true_speed_first_mps = 0.0;
  double v_error_max_mps = 0.0;   ///< the largest |own - true| while our commands fly
  double position_error_m = 1e9;  ///< |mission - true displacement| on the last frame
  double true_along_m = 0.0;      ///< the true displacement along the start line on the last frame
  bool reached_goal = false;
};

// An open arena, the goal 8 m ahead, flown at `speed_mps`; the vehicle already
// at that speed when the firmware starts (the pilot flying), or at rest.
Takeover fly(double speed_mps, bool in_flight, const fw::config::FirmwareConfig& base) {
  Scenario scenario;
  scenario.speed_mps = speed_mps;
  ScenarioLoop loop(scenario);
  if (in_flight) loop.plant().mutable_vehicle().mutable_state().vx_mps = speed_mps;
  fw::config::ConfigError error;
  EXPECT_EQ(loop.start(base, 1, error), LoopStart::kOk);
  Takeover out;
  for (std::uint64_t t = rig::kTurnUs; t <= 20'000'000; t += rig::kTurnUs) {
    loop.begin_turn(t);
    if (loop.frame_due()) {
      FrameStats stats;
      EXPECT_EQ(loop.deliver_frame(stats), SimStatus::kOk);
    }
    if (loop.step()) {
      const VehicleDynamics& v = loop.plant().vehicle().state();
      // The start pose's frame is the arena's (yaw 0 at the start, held).
      const double c = std::cos(v.yaw_rad);
      const double s = std::sin(v.yaw_rad);
      const double true_vx = c * v.vx_mps + s * v.vy_mps;
      const double true_vy = -s * v.vx_mps + c * v.vy_mps;
      const fw::OwnMotion& own = loop.app().own_motion();
      const bool ours = loop.app().link().telemetry().stream == fw::msp::StreamState::kStreaming &&
                        loop.app().last().sent.command.valid;
      const double v_error = std::hypot(static_cast<double>(own.velocity_mps().x) - true_vx,
                                        static_cast<double>(own.velocity_mps().y) - true_vy);
      if (ours && out.first_stream_s < 0.0) {
        out.first_stream_s = static_cast<double>(t) * 1e-6;
        out.v_error_first_mps = v_error;
        out.true_speed_first_mps = std::hypot(true_vx, true_vy);
      }
      if (ours) out.v_error_max_mps = std::max(out.v_error_max_mps, v_error);
      const fw::Mission& m = loop.app().mission();
      out.true_along_m = v.x_m - scenario.start_x_m;
      out.position_error_m = std::hypot(static_cast<double>(m.along_m()) - out.true_along_m,
                                        static_cast<double>(m.lateral_offset_m()) - (v.y_m - scenario.start_y_m));
    }
    if (loop.finished()) break;
  }
  out.reached_goal = loop.plant().reached_goal();
  return out;
}

// As `radavoid sim` sets it, with the takeover's seeding on (both keys; off by default).
fw::config::FirmwareConfig sim_config() {
  fw::config::FirmwareConfig c{};
  c.shaper.fc_max_speed_mps = static_cast<float>(VehicleConfig{}.manual_speed_mps);
  c.app.own_velocity_pilot = true;
  c.app.mission_from_engagement = true;
  return c;
}

TEST(Takeover, AStreamStartingInFlightAt1MpsStartsFromTheVehiclesVelocity) {
  const Takeover t = fly(1.0, true, sim_config());
  ASSERT_GT(t.first_stream_s, 0.2);  // the pilot flew first (the link's handshake)
  EXPECT_NEAR(t.true_speed_first_mps, 1.0, 0.05);
  EXPECT_LT(t.v_error_first_mps, 0.1);
  EXPECT_LT(t.v_error_max_mps, 0.15);
  // Without the pilot's sticks the stream started from an unknown (zero) velocity.
  fw::config::FirmwareConfig off = sim_config();
  off.app.own_velocity_pilot = false;
  const Takeover o = fly(1.0, true, off);
  EXPECT_GT(o.v_error_first_mps, 0.5);
}

TEST(Takeover, TheMissionsPositionAtTheGoalIsTheVehiclesWithinTheBlindStart) {
  // In flight at 1 m/s when the firmware starts: the flight before the stream
  // counts. What is left is the start before the FC's first MSP_RC reply
  // (0.25 s in, after the link's handshake), flown blind: about 0.25 m.
  const Takeover t = fly(1.0, true, sim_config());
  ASSERT_TRUE(t.reached_goal);
  EXPECT_GT(t.true_along_m, 7.4);  // at the scenario's goal, 8 m from the start, within its 0.5 m
  EXPECT_LT(t.position_error_m, 0.3);
  // From rest (the sim's trials), at 1.5 m/s.
  const Takeover r = fly(1.5, false, sim_config());
  ASSERT_TRUE(r.reached_goal);
  EXPECT_LT(r.position_error_m, 0.25);
  // The own velocity at the stream's start: the first sticks found the vehicle still accelerating from rest
  // (0.25 s in); taken as held (at their set-point) it started 0.3 m/s fast, the FC's tilt tells how far it was.
  EXPECT_LT(r.v_error_first_mps, 0.15);
  // Dead-reckoned from the stream's start with the velocity from 0: more than half a metre short.
  fw::config::FirmwareConfig off = sim_config();
  off.app.own_velocity_pilot = false;
  off.app.mission_from_engagement = false;
  const Takeover o = fly(1.0, true, off);
  EXPECT_GT(o.position_error_m, 0.5);
}

}  // namespace
}  // namespace radavoid::sim
