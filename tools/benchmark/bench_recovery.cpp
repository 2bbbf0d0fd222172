// Recovery inside the frame loop on the emulated Cortex-M4F: what the
// application's main-loop turn costs when it finds a non-finite value in a
// stage's output and starts that stage afresh, and what the other
// re-initialisations inside the frame loop cost.
//
//  recovery_frame_16x64_<cfar>_step          the turn that takes the frame in
//                                            which the detections hold a NaN
//                                            (detect, the check, the detector's
//                                            recovery, track, no command, log),
//                                            CA- and OS-CFAR, default 16 x 64
//  recovery_normal_frame_16x64_<cfar>_step   the same scene's ordinary frame turn
//  recovery_frame_16x64_tracks_nan_step      NaN in the tracks (tracker started afresh)
//  recovery_frame_16x64_velocity_nan_step    NaN in the planner's velocity (planner afresh)
//  app_init_16x64_<cfar>                     Application::init() (start-up, and
//                                            the host link's `set` once the
//                                            stream has been wound down)
//  detector_reset_16x64, tracker_init, planner_init, planner_reset
//                                            the calls alone
//  gain_change_frame_16x64_step              a frame with one clipped code: the
//                                            AGC steps the gain down and the
//                                            front end is configured and started
//                                            again (here the QEMU ports' front
//                                            end: the board's SPI transfers and
//                                            settling waits are not included)
//
// The NaN comes from a StageTap (the hook the host's fault injection uses);
// the scene is static (three scatterers ahead of a hovering vehicle, fresh
// noise in every frame) so tracks are confirmed when the fault comes.
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#include "bench.hpp"
#include "common/physics.hpp"
#include "firmware/app/application.hpp"
#include "firmware/app/stage_checks.hpp"
#include "hal/emulated/emulated_clock.hpp"
#include "hal/emulated/emulated_radar_front_end.hpp"
#include "hal/emulated/ring_serial_port.hpp"
#include "rig/loopback_fc_port.hpp"
#include "rig/main_loop_rig.hpp"

