#pragma once
/// @file
/// Emulated radar front end: whoever produces frames on the host (the scene
/// simulator, a recording reader, a test) hands them in with deliver(); the
/// firmware takes them with acquire_frame() exactly as on the board, including
/// double buffering and overrun accounting.
///
/// Fault injection (host tests, the soak run): set_faults() makes the front
/// end lose frames, overrun them, show a stuck or a saturated ADC channel;
/// inject_chip_reset() makes the chips "silently reset" as a supply glitch
/// would. Each knob acts on what the firmware sees through the HAL interface,
/// exactly where the board's acquisition would show it.

#include <array>
#include <cstdint>
#include <span>

#include "hal/radar_front_end.hpp"

namespace radavoid::hal::emulated {

/// Faults the emulated front end shows until they are cleared (set_faults({})).
struct RadarFaults {
  /// Missing frames: the next `drop_frames` frames handed to deliver() never
  /// complete (no ramp, lost trigger): nothing reaches the firmware.
  std::uint32_t drop_frames = 0;
  /// DMA overrun: the next `overrun_frames` frames are overwritten while the
  /// firmware takes them; acquire_frame() reports kOverrun for each (counted
  /// in health().overruns) and hands out no codes.
  std::uint32_t overrun_frames = 0;
  /// A stuck ADC channel: 0..3 = RX1 I, RX1 Q, RX2 I, RX2 Q reads
  /// `stuck_code` in every sample of every chirp; -1 = none.
  std::int8_t stuck_channel = -1;
  std::uint16_t stuck_code = 2048;
  /// A saturated ADC (IF amplifier overdriven): every code is driven to the
  /// rail on its side of mid-scale (0 or 4095).
  bool saturated = false;
};

class EmulatedRadarFrontEnd final : public RadarFrontEnd {
 public:
  RadarStatus configure(const RadarConfig& config) noexcept override;
  RadarStatus start() noexcept override;
  void stop() noexcept override;
  RadarStatus acquire_frame(RawFrame& out) noexcept override;
  void release_frame() noexcept override;
  void set_frame_ready_callback(FrameReadyCallback callback, void* context) noexcept override;
  [[nodiscard]] RadarHealth health() const noexcept override { return health_; }

  // --- producer side (host only) ---
  /// The configuration the firmware asked for (what a producer must make).
  [[nodiscard]] const RadarConfig& config() const noexcept { return config_; }
  [[nodiscard]] bool running() const noexcept { return running_; }
  /// Hands in one frame of frame_code_count(config()) codes. kNotConfigured
  /// when not running, kInvalidConfig when the size does not match or a code
  /// exceeds 12 bits (nothing is delivered then). When the firmware still
  /// holds an older undelivered frame it is overwritten and an overrun counted.
  RadarStatus deliver(std::span<const std::uint16_t> codes, std::uint64_t timestamp_us) noexcept;

  // --- fault injection (host only) ---
  void set_faults(const RadarFaults& faults) noexcept { faults_ = faults; }
  [[nodiscard]] const RadarFaults& faults() const noexcept { return faults_; }
  /// The chips silently reset (their registers back to power-on values): the
  /// next acquire_frame() reports kChipFault (the read-back mismatch, counted
  /// in health().chip_faults) and no frame is produced until configure()
  /// programs the chips again.
  void inject_chip_reset() noexcept;
  /// True between inject_chip_reset() and the next configure().
  [[nodiscard]] bool chip_reset() const noexcept { return chip_reset_; }

 private:
  std::array<std::array<std::uint16_t, kMaxFrameCodes>, 2> buffers_{};
  RadarConfig config_{};
  RadarHealth health_{};
  FrameReadyCallback callback_ = nullptr;
  void* callback_context_ = nullptr;
  std::uint64_t ready_timestamp_us_ = 0;
  std::uint32_t next_sequence_ = 0;
  std::uint32_t ready_sequence_ = 0;
  std::uint8_t fill_index_ = 0;  ///< buffer the producer writes next
  RadarFaults faults_{};
  bool chip_reset_ = false;          ///< the chips lost their programming
  bool chip_fault_pending_ = false;  ///< the read-back mismatch not yet reported
  bool configured_ = false;
  bool running_ = false;
  bool ready_ = false;           ///< a complete frame waits in buffers_[1 - fill_index_]
  bool held_ = false;            ///< the firmware holds buffers_[held_index_]
  std::uint8_t held_index_ = 0;
};

}  // namespace radavoid::hal::emulated
