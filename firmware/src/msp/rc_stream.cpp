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

}  // namespace radavoid::fw::msp
