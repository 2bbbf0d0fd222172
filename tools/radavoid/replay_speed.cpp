// Frames per CPU-second of `radavoid replay` on one host core (issue 8's speed
// target: 5 000 frames/s for 16 x 64 frames through the whole pipeline). The
// frames are made first by the scene simulator (two poles and the floor, the
// vehicle flying toward them) and kept in memory; then run_replay() takes
// them through the firmware's application (detection, tracking, avoidance,
// command shaping, the MSP link) with the FC model answering, in 1 ms
// main-loop turns, exactly as `radavoid replay` does. Reading a recording
// file is not included (see --files for writing the CSV files).
// Usage: radavoid_replay_speed [frames] [--files DIR]
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <vector>

#include "replay.hpp"
#include "sim/if_synthesizer.hpp"

namespace {

using namespace radavoid;

// The same few hundred frames over and over.
class MemorySource final : public tools::FrameSource {
 public:
  MemorySource(const std::vector<std::vector<std::uint16_t>>& frames, long count) : frames_(frames), count_(count) {}
  int next(std::vector<std::uint16_t>& codes, std::uint16_t& chirps, std::uint16_t& samples, std::uint64_t&,
           bool& has_time) override {
    if (given_ >= count_) return 0;
    codes = frames_[static_cast<std::size_t>(given_) % frames_.size()];
    chirps = 16;
    samples = 64;
    has_time = false;
    ++given_;
    return 1;
  }

 private:
  const std::vector<std::vector<std::uint16_t>>& frames_;
  long count_;
  long given_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  long frames = 4000;
  std::string files;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--files" && i + 1 < argc) {
      files = argv[++i];
    } else {
      char* end = nullptr;
      frames = std::strtol(argv[i], &end, 10);
      if (end == argv[i] || *end != '\0' || frames <= 0 || frames > 10'000'000) {
        std::fprintf(stderr, "radavoid_replay_speed: expected a frame count 1..10000000 or --files DIR, not '%s'\n",
                     argv[i]);
        return 2;
      }
    }
  }
  const hal::RadarConfig radar{};
  sim::IfSynthesizer synth;
  if (synth.configure(radar, sim::SimParams{}, 1) != sim::SimStatus::kOk) return 1;
  sim::Scene scene;
  scene.poles.push_back({0.0, 0.0, 0.25, 2.0, 1.0, 0.0, 0.0});
  scene.poles.push_back({1.5, -0.6, 0.25, 2.0, 1.0, 0.0, 0.0});
  const sim::Trajectory path({{-4.0, 0.0, 1.0}, {4.0, 0.0, 1.0}}, 0.8);
  std::vector<std::vector<std::uint16_t>> recording(200, std::vector<std::uint16_t>(hal::frame_code_count(radar)));
  for (std::size_t i = 0; i < recording.size(); ++i) {
    const double t = static_cast<double>(i) * synth.frame_period_s();
    sim::FrameStats stats{};
    if (synth.synthesize(scene, path.state_at(t), t, recording[i], stats) != sim::SimStatus::kOk) return 1;
  }
  MemorySource source(recording, frames);
  tools::ReplayOptions options;
  options.out_dir = files;
  options.fc = tools::FcAnswer::kInav;
  options.input_name = "memory";
  tools::ReplayResult result;
  std::string error;
  if (tools::run_replay(source, fw::config::FirmwareConfig{}, options, result, error) != 0) {
    std::fprintf(stderr, "radavoid_replay_speed: %s\n", error.c_str());
    return 1;
  }
  std::printf("replay_frames_per_cpu_s %.0f (%.1f us CPU per frame; %llu frames of 16 x 64, %u commands, %s)\n",
              static_cast<double>(result.frames) / result.cpu_s,
              1e6 * result.cpu_s / static_cast<double>(result.frames), static_cast<unsigned long long>(result.frames),
              result.commands, files.empty() ? "no output files" : "CSV files and msp.bin written");
  return 0;
}
