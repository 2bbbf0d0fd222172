#include "sim/scenario_loop.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace radavoid::sim {
namespace {

/// The view the oracle's returns and tracks are limited to (the tracker's defaults).
constexpr double kOracleFov_rad = 1.134;
constexpr double kOracleMinRange_m = 0.5;
constexpr double kOracleMaxRange_m = 12.0;
/// Wall points: spacing along the wall, farthest range.
constexpr double kOracleWallStep_m = 0.2;
constexpr double kOracleWallRange_m = 5.0;
constexpr float kOracleSigma_m = 0.02F;

FlightPlantConfig plant_config(const Scenario& scenario, const FcModelChoice& fc) {
  FlightPlantConfig c;
  c.vehicle.radius_m = scenario.radius_m;
  c.fc.kind = fc.kind;
  c.fc.gps = fc.gps;
  return c;
}

}  // namespace

/// The oracle's stage tap (see ScenarioLoopOptions::oracle).
class ScenarioLoop::OracleTap final : public fw::StageTap {
 public:
  OracleTap(const Scene& scene, const FlightPlant& plant, const hal::emulated::EmulatedClock& clock)
      : scene_(scene), plant_(plant), clock_(clock) {}

  void detections(dsp::DetectionList& out) noexcept override {
    const Frame f = frame();
    out.count = 0;
    struct Return {
      double range, bearing, vr;
    };
    std::vector<Return> returns;
    const auto add = [&](double bx, double by, double vx_rel, double vy_rel) {
      const double r = std::hypot(bx, by);
      const double b = std::atan2(by, bx);
      if (r < kOracleMinRange_m || r > kOracleMaxRange_m || std::fabs(b) > kOracleFov_rad) return;
      returns.push_back({r, b, (bx * vx_rel + by * vy_rel) / r});
    };
    for (const Body& o : bodies(f)) {
      // The near surface of the cylinder, on the line of sight.
      const double d = std::hypot(o.x, o.y);
      if (d <= o.radius) continue;
      const double k = (d - o.radius) / d;
      add(k * o.x, k * o.y, o.vx - f.vx, o.vy - f.vy);
    }
    for (const Wall& w : scene_.walls) {
      const double len = std::hypot(w.x1_m - w.x0_m, w.y1_m - w.y0_m);
      const int n = std::clamp(static_cast<int>(len / kOracleWallStep_m), 1, 200);
      for (int i = 0; i <= n; ++i) {
        const double s = static_cast<double>(i) / n;
        double bx = 0.0;
        double by = 0.0;
        f.to_body(w.x0_m + s * (w.x1_m - w.x0_m) + w.vx_mps * f.t, w.y0_m + s * (w.y1_m - w.y0_m) + w.vy_mps * f.t, bx,
                  by);
        if (std::hypot(bx, by) > kOracleWallRange_m) continue;
        double wvx = 0.0;
        double wvy = 0.0;
        f.rotate_to_body(w.vx_mps, w.vy_mps, wvx, wvy);
        add(bx, by, wvx - f.vx, wvy - f.vy);
      }
    }
    // The nearest first, as many as the list holds.
    std::sort(returns.begin(), returns.end(), [](const Return& a, const Return& b) { return a.range < b.range; });
    for (const Return& r : returns) {
      if (out.count >= kMaxDetections) break;
      out.items[out.count++] = {
          static_cast<float>(r.range), static_cast<float>(r.bearing), static_cast<float>(r.vr), 30.0F, 0, 0};
    }
  }

  void tracks(tracking::TrackList& out) noexcept override {
    const Frame f = frame();
    out.count = 0;
    std::uint16_t id = 0;
    for (const Body& o : bodies(f)) {
      ++id;
      const double r = std::hypot(o.x, o.y);
      if (r > kOracleMaxRange_m || out.count >= kMaxTracks) continue;
      tracking::Track& t = out.items[out.count++];
      t = {};
      t.id = id;
      t.state = tracking::TrackState::kConfirmed;
      t.x_m = static_cast<float>(o.x);
      t.y_m = static_cast<float>(o.y);
      t.vx_mps = static_cast<float>(o.vx - f.vx);
      t.vy_mps = static_cast<float>(o.vy - f.vy);
      t.vx_abs_mps = static_cast<float>(o.vx);
      t.vy_abs_mps = static_cast<float>(o.vy);
      t.pos_cov_m2[0][0] = t.pos_cov_m2[1][1] = kOracleSigma_m * kOracleSigma_m;
      t.vel_cov_m2ps2[0][0] = t.vel_cov_m2ps2[1][1] = kOracleSigma_m * kOracleSigma_m;
      t.age_frames = 100;
      t.abs_velocity_valid = true;
    }
  }

