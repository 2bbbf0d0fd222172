#pragma once
/// @file
/// The emulated radar front end, one class for the host and the emulated
/// Cortex-M4F (QEMU images): whoever produces frames (the scene simulator, a
/// recording reader, a test, frames read over semihosting) hands them in with
/// deliver(); the firmware takes them with acquire_frame() exactly as on the
/// board: double buffering, the held frame is never overwritten, an
/// undelivered frame that is replaced counts as an overrun, wrong sizes and
/// codes above 12 bits are refused.
///
/// Buffers: the logic (FedRadarFrontEndBase) works on two frame buffers given
/// as std::span (same size; they bound the geometry configure() accepts) and
/// needs no heap. Two final classes choose where they live:
/// - FedRadarFrontEnd: the owner's buffers (the QEMU images and the benchmark
///   pass buffers sized for the geometry they run);
/// - EmulatedRadarFrontEnd: the host convenience, its own std::array storage
///   of kMaxFrameCodes x 2 (any valid geometry), as the host's tests, tools
///   and simulator use it.
/// (Two final classes rather than one derived from the other: the interface
/// has no virtual destructor, which would pull operator delete into the
/// heap-free images.)
///
/// Fault injection (host tests, the soak run; available on the target too):
/// set_faults() makes the front end lose frames, overrun them, show a stuck
/// or a saturated ADC channel; inject_chip_reset() makes the chips "silently
/// reset" as a supply glitch would. Each knob acts on what the firmware sees
/// through the HAL interface, exactly where the board's acquisition would
/// show it.

#include <array>
#include <cstdint>
#include <span>

#include "common/capacities.hpp"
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

/// The front end's logic on two frame buffers (see the file comment); used
/// through FedRadarFrontEnd or EmulatedRadarFrontEnd.
class FedRadarFrontEndBase : public RadarFrontEnd {
 public:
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
  /// The configuration the firmware asked for (what a producer must make).
  [[nodiscard]] const RadarConfig& config() const noexcept { return config_; }
  [[nodiscard]] bool running() const noexcept { return running_; }
  /// Hands in one frame of frame_code_count(config()) codes taken at
  /// `timestamp_us`. kNotConfigured when not running, kInvalidConfig when the
  /// size does not match or a code exceeds 12 bits (nothing is delivered
  /// then). When the firmware still holds an older undelivered frame it is
  /// overwritten and an overrun counted.
  RadarStatus deliver(std::span<const std::uint16_t> codes, std::uint64_t timestamp_us) noexcept;

  // --- fault injection ---
  void set_faults(const RadarFaults& faults) noexcept;
  [[nodiscard]] const RadarFaults& faults() const noexcept { return faults_; }
  /// The chips silently reset (their registers back to power-on values): the
  /// next acquire_frame() reports kChipFault (the read-back mismatch, counted
  /// in health().chip_faults) and no frame is produced until configure()
  /// programs the chips again.
  void inject_chip_reset() noexcept;
  /// True between inject_chip_reset() and the next configure().
  [[nodiscard]] bool chip_reset() const noexcept { return chip_reset_; }

 protected:
  /// `buffer_a` and `buffer_b` must outlive the front end; configure()
  /// accepts only frames that fit both.
  constexpr FedRadarFrontEndBase(std::span<std::uint16_t> buffer_a, std::span<std::uint16_t> buffer_b) noexcept
      : buffers_{buffer_a, buffer_b} {}
  ~FedRadarFrontEndBase() = default;

 private:
  // The faults' effects (emulated_radar_front_end.cpp).
  /// deliver(): true when the frame never completes (dropped, chips reset).
  bool fault_loses_frame() noexcept;
  /// deliver(): what the faults do to the codes of a completed frame.
  void fault_corrupt(std::span<std::uint16_t> frame) const noexcept;
  /// acquire_frame(): kChipFault or kOverrun when a fault decides the
  /// outcome, kOk when it leaves it to the normal path.
  RadarStatus fault_acquire() noexcept;

  std::span<std::uint16_t> buffers_[2];
  RadarConfig config_{};
  RadarHealth health_{};
  FrameReadyCallback callback_ = nullptr;
  void* callback_context_ = nullptr;
  std::uint64_t ready_timestamp_us_ = 0;
  std::uint32_t next_sequence_ = 0;
  std::uint32_t ready_sequence_ = 0;
  RadarFaults faults_{};
  std::uint8_t fill_index_ = 0;  ///< buffer the producer writes next
  std::uint8_t held_index_ = 0;
  bool chip_reset_ = false;          ///< the chips lost their programming
  bool chip_fault_pending_ = false;  ///< the read-back mismatch not yet reported
  bool configured_ = false;
  bool running_ = false;
  bool ready_ = false;  ///< a complete frame waits in buffers_[1 - fill_index_]
  bool held_ = false;   ///< the firmware holds buffers_[held_index_]
};

/// The front end on its owner's two frame buffers (same size, outliving it).
class FedRadarFrontEnd final : public FedRadarFrontEndBase {
 public:
  /// constexpr: a front end on static buffers needs no start-up code.
  constexpr FedRadarFrontEnd(std::span<std::uint16_t> buffer_a, std::span<std::uint16_t> buffer_b) noexcept
      : FedRadarFrontEndBase(buffer_a, buffer_b) {}
};

namespace detail {
/// The storage of EmulatedRadarFrontEnd, a base so that it exists before the
/// FedRadarFrontEndBase base is given spans of it.
struct FrameBufferPair {
  std::array<std::array<std::uint16_t, kMaxFrameCodes>, 2> frame_buffers{};
};
}  // namespace detail

/// The host convenience: the front end with its own buffers for the largest
/// frame (kMaxFrameCodes codes each, 256 KiB in all).
class EmulatedRadarFrontEnd final : private detail::FrameBufferPair, public FedRadarFrontEndBase {
 public:
  EmulatedRadarFrontEnd() noexcept : FedRadarFrontEndBase(frame_buffers[0], frame_buffers[1]) {}
};

}  // namespace radavoid::hal::emulated
