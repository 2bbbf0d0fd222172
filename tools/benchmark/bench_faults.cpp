// Reliability checks of the application (firmware/app/stage_checks.hpp): what
// they add per frame on the Cortex-M4F.
#include <array>
#include <cstdint>

#include "bench.hpp"
#include "firmware/app/stage_checks.hpp"

namespace radavoid::bench {
namespace {

// 16 chirps x 64 samples x 4 channels, as the default frame.
constexpr std::size_t kChirps = 16;
constexpr std::size_t kSamples = 64;
std::array<std::uint16_t, kChirps * kSamples * kNumAdcChannels> g_codes{};

}  // namespace

void run_faults_benchmarks() noexcept {
  // Noise around mid-scale (a live receiver): every channel moves at once.
  std::uint32_t x = 12345U;
  for (auto& c : g_codes) {
    x = x * 1664525U + 1013904223U;
    c = static_cast<std::uint16_t>(2046U + (x >> 30U));
  }
  hal::RawFrame frame;
  frame.codes = g_codes;
  frame.chirps_per_frame = kChirps;
  frame.samples_per_chirp = kSamples;
  volatile int stuck = 0;
  report("stuck_channel_check_16x64_live", instructions_per_call([&] { stuck = fw::stuck_adc_channel(frame); }, 1000),
         "instr");
  // The last channel stuck: the worst case, one pass over its 1 024 codes.
  for (std::size_t c = 0; c < kChirps; ++c) {
    for (std::size_t k = 0; k < kSamples; ++k) g_codes[(c * kNumAdcChannels + 3U) * kSamples + k] = 2048U;
  }
  report("stuck_channel_check_16x64_stuck", instructions_per_call([&] { stuck = fw::stuck_adc_channel(frame); }, 100),
         "instr");

  static dsp::DetectionList detections;
  detections.count = static_cast<std::uint8_t>(kMaxDetections);
  static tracking::TrackList tracks;
  tracks.count = static_cast<std::uint8_t>(kMaxTracks);
  volatile bool ok = true;
  report("finite_checks_full_lists",
         instructions_per_call([&] { ok = fw::all_finite(detections) && fw::all_finite(tracks); }, 100), "instr");
  (void)stuck;
  (void)ok;
}

}  // namespace radavoid::bench
