#pragma once
/// @file
/// The RC stream with its failsafe: the submitted stick values as
/// MSP_SET_RAW_RC at a steady rate, and on any fault neutral sticks for the
/// neutral period, then silence until `resume_good_commands` good commands in
/// a row (each within the command timeout) start it again.
///
/// The stream's state is Telemetry::stream (with last_failsafe): kIdentifying
/// and the return to it belong to FcLink (the handshake), the rest to the
/// stream. The stream decides which values go when; FcLink encodes and writes
/// the frame (RcStream::frame_sent() when the port took it).

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "avoidance/command.hpp"
#include "common/capacities.hpp"
#include "firmware/msp/link_types.hpp"

namespace radavoid::fw::msp {

/// The stream's part of LinkConfig (ranges checked by FcLink::init), and the channel map.
struct RcStreamParams {
  std::uint64_t rc_period_us = 20000;       ///< 1 s / msp_rc_rate_hz
  std::uint32_t neutral_period_ms = 100;    ///< msp_neutral_period_ms
  std::uint32_t command_timeout_ms = 100;   ///< msp_command_timeout_ms
  std::uint32_t min_frame_gap_us = 5000;    ///< msp_min_frame_gap_us
  std::uint16_t rc_min_us = 1000;           ///< rc_min_us
  std::uint16_t rc_max_us = 2000;           ///< rc_max_us
  std::uint16_t neutral_us = 1500;          ///< rc_neutral_us
  std::uint16_t throttle_us = 1000;         ///< msp_throttle_us
  std::uint16_t resume_good_commands = 10;  ///< msp_resume_good_commands
  /// Raw channel index of each stick (rc_channel_order), and the channels in every frame.
  std::size_t roll_index = 0, pitch_index = 1, yaw_index = 3, throttle_index = 2;
  std::size_t channel_count = 4;
};

/// One MSP_SET_RAW_RC's content (every field set by RcStream::next_frame()).
struct RcFrame {
  StickValues values;                                  ///< roll, pitch, yaw sent
  std::array<std::uint16_t, kMaxRcChannels> channels;  ///< in the raw channel order; the first channel_count go out
  bool neutral;                                        ///< neutral values of the failsafe
};

class RcStream {
 public:
  /// Takes the parameters; no command yet (neutral values), nothing sent, the
  /// command timeout counted from now_us.
  void configure(const RcStreamParams& params, std::uint64_t now_us) noexcept;

  /// A control step's command and fault bits (LinkFault). A fault, "no
  /// command" or a value outside [rc_min_us, rc_max_us] ends streaming (the
  /// failsafe); a good command counts toward resumption.
  void submit(const avoidance::StickCommand& command, std::uint8_t faults, std::uint64_t now_us, Telemetry& t,
              LinkCounters& counters) noexcept;
  /// Streaming -> neutral for the neutral period, with the reason; in any
  /// state the good commands start counting again.
  void enter_failsafe(FailsafeReason why, std::uint64_t now_us, Telemetry& t, LinkCounters& counters) noexcept {
    good_commands_ = 0;
    if (t.stream == StreamState::kStreaming) {
      t.stream = StreamState::kNeutral;
      t.last_failsafe = why;
      neutral_until_us_ = now_us + static_cast<std::uint64_t>(params_.neutral_period_ms) * kUsPerMs;
      ++counters.failsafe_entries;
    }
  }
  /// No submit() for the command timeout: a failsafe, counted once per silence.
  void check_stale(std::uint64_t now_us, Telemetry& t, LinkCounters& counters) noexcept {
    if (submitted_ && now_us - last_submit_us_ > static_cast<std::uint64_t>(params_.command_timeout_ms) * kUsPerMs) {
      ++counters.stale_commands;
      submitted_ = false;  // counted once per silence of the application
      enter_failsafe(FailsafeReason::kCommandStale, now_us, t, counters);
    }
  }
  /// The port moves again after a stall: the frames stuck in it are followed
  /// by a whole neutral period.
  void restart_neutral_period(std::uint64_t now_us, const Telemetry& t) noexcept {
    if (t.stream == StreamState::kNeutral) {
      neutral_until_us_ = now_us + static_cast<std::uint64_t>(params_.neutral_period_ms) * kUsPerMs;
    }
  }
  /// The state changes of a turn: the neutral period over (not while the port
  /// is stalled) -> silent, or identifying when the handshake is not complete;
  /// silent with enough recent good commands -> streaming, the first frame at
  /// once but not within the minimum gap after the last frame written
  /// (any_tx: a frame was ever written, at last_tx_us). Returns true when the
  /// neutral period ended (what was sent is forgotten).
  bool update(std::uint64_t now_us, bool identified, bool port_stalled, bool any_tx, std::uint64_t last_tx_us,
              Telemetry& t) noexcept {
    bool ended = false;
    if (t.stream == StreamState::kNeutral && now_us >= neutral_until_us_ && !port_stalled) {
      t.stream = identified ? StreamState::kSilent : StreamState::kIdentifying;
      sent_count_ = 0;
      ended = true;
    }
    if (t.stream == StreamState::kSilent && good_commands_ >= params_.resume_good_commands && submitted_ &&
        now_us - last_submit_us_ <= static_cast<std::uint64_t>(params_.command_timeout_ms) * kUsPerMs) {
      t.stream = StreamState::kStreaming;
      // At once, but never closer than the minimum gap to the frame before.
      next_rc_due_us_ =
          any_tx && last_tx_us + params_.min_frame_gap_us > now_us ? last_tx_us + params_.min_frame_gap_us : now_us;
    }
    return ended;
  }

