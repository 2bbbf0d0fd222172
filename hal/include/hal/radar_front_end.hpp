#pragma once
/// @file
/// The radar front end: BGT24MTR12 + LMX2491 ramp PLL + PGA112 + the ADC
/// acquisition on the board; a frame source on the host. It delivers whole
/// frames of raw 12-bit ADC codes.
///
/// Frame layout (the same as the Infineon host library's dumps): chirp-major;
/// within a chirp four blocks of `samples_per_chirp` codes,
/// [RX1 I][RX1 Q][RX2 I][RX2 Q]. Codes are 0..4095, biased at mid-scale.

#include <cstddef>
#include <cstdint>
#include <span>

#include "common/capacities.hpp"

namespace radavoid::hal {

/// Largest ADC code (12 bit).
inline constexpr std::uint16_t kAdcMaxCode = 4095;

/// What the front end is asked to do. Units in the names; each field's key
/// name, range and meaning: kRadarKeys (hal/radar_config_keys.hpp), checked
/// with the rules joining fields by `validate()` and again by every
/// implementation's `configure()`.
struct RadarConfig {
  std::uint16_t chirps_per_frame = 16;                   ///< power of two
  std::uint16_t samples_per_chirp = 64;                  ///< power of two, (N - 1) / fs <= chirp time
  std::uint32_t sample_rate_hz = 213333;                 ///< ADC rate during the up-chirp
  std::uint32_t chirp_time_us = 300;                     ///< up-chirp duration
  std::uint32_t chirp_repetition_us = 500;               ///< chirp start to chirp start (PRT), >= chirp time + 200 us
  std::uint32_t frame_period_ms = 50;                    ///< frame start to frame start, holds chirps x PRT
  std::uint64_t start_frequency_hz = 24'025'000'000ULL;  ///< ramp start
  std::uint32_t bandwidth_hz = 200'000'000;              ///< ramp span, end <= 24.225 GHz
  std::uint8_t pga_gain_code = 4;                        ///< PGA112 gain code 0..7 = x1..x128
  bool tx_enabled = true;                                ///< power amplifier on
};

enum class [[nodiscard]] RadarStatus : std::uint8_t{
    kOk = 0,
    kInvalidConfig,  ///< a RadarConfig field is outside its range (nothing was changed)
    kNotConfigured,  ///< start() before a successful configure()
    kNoFrame,        ///< no complete frame is waiting
    kChipFault,      ///< a chip failed its read-back check (silent reset)
    kOverrun,        ///< a frame was overwritten before it was released
};

/// Checks a configuration against the limits of the hardware and of the
/// firmware's capacities. Pure function; used by every implementation.
[[nodiscard]] RadarStatus validate(const RadarConfig& config) noexcept;

/// The first rule `config` breaks, as a static sentence naming the keys
/// involved, or nullptr when it is valid.
[[nodiscard]] const char* radar_config_problem(const RadarConfig& config) noexcept;

/// Number of ADC codes in one frame of this geometry.
[[nodiscard]] constexpr std::size_t frame_code_count(const RadarConfig& config) noexcept {
  return static_cast<std::size_t>(config.chirps_per_frame) * config.samples_per_chirp * kNumAdcChannels;
}

/// A complete frame, valid until `release_frame()`.
struct RawFrame {
  std::span<const std::uint16_t> codes;  ///< frame_code_count() codes, layout above
  std::uint16_t chirps_per_frame = 0;
  std::uint16_t samples_per_chirp = 0;
  std::uint32_t sequence = 0;      ///< frame counter since start(), wraps
  std::uint64_t timestamp_us = 0;  ///< monotonic time of the frame's first chirp
};

/// Counters every implementation keeps (never reset while running).
struct RadarHealth {
  std::uint32_t frames_delivered = 0;
  std::uint32_t overruns = 0;     ///< frames lost because the previous one was still held
  std::uint32_t chip_faults = 0;  ///< read-back mismatches
};

/// Called when a frame becomes ready: from the frame interrupt on the board,
/// from the producer's thread of control on the host. Must be short.
using FrameReadyCallback = void (*)(void* context) noexcept;

class RadarFrontEnd {
 public:
  RadarFrontEnd() = default;
  RadarFrontEnd(const RadarFrontEnd&) = delete;
  RadarFrontEnd& operator=(const RadarFrontEnd&) = delete;

  /// Programs the chips for `config`; stops acquisition first. On an error
  /// the previous configuration stays in force.
  virtual RadarStatus configure(const RadarConfig& config) noexcept = 0;
  virtual RadarStatus start() noexcept = 0;
  virtual void stop() noexcept = 0;
  /// Non-blocking: the oldest complete frame, or kNoFrame. The frame stays
  /// valid (and its buffer is not refilled) until release_frame().
  virtual RadarStatus acquire_frame(RawFrame& out) noexcept = 0;
  virtual void release_frame() noexcept = 0;
  virtual void set_frame_ready_callback(FrameReadyCallback callback, void* context) noexcept = 0;
  [[nodiscard]] virtual RadarHealth health() const noexcept = 0;

 protected:
  ~RadarFrontEnd() = default;
};

}  // namespace radavoid::hal
