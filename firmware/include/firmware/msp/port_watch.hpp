#pragma once
/// @file
/// The FC port's progress: stalled when bytes are queued and none has left
/// for kTxStallUs, moving again once everything queued has left. It watches
/// SerialPort::tx_free(): the largest value seen is the empty queue, a rise
/// is a byte gone.

#include <cstddef>
#include <cstdint>

#include "firmware/msp/link_types.hpp"

namespace radavoid::fw::msp {

enum class PortEvent : std::uint8_t {
  kNone = 0,
  kStalled,  ///< the port just stalled (counted once per stall)
  kMoving,   ///< the stalled port has sent everything queued
};

class PortWatch {
 public:
  /// Starts watching: `tx_free` is the port's tx_free() now, taken as the empty queue.
  void reset(std::size_t tx_free, std::uint64_t now_us) noexcept {
    tx_free_max_ = tx_free;
    tx_free_last_ = tx_free;
    progress_us_ = now_us;
    stalled_ = false;
  }
  /// Once per turn with the port's tx_free().
  PortEvent check(std::size_t tx_free, std::uint64_t now_us) noexcept {
    if (tx_free > tx_free_max_) tx_free_max_ = tx_free;
    const bool empty = tx_free >= tx_free_max_;
    if (empty || tx_free > tx_free_last_) progress_us_ = now_us;  // a byte left
    tx_free_last_ = tx_free;
    if (!stalled_) {
      if (!empty && now_us - progress_us_ > kTxStallUs) {
        stalled_ = true;
        return PortEvent::kStalled;
      }
      return PortEvent::kNone;
    }
    if (!empty) return PortEvent::kNone;
    // Moving again, and everything queued before the stall has left.
    stalled_ = false;
    return PortEvent::kMoving;
  }
  /// The link wrote a frame; `tx_free` is tx_free() after it (our own write is not a stall).
  void wrote(std::size_t tx_free) noexcept { tx_free_last_ = tx_free; }

  [[nodiscard]] bool stalled() const noexcept { return stalled_; }

 private:
  std::size_t tx_free_max_ = 0;    // the largest tx_free() seen: the empty queue
  std::size_t tx_free_last_ = 0;   // tx_free() after the last check or write
  std::uint64_t progress_us_ = 0;  // last time a byte left (or the queue was empty)
  bool stalled_ = false;
};

}  // namespace radavoid::fw::msp
