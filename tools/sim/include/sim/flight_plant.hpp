#pragma once
/// @file
/// What the firmware's MSP port is connected to in the closed loop: the
/// flight-controller model, the vehicle it flies, the pilot (toward the goal
/// at the scenario's cruise speed, on the pilot's receiver channels) and the
/// collision truth, for one scenario. The caller (the `sim` subcommand, a
/// test) runs the firmware on the same clock and calls advance_to() with the
/// time; the plant ticks the FC model every `tick_us`, steps the vehicle with
/// the channels the FC uses at the same rate, gives the FC model the vehicle's
/// attitude for its ATTITUDE / ALTITUDE replies, and checks the clearance
/// every `truth_period_us`. It is the closed-loop rig's FC side in a scenario
/// (rig::FcSide; sim::ScenarioLoop).
#include <cstdint>
#include <vector>

#include "hal/emulated/emulated_serial_port.hpp"
#include "rig/fc_side.hpp"
#include "sim/collision_truth.hpp"
#include "sim/fc_model.hpp"
#include "sim/scenario.hpp"
#include "sim/vehicle_model.hpp"

namespace radavoid::sim {

struct FlightPlantConfig {
  FcModelConfig fc{};
  VehicleConfig vehicle{};  ///< radius_m is replaced by the scenario's
  std::uint32_t tick_us = 1000;
  std::uint32_t truth_period_us = 10000;  ///< at 1.5 m/s the vehicle moves 15 mm between checks
};

class FlightPlant final : public rig::FcSide {
 public:
  FlightPlant(hal::emulated::EmulatedSerialPort& fc_port, const Scenario& scenario, const FlightPlantConfig& config);

  /// Advances everything to now_us (monotonic; the first call starts at 0).
  void advance_to(std::uint64_t now_us) override;

  [[nodiscard]] FcModel& fc() { return fc_; }
  [[nodiscard]] const Scenario& scenario() const { return scenario_; }
  [[nodiscard]] const VehicleModel& vehicle() const { return vehicle_; }
  /// The vehicle itself (a test's start already in flight).
  [[nodiscard]] VehicleModel& mutable_vehicle() { return vehicle_; }
  [[nodiscard]] const Clearance& last_clearance() const { return last_; }
  [[nodiscard]] const CollisionMonitor& monitor() const { return monitor_; }
  /// Within kGoalReachedM of the goal at some check so far.
  [[nodiscard]] bool reached_goal() const { return reached_goal_; }
  /// The outcome so far (frames: the caller's count).
  [[nodiscard]] RunSummary summary(std::int64_t frames) const;
  /// The scenario's success rule: no contact, and the goal reached when reachable.
  [[nodiscard]] bool succeeded() const;

 private:
  void check_truth(double t_s);

  Scenario scenario_;
  FlightPlantConfig config_;
  FcModel fc_;
  VehicleModel vehicle_;
  std::vector<PoleObstacle> poles_;
  Clearance last_{};
  CollisionMonitor monitor_{};
  bool reached_goal_ = false;
  std::uint64_t now_us_ = 0;
  std::uint64_t next_truth_us_ = 0;
};

}  // namespace radavoid::sim
