#pragma once
/// @file
/// A clock its owner sets (heap-free; the host and the QEMU images): tests,
/// the simulator and the images that run the application on recorded or
/// synthesised input decide what time it is, so a run is the same on every
/// machine and at any emulation speed.

#include <cstdint>

#include "hal/clock.hpp"

namespace radavoid::hal::emulated {

class EmulatedClock final : public Clock {
 public:
  [[nodiscard]] std::uint64_t now_us() const noexcept override { return now_us_; }
  /// Moves time forward; time never goes back (a smaller value is ignored).
  void set_us(std::uint64_t t_us) noexcept {
    if (t_us > now_us_) now_us_ = t_us;
  }
  void advance_us(std::uint64_t dt_us) noexcept { now_us_ += dt_us; }

 private:
  std::uint64_t now_us_ = 0;
};

}  // namespace radavoid::hal::emulated
