#pragma once
/// @file
/// Double-buffered hand-over of radar frames from the acquisition interrupt
/// (producer) to the application (consumer). One buffer is always being
/// filled; the other holds the latest complete frame, which the consumer
/// may hold (acquire ... release) for as long as it needs it.
///
/// When a frame completes:
/// - no frame waiting: it becomes the waiting frame, the other buffer fills next;
/// - a frame waiting but not held: the waiting (older) frame is dropped
///   (overrun), the new one waits, the old buffer fills next;
/// - the waiting frame is held: the new frame is dropped (overrun) and its
///   buffer is filled again.
/// Not thread-safe by itself: the owner calls it with interrupts masked on
/// the consumer side.

#include <cstddef>
#include <cstdint>
#include <span>

namespace radavoid::hal {

enum class FrameHandOver : std::uint8_t {
  kWaiting = 0,    ///< the new frame waits for the consumer
  kReplacedOlder,  ///< overrun: the older waiting frame was dropped, the new one waits
  kDroppedNew,     ///< overrun: the waiting frame is held, the new frame was dropped
};

class FrameBuffers {
 public:
  FrameBuffers() = default;
  FrameBuffers(std::span<std::uint16_t> a, std::span<std::uint16_t> b) noexcept : buffers_{a, b} {}

  /// Buffer the producer writes now.
  [[nodiscard]] std::span<std::uint16_t> fill_buffer() const noexcept { return buffers_[fill_]; }
  /// Producer: the fill buffer holds a complete frame. Overruns are counted.
  FrameHandOver complete() noexcept {
    const std::size_t other = 1U - fill_;
    if (!ready_) {
      ready_ = true;
      fill_ = other;
      return FrameHandOver::kWaiting;
    }
    ++overruns_;
    if (held_) return FrameHandOver::kDroppedNew;  // refill the same buffer
    fill_ = other;
    return FrameHandOver::kReplacedOlder;
  }
  /// Consumer: the waiting frame, or an empty span. It stays untouched until release().
  [[nodiscard]] std::span<const std::uint16_t> acquire() noexcept {
    if (!ready_) return {};
    held_ = true;
    return buffers_[1U - fill_];
  }
  void release() noexcept {
    if (!held_) return;
    held_ = false;
    ready_ = false;
  }
  [[nodiscard]] bool frame_waiting() const noexcept { return ready_; }
  [[nodiscard]] std::uint32_t overruns() const noexcept { return overruns_; }
  /// Drops any waiting frame (reconfiguration).
  void reset() noexcept {
    ready_ = false;
    held_ = false;
    fill_ = 0;
  }

 private:
  std::span<std::uint16_t> buffers_[2]{};
  std::size_t fill_ = 0;
  bool ready_ = false;
  bool held_ = false;
  std::uint32_t overruns_ = 0;
};

}  // namespace radavoid::hal