  /// Streaming or neutral: RC frames go out.
  [[nodiscard]] static bool sending(const Telemetry& t) noexcept {
    return t.stream == StreamState::kStreaming || t.stream == StreamState::kNeutral;
  }
  /// An RC frame is due within the minimum gap from now_us: a request now
  /// would crowd it (keep the RC slot clear).
  [[nodiscard]] bool slot_near(std::uint64_t now_us, const Telemetry& t) const noexcept {
    return sending(t) && next_rc_due_us_ < now_us + params_.min_frame_gap_us;
  }
  /// An RC frame is due at now_us.
  [[nodiscard]] bool due(std::uint64_t now_us, const Telemetry& t) const noexcept {
    return sending(t) && now_us >= next_rc_due_us_;
  }
  /// The due frame (after due()): fills `frame` (neutral values while
  /// neutral) and moves the schedule one period on (a steady rate: missed
  /// slots are skipped, never caught up). It counts as sent only after frame_sent().
  void next_frame(std::uint64_t now_us, const Telemetry& t, RcFrame& frame) noexcept {
    const bool neutral = t.stream == StreamState::kNeutral;
    // A steady rate: never catch up missed slots with a burst.
    next_rc_due_us_ += params_.rc_period_us;
    if (next_rc_due_us_ <= now_us) next_rc_due_us_ = now_us + params_.rc_period_us;
    frame.neutral = neutral;
    frame.values = neutral ? StickValues{params_.neutral_us, params_.neutral_us, params_.neutral_us} : command_;
    frame.channels.fill(params_.neutral_us);
    frame.channels[params_.roll_index] = frame.values.roll_us;
    frame.channels[params_.pitch_index] = frame.values.pitch_us;
    frame.channels[params_.yaw_index] = frame.values.yaw_us;
    frame.channels[params_.throttle_index] = params_.throttle_us;
  }
  /// The port took `frame` (from take_due()).
  void frame_sent(const RcFrame& frame, LinkCounters& counters) noexcept {
    if (frame.neutral) {
      ++counters.neutral_frames_sent;
    } else {
      ++counters.rc_frames_sent;
    }
    sent_history_[1] = sent_history_[0];
    sent_history_[0] = frame.values;
    last_rc_ = frame.channels;
    if (sent_count_ < 2U) ++sent_count_;
  }

  /// The last two frames' values sent ([0] newest) and how many of them are valid (0..2).
  [[nodiscard]] const std::array<StickValues, 2>& sent_history() const noexcept { return sent_history_; }
  [[nodiscard]] std::size_t sent_count() const noexcept { return sent_count_; }
  /// The channels of the last frame sent; empty while not sending.
  [[nodiscard]] std::span<const std::uint16_t> last_rc_sent(const Telemetry& t) const noexcept {
    return {last_rc_.data(), sending(t) && sent_count_ > 0U ? params_.channel_count : 0U};
  }
  [[nodiscard]] std::size_t channel_count() const noexcept { return params_.channel_count; }
  [[nodiscard]] const RcStreamParams& params() const noexcept { return params_; }

 private:
  RcStreamParams params_{};
  std::uint64_t last_submit_us_ = 0;
  std::uint64_t next_rc_due_us_ = 0;
  std::uint64_t neutral_until_us_ = 0;
  std::size_t sent_count_ = 0;
  std::array<StickValues, 2> sent_history_{};            // [0] newest RC values written, [1] the one before
  std::array<std::uint16_t, kMaxRcChannels> last_rc_{};  // channels of the last RC frame sent
  StickValues command_{};
  std::uint16_t good_commands_ = 0;
  bool submitted_ = false;
};

}  // namespace radavoid::fw::msp
