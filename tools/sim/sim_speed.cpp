// Frames per second of the scene simulator on one host core, for the scene of
// the speed target (issue 4): two poles and the floor, default 16 x 64 frame,
// the vehicle flying toward the poles.
// Usage: radavoid_sim_speed [frames] [--no-floor] [--no-noise] [--arena]
// (--no-*: where the time goes; --arena: adds the four walls of a 9 x 9 m arena and a walking person)
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <vector>

#include "sim/if_synthesizer.hpp"

int main(int argc, char** argv) {
  using namespace radavoid;
  long frames = 4000;
  bool arena = false;
  sim::SimParams params{};
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--no-floor") {
      params.clutter.floor_enabled = false;
    } else if (arg == "--no-noise") {
      params.receiver.thermal_noise_enabled = false;
    } else if (arg == "--arena") {
      arena = true;
    } else {
      char* end = nullptr;
      frames = std::strtol(argv[i], &end, 10);
      if (end == argv[i] || *end != '\0' || frames <= 0 || frames > 10'000'000) {
        std::fprintf(
            stderr,
            "radavoid_sim_speed: expected a frame count 1..10000000, --no-floor, --no-noise or --arena, not '%s'\n",
            argv[i]);
        return 2;
      }
    }
  }
  const hal::RadarConfig radar{};
  sim::IfSynthesizer synth;
  if (synth.configure(radar, params, 1) != sim::SimStatus::kOk) return 1;
  sim::Scene scene;
  scene.poles.push_back({0.0, 0.0, 0.25, 2.0, 1.0, 0.0, 0.0});
  scene.poles.push_back({1.5, -0.6, 0.25, 2.0, 1.0, 0.0, 0.0});
  if (arena) {
    scene.walls.push_back({-4.5, -4.5, 4.5, -4.5, 2.5, 0.3, 0.0, 0.0});
    scene.walls.push_back({4.5, -4.5, 4.5, 4.5, 2.5, 0.3, 0.0, 0.0});
    scene.walls.push_back({4.5, 4.5, -4.5, 4.5, 2.5, 0.3, 0.0, 0.0});
    scene.walls.push_back({-4.5, 4.5, -4.5, -4.5, 2.5, 0.3, 0.0, 0.0});
    scene.people.push_back({3.0, 2.0, -0.5, -1.0, 0.0});
  }
  const sim::Trajectory path({{-4.0, 0.0, 1.0}, {4.0, 0.0, 1.0}}, 0.8);
  std::vector<std::uint16_t> codes(hal::frame_code_count(radar));
  sim::FrameStats stats{};
  unsigned checksum = 0;
  const std::clock_t c0 = std::clock();
  const auto t0 = std::chrono::steady_clock::now();
  for (long i = 0; i < frames; ++i) {
    const double t = static_cast<double>(i % 200) * synth.frame_period_s();
    if (synth.synthesize(scene, path.state_at(t), t, codes, stats) != sim::SimStatus::kOk) return 1;
    checksum += codes[static_cast<std::size_t>(i) % codes.size()];
  }
  const auto t1 = std::chrono::steady_clock::now();
  const std::clock_t c1 = std::clock();
  const double wall_s = std::chrono::duration<double>(t1 - t0).count();
  // CPU time of this process: the figure for one core, whatever else runs on the machine
  const double s = static_cast<double>(c1 - c0) / CLOCKS_PER_SEC;
  std::printf(
      "sim_frames_per_cpu_s %.0f (%.1f us CPU per frame; wall %.0f frames/s; %ld frames of %u x %u, "
      "%u point scatterers, %u clutter cells, checksum %u)\n",
      static_cast<double>(frames) / s, 1e6 * s / static_cast<double>(frames), static_cast<double>(frames) / wall_s,
      frames, radar.chirps_per_frame, radar.samples_per_chirp, stats.point_scatterers, stats.clutter_cells, checksum);
  return 0;
}
