#pragma once
/// @file
/// The closed-loop rig: one 1 ms main-loop turn of fw::Application on the
/// emulated HAL, in the one order every closed loop uses (`radavoid sim`, the
/// soak, replay, the app tests, the QEMU benchmarks):
///   1. the clock is set to the turn's time;
///   2. the FC side of the wire advances to it (FcSide: the FC model, a
///      session's recorded bytes, a loopback FC, a real link);
///   3. the caller hands in what arrives in this turn: a radar frame when one
///      is due (FrameSchedule), a fault, bytes on another port;
///   4. the firmware's turn, Application::step().
/// begin_turn() is 1 and 2, step() is 4; turn() all but 3. The rig owns
/// nothing: the caller keeps the application, its ports and the clock (on the
/// QEMU images as statics, on the host where it likes). Heap-free.
#include <cstdint>

#include "firmware/app/application.hpp"
#include "hal/emulated/emulated_clock.hpp"
#include "rig/fc_side.hpp"

namespace radavoid::rig {

/// The main loop's period on the emulated clock.
inline constexpr std::uint64_t kTurnUs = 1000;

/// Radar frames every period: one is due at the first turn at or after each
/// due time (the first at first_us).
class FrameSchedule {
 public:
  constexpr FrameSchedule(std::uint64_t first_us, std::uint64_t period_us) noexcept
      : next_us_(first_us), period_us_(period_us) {}
  /// True once per period, at the first turn at or after the due time; the
  /// next frame is then due one period later.
  bool due(std::uint64_t now_us) noexcept {
    if (now_us < next_us_) return false;
    next_us_ += period_us_;
    return true;
  }
  [[nodiscard]] std::uint64_t next_us() const noexcept { return next_us_; }

 private:
  std::uint64_t next_us_;
  std::uint64_t period_us_;
};

class MainLoopRig {
 public:
  /// app must have been constructed on clock (its AppPorts) and with the port
  /// fc answers on.
  MainLoopRig(hal::emulated::EmulatedClock& clock, fw::Application& app, FcSide& fc) noexcept
      : clock_(clock), app_(app), fc_(fc) {}
  MainLoopRig(const MainLoopRig&) = delete;
  MainLoopRig& operator=(const MainLoopRig&) = delete;

  /// Steps 1 and 2 of a turn at t_us (later than the last turn).
  void begin_turn(std::uint64_t t_us) noexcept {
    clock_.set_us(t_us);
    fc_.advance_to(t_us);
  }
  /// begin_turn() one kTurnUs after the clock's time.
  void begin_next_turn() noexcept { begin_turn(clock_.now_us() + kTurnUs); }
  /// Step 4: the firmware's main-loop turn; true when it processed a frame
  /// (then see app().last()).
  bool step() noexcept { return app_.step(); }
  /// A turn at t_us with nothing handed in.
  bool turn(std::uint64_t t_us) noexcept {
    begin_turn(t_us);
    return step();
  }

  [[nodiscard]] std::uint64_t now_us() const noexcept { return clock_.now_us(); }
  [[nodiscard]] fw::Application& app() noexcept { return app_; }
  [[nodiscard]] const fw::Application& app() const noexcept { return app_; }
  [[nodiscard]] FcSide& fc() noexcept { return fc_; }

 private:
  hal::emulated::EmulatedClock& clock_;
  fw::Application& app_;
  FcSide& fc_;
};

}  // namespace radavoid::rig