 private:
  /// The vehicle at this instant: pose, its velocity in body axes.
  struct Frame {
    double px, py, c, s, vx, vy, t;
    void to_body(double wx, double wy, double& bx, double& by) const {
      bx = c * (wx - px) + s * (wy - py);
      by = -s * (wx - px) + c * (wy - py);
    }
    void rotate_to_body(double wx, double wy, double& bx, double& by) const {
      bx = c * wx + s * wy;
      by = -s * wx + c * wy;
    }
  };
  /// A pole or a person in the body frame: centre, radius, own velocity (body axes).
  struct Body {
    double x, y, radius, vx, vy;
  };
  [[nodiscard]] Frame frame() const {
    const VehicleState v = plant_.vehicle().scene_state();
    Frame f{v.position_m.x,
            v.position_m.y,
            std::cos(v.yaw_rad),
            std::sin(v.yaw_rad),
            0.0,
            0.0,
            static_cast<double>(clock_.now_us()) * 1e-6};
    f.rotate_to_body(v.velocity_mps.x, v.velocity_mps.y, f.vx, f.vy);
    return f;
  }
  [[nodiscard]] std::vector<Body> bodies(const Frame& f) const {
    std::vector<Body> out;
    const auto add = [&](double wx, double wy, double radius, double wvx, double wvy) {
      Body b{0.0, 0.0, radius, 0.0, 0.0};
      f.to_body(wx, wy, b.x, b.y);
      f.rotate_to_body(wvx, wvy, b.vx, b.vy);
      out.push_back(b);
    };
    for (const Pole& p : scene_.poles)
      add(p.x_m + p.vx_mps * f.t, p.y_m + p.vy_mps * f.t, p.radius_m, p.vx_mps, p.vy_mps);
    constexpr double kPersonRadius_m = 0.25;
    for (const Person& p : scene_.people)
      add(p.x_m + p.vx_mps * f.t, p.y_m + p.vy_mps * f.t, kPersonRadius_m, p.vx_mps, p.vy_mps);
    return out;
  }

  const Scene& scene_;
  const FlightPlant& plant_;
  const hal::emulated::EmulatedClock& clock_;
};

ScenarioLoop::ScenarioLoop(const Scenario& scenario, const ScenarioLoopOptions& options)
    : radar_(std::make_unique<hal::emulated::EmulatedRadarFrontEnd>()),
      fc_port_(512, 512),
      log_port_(options.log_tx_bytes > 0
                    ? std::make_unique<hal::emulated::EmulatedSerialPort>(options.log_tx_bytes, options.log_rx_bytes)
                    : nullptr),
      plant_(std::make_unique<FlightPlant>(fc_port_, scenario, plant_config(scenario, options.fc))),
      config_(std::make_unique<fw::config::FirmwareConfig>()),
      scene_(to_scene(scenario)),
      oracle_(options.oracle && options.stage_tap == nullptr ? std::make_unique<OracleTap>(scene_, *plant_, clock_)
                                                             : nullptr),
      app_(std::make_unique<fw::Application>(fw::AppPorts{*radar_, fc_port_, log_port_.get(), clock_, nullptr,
                                                          oracle_ ? oracle_.get() : options.stage_tap})),
      rig_(clock_, *app_, *plant_) {}

ScenarioLoop::~ScenarioLoop() = default;

LoopStart ScenarioLoop::start(const fw::config::FirmwareConfig& base, std::uint64_t seed,
                              fw::config::ConfigError& error) {
  // The firmware's picture of the vehicle follows the scenario: its radius,
  // the cruise speed it is sent at.
  *config_ = base;
  config_->planner.vehicle_radius_m = static_cast<float>(plant_->scenario().radius_m);
  config_->app.cruise_speed_mps = static_cast<float>(plant_->scenario().speed_mps);
  // The mission's goal: the scenario's, in the start pose's frame (x ahead, y left).
  const Scenario& sc = plant_->scenario();
  const double yaw_rad = sc.start_yaw_deg * std::numbers::pi / 180.0;
  const double gx = sc.goal_x_m - sc.start_x_m;
  const double gy = sc.goal_y_m - sc.start_y_m;
  config_->app.goal_ahead_m = static_cast<float>(std::max(0.0, std::cos(yaw_rad) * gx + std::sin(yaw_rad) * gy));
  config_->app.goal_left_m = static_cast<float>(-std::sin(yaw_rad) * gx + std::cos(yaw_rad) * gy);
  if (app_->init(*config_, error) != fw::AppStatus::kOk) return LoopStart::kConfigRefused;
  if (synth_.configure(radar_->config(), SimParams{}, seed) != SimStatus::kOk) return LoopStart::kSimRefused;
  const std::uint64_t period_us = static_cast<std::uint64_t>(config_->radar.frame_period_ms) * 1000U;
  schedule_ = rig::FrameSchedule(period_us, period_us);
  return LoopStart::kOk;
}

bool ScenarioLoop::frame_due() {
  if (!schedule_.due(clock_.now_us())) return false;
  ++frames_;
  return true;
}

SimStatus ScenarioLoop::deliver_frame(FrameStats& stats) {
  return synth_.deliver_frame(scene_, plant_->vehicle().scene_state(), static_cast<double>(clock_.now_us()) * 1e-6,
                              *radar_, stats);
}

bool ScenarioLoop::finished() const {
  return plant_->monitor().collided() || (plant_->scenario().goal_reachable && plant_->reached_goal());
}

}  // namespace radavoid::sim
