#pragma once
/// @file
/// A heap-free radar front end that is fed whole frames by its owner (the
/// QEMU images: frames read over semihosting or synthesised on the target),
/// with the board's acquisition semantics: double buffering, the held frame
/// is never overwritten, an undelivered frame that is replaced counts as an
/// overrun. The two frame buffers belong to the caller (sized for the largest
/// geometry it will configure), so the class itself holds no frame memory.
/// Same behaviour as hal::emulated::EmulatedRadarFrontEnd.

#include <cstdint>
#include <span>

#include "hal/radar_front_end.hpp"

namespace radavoid::hal::qemu_mps2 {

class FedRadarFrontEnd final : public RadarFrontEnd {
 public:
  /// `buffer_a` and `buffer_b`: the caller's frame buffers (same size; they
  /// bound the frame geometry configure() accepts).
  FedRadarFrontEnd(std::span<std::uint16_t> buffer_a, std::span<std::uint16_t> buffer_b) noexcept;

  /// kInvalidConfig when `config` breaks hal::validate() or its frame does not
  /// fit the buffers (the previous configuration stays).
  RadarStatus configure(const RadarConfig& config) noexcept override;
  RadarStatus start() noexcept override;
  void stop() noexcept override;
  RadarStatus acquire_frame(RawFrame& out) noexcept override;
  void release_frame() noexcept override;
  void set_frame_ready_callback(FrameReadyCallback callback, void* context) noexcept override;
  [[nodiscard]] RadarHealth health() const noexcept override { return health_; }

  // --- producer side ---
  [[nodiscard]] const RadarConfig& config() const noexcept { return config_; }
  [[nodiscard]] bool running() const noexcept { return running_; }
  /// Hands in one frame of frame_code_count(config()) codes taken at
  /// `timestamp_us`. kNotConfigured when not running; kInvalidConfig when
  /// the size does not match or a code exceeds 12 bits (nothing delivered).
  RadarStatus deliver(std::span<const std::uint16_t> codes, std::uint64_t timestamp_us) noexcept;

 private:
  std::span<std::uint16_t> buffers_[2];
  RadarConfig config_{};
  RadarHealth health_{};
  FrameReadyCallback callback_ = nullptr;
  void* callback_context_ = nullptr;
  std::uint64_t ready_timestamp_us_ = 0;
  std::uint32_t next_sequence_ = 0;
  std::uint32_t ready_sequence_ = 0;
  std::uint8_t fill_index_ = 0;  ///< buffer the producer writes next
  std::uint8_t held_index_ = 0;
  bool configured_ = false;
  bool running_ = false;
  bool ready_ = false;  ///< a complete frame waits in buffers_[1 - fill_index_]
  bool held_ = false;   ///< the firmware holds buffers_[held_index_]
};

}  // namespace radavoid::hal::qemu_mps2
