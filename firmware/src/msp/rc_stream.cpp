#include "firmware/msp/rc_stream.hpp"

namespace radavoid::fw::msp {

void RcStream::configure(const RcStreamParams& params, std::uint64_t now_us) noexcept {
  params_ = params;
  command_ = {params.neutral_us, params.neutral_us, params.neutral_us};
  good_commands_ = 0;
  submitted_ = false;
  sent_count_ = 0;
  last_submit_us_ = now_us;
}

void RcStream::enter_failsafe(FailsafeReason why, std::uint64_t now_us, Telemetry& t, LinkCounters& counters) noexcept {
  good_commands_ = 0;
  if (t.stream == StreamState::kStreaming) {
    t.stream = StreamState::kNeutral;
    t.last_failsafe = why;
    neutral_until_us_ = now_us + static_cast<std::uint64_t>(params_.neutral_period_ms) * kUsPerMs;
    ++counters.failsafe_entries;
  }
}

void RcStream::submit(const avoidance::StickCommand& command, std::uint8_t faults, std::uint64_t now_us, Telemetry& t,
                      LinkCounters& counters) noexcept {
  last_submit_us_ = now_us;
  submitted_ = true;
  if (faults != kFaultNone) {
    ++counters.faults_reported;
    const FailsafeReason why = (faults & kFaultRadarTimeout) != 0U ? FailsafeReason::kRadarTimeout
                               : (faults & kFaultRadarFault) != 0U ? FailsafeReason::kRadarFault
                                                                   : FailsafeReason::kStageError;
    enter_failsafe(why, now_us, t, counters);
    return;
  }
  if (!command.valid) {
    enter_failsafe(FailsafeReason::kNoCommand, now_us, t, counters);
    return;
  }
  const auto inside = [&](std::uint16_t v) { return v >= params_.rc_min_us && v <= params_.rc_max_us; };
  if (!inside(command.roll_us) || !inside(command.pitch_us) || !inside(command.yaw_us)) {
    ++counters.invalid_commands;
    enter_failsafe(FailsafeReason::kInvalidCommand, now_us, t, counters);
    return;
  }
  command_ = {command.roll_us, command.pitch_us, command.yaw_us};
  if (good_commands_ < UINT16_MAX) ++good_commands_;
}

void RcStream::next_frame(std::uint64_t now_us, const Telemetry& t, RcFrame& frame) noexcept {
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

void RcStream::frame_sent(const RcFrame& frame, LinkCounters& counters) noexcept {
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

}  // namespace radavoid::fw::msp