namespace radavoid::bench {
namespace {

constexpr std::size_t kCodes = 16U * 64U * kNumAdcChannels;

/// Puts a NaN into one stage's output while armed (one frame at a time).
struct NanTap final : fw::StageTap {
  enum Stage : std::uint8_t { kNone, kDetections, kTracks, kVelocity } stage = kNone;
  void detections(dsp::DetectionList& out) noexcept override {
    if (stage != kDetections) return;
    if (out.count == 0) out.count = 1;
    out.items[0].range_m = std::numeric_limits<float>::quiet_NaN();
    stage = kNone;
  }
  void tracks(tracking::TrackList& out) noexcept override {
    if (stage != kTracks) return;
    if (out.count == 0) out.count = 1;
    out.items[0].vx_mps = std::numeric_limits<float>::quiet_NaN();
    stage = kNone;
  }
  void velocity(avoidance::VelocityCommand& out) noexcept override {
    if (stage != kVelocity) return;
    out.vy_mps = std::numeric_limits<float>::quiet_NaN();
    stage = kNone;
  }
};

std::array<std::uint16_t, kCodes> g_buffer_a;
std::array<std::uint16_t, kCodes> g_buffer_b;
std::array<std::uint16_t, kCodes> g_codes;
std::array<float, kCodes> g_signal;  // the static scene's codes around 0, before noise
hal::emulated::FedRadarFrontEnd g_radar(g_buffer_a, g_buffer_b);
rig::LoopbackFcPort g_fc;
rig::LoopbackFcSide g_fc_side;
hal::emulated::RingSerialPort<4096, 16> g_log;
hal::emulated::EmulatedClock g_clock;
NanTap g_tap;
fw::Application g_app(fw::AppPorts{g_radar, g_fc, &g_log, g_clock, nullptr, &g_tap});
rig::MainLoopRig g_loop(g_clock, g_app, g_fc_side);
std::array<std::uint8_t, 4096> g_drain;
std::uint32_t g_seed = 77U;
std::uint64_t g_t_us = 100'000U;

/// Point scatterers at rest in front of the radar (docs/interfaces.md's
/// convention, as bench_app.cpp): x_rx[n] = A exp(j (2 pi f_b n / fs +
/// 4 pi R / lambda + psi_rx)), psi_rx2 - psi_rx1 = 2 pi d sin(theta) / lambda.
void make_scene(const dsp::DetectorConfig& c) {
  struct Point {
    float range_m, bearing_rad, amplitude_lsb;
  };
  const Point points[] = {{4.6F, 0.0F, 150.0F}, {9.0F, -0.13F, 120.0F}, {13.8F, 0.18F, 80.0F}};
  const float lambda =
      kSpeedOfLight_mps / (static_cast<float>(c.start_frequency_hz) + 0.5F * static_cast<float>(c.bandwidth_hz));
  const float slope = static_cast<float>(c.bandwidth_hz) / (static_cast<float>(c.chirp_time_us) * 1e-6F);
  const std::uint32_t ns = c.samples_per_chirp;
  for (float& v : g_signal) v = 0.0F;
  for (const Point& p : points) {
    const float fb = 2.0F * p.range_m * slope / kSpeedOfLight_mps;
    const float dphi = 2.0F * kPi * fb / static_cast<float>(c.sample_rate_hz);
    for (std::uint32_t rx = 0; rx < 2U; ++rx) {
      float ph = std::fmod(4.0F * kPi * p.range_m / lambda, 2.0F * kPi);
      if (rx == 1U) ph += 2.0F * kPi * c.rx_spacing_m * std::sin(p.bearing_rad) / lambda;
      for (std::uint32_t m = 0; m < ns; ++m) {
        const float a = ph + dphi * static_cast<float>(m);
        for (std::uint32_t k = 0; k < c.chirps_per_frame; ++k) {
          float* chirp = &g_signal[k * 4U * ns + rx * 2U * ns];
          chirp[m] += p.amplitude_lsb * std::cos(a);
          chirp[ns + m] += p.amplitude_lsb * std::sin(a);
        }
      }
    }
  }
}

/// The scene plus uniform noise of +-4 LSB around mid-scale (not counted).
void make_frame() {
  for (std::size_t j = 0; j < kCodes; ++j) {
    g_seed = g_seed * 1664525U + 1013904223U;
    const float noise = static_cast<float>(static_cast<std::int32_t>(g_seed >> 29) - 4);
    const float v = std::fmin(4094.0F, std::fmax(1.0F, 2048.0F + g_signal[j] + noise));
    g_codes[j] = static_cast<std::uint16_t>(std::lround(v));
  }
}

/// One frame period; returns the instructions of the turn that takes the frame.
std::uint64_t frame_period() {
  g_loop.begin_turn(g_t_us);
  (void)g_radar.deliver(g_codes, g_t_us);
  std::uint64_t step = 0;
  for (std::uint32_t turn = 0; turn < 50U; ++turn) {
    if (turn > 0U) g_loop.begin_next_turn();
    const std::uint64_t t0 = hal::qemu_mps2::instructions_now();
    (void)g_loop.step();
    const std::uint64_t t1 = hal::qemu_mps2::instructions_now();
    if (turn == 0U) step = t1 - t0;
    (void)g_log.take_tx(g_drain);
  }
  g_t_us += 50'000U;
  return step;
}

/// Application::init() (every stage and the radar), as at start-up and when
/// the host link's `set` applies a configuration; its instructions in `instr`.
bool start(dsp::CfarKind cfar, std::uint64_t* instr = nullptr) {
  fw::config::FirmwareConfig config{};
  config.detector.cfar_kind = cfar;
  fw::config::ConfigError error;
  g_clock.set_us(g_t_us);
  const std::uint64_t t0 = hal::qemu_mps2::instructions_now();
  const fw::AppStatus st = g_app.init(config, error);
  const std::uint64_t t1 = hal::qemu_mps2::instructions_now();
  if (instr != nullptr) *instr = t1 - t0;
  if (st != fw::AppStatus::kOk) return false;
  make_scene(g_app.config().detector);
  return true;
}

/// Normal frames between faults, and faults measured per configuration.
constexpr std::uint32_t kWarmup = 30;
constexpr std::uint32_t kBetween = 10;
constexpr std::uint32_t kFaults = 3;

/// Mean turn of the frames in which `stage` holds a NaN (kFaults of them,
/// kBetween normal frames apart); `normal` gets the mean of the normal
/// frames just before each fault.
std::uint64_t recovery_step(NanTap::Stage stage, std::uint64_t& normal) {
  std::uint64_t sum = 0;
  std::uint64_t normal_sum = 0;
  const std::uint32_t nonfinite_before = g_app.health().nonfinite_outputs;
  for (std::uint32_t f = 0; f < kFaults; ++f) {
    for (std::uint32_t k = 0; k < kBetween; ++k) {
      make_frame();
      const std::uint64_t s = frame_period();
      if (k == kBetween - 1U) normal_sum += s;
    }
    make_frame();
    g_tap.stage = stage;
    sum += frame_period();
  }
  normal = normal_sum / kFaults;
  // Every fault found (else the figure would be an ordinary frame's).
  return g_app.health().nonfinite_outputs - nonfinite_before == kFaults ? sum / kFaults : 0U;
}

void bench_cfar(dsp::CfarKind cfar, const char* recovery_name, const char* normal_name, const char* init_name) {
  std::uint64_t init_instr = 0;
  if (!start(cfar, &init_instr)) {
    report(recovery_name, 0, "instr (init failed)");
    return;
  }
  report(init_name, init_instr, "instr");
  for (std::uint32_t f = 0; f < kWarmup; ++f) {
    make_frame();
    (void)frame_period();
  }
  std::uint64_t normal = 0;
  const std::uint64_t recovery = recovery_step(NanTap::kDetections, normal);
  report(recovery_name, recovery, "instr");
  report(normal_name, normal, "instr");
}

}  // namespace

void run_recovery_benchmarks() noexcept {
  bench_cfar(dsp::CfarKind::kCellAveraging, "recovery_frame_16x64_ca_step", "recovery_normal_frame_16x64_ca_step",
             "app_init_16x64_ca");
  bench_cfar(dsp::CfarKind::kOrderedStatistic, "recovery_frame_16x64_os_step", "recovery_normal_frame_16x64_os_step",
             "app_init_16x64_os");

  // The later stages (default configuration, CA-CFAR).
  if (!start(dsp::CfarKind::kCellAveraging)) return;
  for (std::uint32_t f = 0; f < kWarmup; ++f) {
    make_frame();
    (void)frame_period();
  }
  std::uint64_t normal = 0;
  report("recovery_frame_16x64_tracks_nan_step", recovery_step(NanTap::kTracks, normal), "instr");
  report("recovery_frame_16x64_velocity_nan_step", recovery_step(NanTap::kVelocity, normal), "instr");

  // A frame with one clipped code: the AGC steps the gain down (a new
  // RadarConfig for the front end), the frame itself is still accepted.
  {
    std::uint64_t step = 0;
    for (std::uint32_t f = 0; f < 4U && step == 0U; ++f) {
      const std::uint32_t before = g_app.health().gain_changes;
      make_frame();
      g_codes[100] = 4095U;
      const std::uint64_t s = frame_period();
      if (g_app.health().gain_changes != before) step = s;
    }
    report("gain_change_frame_16x64_step", step, step != 0U ? "instr" : "instr (no gain change)");
  }

  // The calls alone.
  const fw::config::FirmwareConfig derived = g_app.config();
  static std::array<std::uint32_t, dsp::kMaxDetectorSampleWords> samples{};
  static std::array<float, dsp::kMaxDetectorCells> cells{};
  static dsp::Detector detector;
  if (detector.init(derived.detector, {samples, cells}) == dsp::DetectorStatus::kOk) {
    report("detector_reset_16x64", instructions_per_call([&] { detector.reset(); }, 1000), "instr");
  }
  static tracking::Tracker tracker;
  report("tracker_init", instructions_per_call([&] { (void)tracker.init(derived.tracker); }, 20), "instr");
  static avoidance::Planner planner;
  report("planner_init", instructions_per_call([&] { (void)planner.init(derived.planner); }, 20), "instr");
  report("planner_reset", instructions_per_call([&] { planner.reset(); }, 100), "instr");
}

}  // namespace radavoid::bench
