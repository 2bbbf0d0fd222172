// The application's own fault checks (firmware/app/stage_checks.hpp) on the
// emulated Cortex-M4F: with the target's flags a NaN or an infinity must
// still be seen (no finite-math assumption), and a stuck ADC channel found.
#include <cmath>

#include <array>
#include <cstdint>

#include "firmware/app/stage_checks.hpp"
#include "qtest.hpp"

namespace {
using namespace radavoid;

// 2 chirps x 4 samples x 4 channels; every channel moves unless made constant.
std::array<std::uint16_t, 2 * 4 * 4> codes{};

hal::RawFrame frame_of_codes() {
  hal::RawFrame f;
  f.codes = codes;
  f.chirps_per_frame = 2;
  f.samples_per_chirp = 4;
  return f;
}

void stuck_channel_found() {
  for (std::size_t i = 0; i < codes.size(); ++i) codes[i] = static_cast<std::uint16_t>(2000U + i);
  QCHECK(fw::stuck_adc_channel(frame_of_codes()) == fw::kNoStuckChannel);
  // RX2 Q (channel 3) constant in both chirps: its blocks start at 12 and 28.
  for (std::size_t c = 0; c < 2; ++c) {
    for (std::size_t k = 0; k < 4; ++k) codes[c * 16U + 12U + k] = 1234U;
  }
  QCHECK(fw::stuck_adc_channel(frame_of_codes()) == 3);
  codes[28] = 1235U;  // one sample of the second chirp differs: not stuck
  QCHECK(fw::stuck_adc_channel(frame_of_codes()) == fw::kNoStuckChannel);
}

volatile float g_zero = 0.0F;  // keeps the compiler from folding the NaN away

void nonfinite_seen() {
  const float nan = g_zero / g_zero;
  const float inf = 1.0F / g_zero;
  dsp::DetectionList d;
  d.count = 2;
  d.items[1].range_m = 3.0F;
  QCHECK(fw::all_finite(d));
  d.items[1].snr_db = nan;
  QCHECK(!fw::all_finite(d));
  tracking::TrackList t;
  t.count = 1;
  QCHECK(fw::all_finite(t));
  t.items[0].vel_cov_m2ps2[1][0] = inf;
  QCHECK(!fw::all_finite(t));
  avoidance::VelocityCommand v;
  v.min_ttc_s = inf;  // "no collision" is allowed
  QCHECK(fw::all_finite(v));
  v.vy_mps = nan;
  QCHECK(!fw::all_finite(v));
  avoidance::StickCommand s;
  QCHECK(fw::all_finite(s));
  s.yaw_rate_cmd_dps = -inf;
  QCHECK(!fw::all_finite(s));
}

}  // namespace

extern "C" int app_main() {
  stuck_channel_found();
  nonfinite_seen();
  radavoid::qtest::finish();
}
