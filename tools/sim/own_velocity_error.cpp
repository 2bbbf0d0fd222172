// The firmware's own velocity against the flight plant's true velocity in
// the closed loop (sim::ScenarioLoop), per scenario set: the error |own -
// true| (body frame, m/s) on the first frame our commands fly (the stream's
// start) and over every frame they fly (in flight), RMS and max, and the
// share of frames whose velocity came from the radar's static returns.
// Usage: radavoid_own_velocity [--trials N] [--seed S] [--set key=value]... SET...
//   --set: a configuration line (e.g. ego.prior_fusion=false), applied to the
//   defaults `radavoid sim` starts from.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "firmware/app/application.hpp"
#include "firmware/config/config.hpp"
#include "sim/scenario.hpp"
#include "sim/scenario_loop.hpp"
#include "sim/vehicle_model.hpp"

namespace {
using namespace radavoid;

struct Errors {
  double sum2 = 0.0;
  double max = 0.0;
  std::size_t n = 0;
  void add(double e) {
    sum2 += e * e;
    max = std::max(max, e);
    ++n;
  }
  [[nodiscard]] double rms() const { return n == 0 ? 0.0 : std::sqrt(sum2 / static_cast<double>(n)); }
};

}  // namespace

int main(int argc, char** argv) {
  unsigned long trials = 20;
  unsigned long long seed = 1;
  std::string lines;
  std::vector<std::string> sets;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--trials" && i + 1 < argc) {
      trials = std::strtoul(argv[++i], nullptr, 10);
    } else if (a == "--seed" && i + 1 < argc) {
      seed = std::strtoull(argv[++i], nullptr, 10);
    } else if (a == "--set" && i + 1 < argc) {
      lines += std::string(argv[++i]) + "\n";
    } else {
      sets.push_back(a);
    }
  }
  if (sets.empty()) {
    std::fprintf(stderr, "usage: radavoid_own_velocity [--trials N] [--seed S] [--set key=value]... SET...\n");
    return 2;
  }
  fw::config::FirmwareConfig base{};
  base.shaper.fc_max_speed_mps = static_cast<float>(sim::VehicleConfig{}.manual_speed_mps);
  if (!lines.empty()) {
    fw::config::ConfigReport report;
    if (fw::config::load_config_text(lines, base, report) != fw::config::ConfigStatus::kOk) {
      std::fprintf(stderr, "radavoid_own_velocity: the --set lines were refused\n");
      return 2;
    }
  }
  for (const std::string& name : sets) {
    sim::ScenarioSet set{};
    if (!sim::parse_scenario_set(name, set)) {
      std::fprintf(stderr, "radavoid_own_velocity: %s: no such scenario set\n", name.c_str());
      return 2;
    }
    Errors first, flight, before;
    std::size_t frames = 0, radar = 0;
    for (unsigned long i = 0; i < trials; ++i) {
      const sim::Scenario scenario = sim::make_scenario(set, seed, i);
      sim::ScenarioLoop loop(scenario);
      fw::config::ConfigError error;
      if (loop.start(base, seed + i, error) != sim::LoopStart::kOk) return 2;
      bool streamed = false;
      const auto end_us = static_cast<std::uint64_t>(scenario.duration_s * 1e6);
      for (std::uint64_t t = rig::kTurnUs; t <= end_us; t += rig::kTurnUs) {
        loop.begin_turn(t);
        if (loop.frame_due()) {
          sim::FrameStats stats;
          (void)loop.deliver_frame(stats);
        }
        if (loop.step()) {
          const sim::VehicleDynamics& v = loop.plant().vehicle().state();
          const double c = std::cos(v.yaw_rad);
          const double s = std::sin(v.yaw_rad);
          const double true_vx = c * v.vx_mps + s * v.vy_mps;
          const double true_vy = -s * v.vx_mps + c * v.vy_mps;
          const fw::OwnMotion& own = loop.app().own_motion();
          const double e = std::hypot(static_cast<double>(own.velocity_mps().x) - true_vx,
                                      static_cast<double>(own.velocity_mps().y) - true_vy);
          const bool ours = loop.app().link().telemetry().stream == fw::msp::StreamState::kStreaming &&
                            loop.app().last().sent.command.valid;
          if (ours && !streamed) first.add(e);
          streamed = streamed || ours;
          if (ours) {
            flight.add(e);
          } else if (!streamed) {
            before.add(e);
          }
          ++frames;
          radar += own.velocity_source() == fw::VelocitySource::kRadar ? 1U : 0U;
        }
        if (loop.finished()) break;
      }
    }
    std::printf(
        "%-9s trials %lu seed %llu: stream start rms %.3f max %.3f m/s; in flight rms %.3f max %.3f m/s; before the "
        "stream rms %.3f max %.3f m/s; frames from the radar %.1f %%\n",
        name.c_str(), trials, seed, first.rms(), first.max, flight.rms(), flight.max, before.rms(), before.max,
        frames == 0 ? 0.0 : 100.0 * static_cast<double>(radar) / static_cast<double>(frames));
  }
  return 0;
}
