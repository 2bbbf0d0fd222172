#include "firmware/msp/link.hpp"

#include <cmath>

#include "common/assert.hpp"
#include "firmware/msp/link_keys.hpp"

namespace radavoid::fw::msp {
namespace {

constexpr std::uint64_t kNever = UINT64_MAX;
constexpr std::uint64_t kUsPerS = 1000000U;
constexpr std::uint64_t kUsPerMs = 1000U;
constexpr std::size_t kMaxBytesPerService = 256;  // bounded work per call

constexpr std::array<std::uint16_t, 4> kHandshakeCommands = {kMspApiVersion, kMspFcVariant, kMspFcVersion, kMspBoxIds};

std::uint16_t distance_from(std::uint16_t a, std::uint16_t b) noexcept {
  return static_cast<std::uint16_t>(a > b ? a - b : b - a);
}

}  // namespace

LinkStatus FcLink::init(const LinkConfig& c) noexcept {
  ready_ = false;
  invalid_field_ = nullptr;
  const auto fail = [&](const char* field) {
    invalid_field_ = field;
    return LinkStatus::kInvalidConfig;
  };
  // Each field's own range: link_keys.hpp; here only the rules joining fields.
  const keys::KeyInfo* out_of_range = keys::first_out_of_range(kLinkKeys, c);
  if (out_of_range == nullptr) out_of_range = keys::first_out_of_range(kLinkLimits, c);
  if (out_of_range != nullptr) return fail(out_of_range->name.data());  // a string literal: NUL-terminated
  const std::uint32_t requests_hz = static_cast<std::uint32_t>(c.attitude_poll_hz) + c.altitude_poll_hz + c.rc_poll_hz +
                                    c.status_poll_hz + c.rangefinder_hz;
  if (c.rc_rate_hz + requests_hz > c.frame_budget_per_s) return fail("msp_frame_budget");
  const std::uint64_t rc_period_us = kUsPerS / c.rc_rate_hz;
  if (2U * static_cast<std::uint64_t>(c.min_frame_gap_us) >= rc_period_us) return fail("msp_min_frame_gap_us");
  // Channel order (a permutation of A, E, T, R): where each axis goes.
  std::array<std::size_t, 4> index{};  // roll, pitch, throttle, yaw
  for (std::size_t i = 0; i < 4U; ++i) {
    const char letter = c.channel_order[i];
    index[letter == 'A' ? 0U : letter == 'E' ? 1U : letter == 'T' ? 2U : 3U] = i;
  }
  if (c.rc_min_us >= c.rc_max_us) return fail("rc_min_us");
  if (c.neutral_us <= c.rc_min_us || c.neutral_us >= c.rc_max_us) return fail("rc_neutral_us");
  if (c.throttle_us < c.rc_min_us || c.throttle_us > c.rc_max_us) return fail("msp_throttle_us");
  if (c.neutral_period_ms * kUsPerMs < rc_period_us) return fail("msp_neutral_period_ms");
  // While silent only the polls are answered: the timeout must span two of them.
  if (static_cast<std::uint64_t>(c.fc_timeout_ms) * requests_hz < 2000U) return fail("msp_fc_timeout_ms");

  config_ = c;
  rc_period_us_ = rc_period_us;
  const auto period = [](std::uint16_t hz) { return hz == 0U ? kNever : kUsPerS / hz; };
  poll_period_us_ = {period(c.attitude_poll_hz), period(c.altitude_poll_hz), period(c.rc_poll_hz),
                     period(c.status_poll_hz), period(c.rangefinder_hz)};
  request_budget_ = static_cast<std::size_t>(c.frame_budget_per_s - c.rc_rate_hz);
  request_interval_us_ = kUsPerS / request_budget_;
  roll_index_ = index[0];
  pitch_index_ = index[1];
  throttle_index_ = index[2];
  yaw_index_ = index[3];
  std::size_t highest = roll_index_;
  if (pitch_index_ > highest) highest = pitch_index_;
  if (yaw_index_ > highest) highest = yaw_index_;
  if (c.throttle_policy == ThrottlePolicy::kFixed && throttle_index_ > highest) highest = throttle_index_;
  channel_count_ = highest + 1U;

  parser_ = Parser{};
  handshake_ = HandshakeInfo{};
  telemetry_ = Telemetry{};
  counters_ = LinkCounters{};
  command_ = {c.neutral_us, c.neutral_us, c.neutral_us};
  good_commands_ = 0;
  submitted_ = false;
  sent_count_ = 0;
  verify_expect_count_ = 0;
  mismatches_ = 0;
  request_head_ = 0;
  request_times_us_.fill(kNever);
  poll_pending_since_us_.fill(kNever);
  any_tx_ = false;
  any_request_ = false;
  rangefinder_mm_ = -1;
  rangefinder_quality_ = 0;
  const std::uint64_t now_us = clock_.now_us();
  last_submit_us_ = now_us;
  last_rx_us_ = now_us;
  last_byte_us_ = now_us;
  tx_free_max_ = port_.tx_free();
  tx_free_last_ = tx_free_max_;
  tx_progress_us_ = now_us;
  port_stalled_ = false;
  parser_.reset();
  restart_handshake(now_us, 0);
  ready_ = true;
  return LinkStatus::kOk;
}

void FcLink::restart_handshake(std::uint64_t now_us, std::uint64_t delay_us) noexcept {
  hs_step_ = 0;
  hs_attempts_ = 0;
  hs_sent_us_ = kNever;
  hs_next_us_ = now_us + delay_us;
  telemetry_.stream = StreamState::kIdentifying;
  telemetry_.applied = ApplyState::kUnknown;
  telemetry_.override_switch = OverrideSwitch::kUnknown;
  poll_pending_since_us_.fill(kNever);
}

void FcLink::enter_failsafe(FailsafeReason why, std::uint64_t now_us) noexcept {
  good_commands_ = 0;
  if (telemetry_.stream == StreamState::kStreaming) {
    telemetry_.stream = StreamState::kNeutral;
    telemetry_.last_failsafe = why;
    neutral_until_us_ = now_us + static_cast<std::uint64_t>(config_.neutral_period_ms) * kUsPerMs;
    ++counters_.failsafe_entries;
  }
}

void FcLink::submit(const avoidance::StickCommand& command, std::uint8_t faults) noexcept {
  if (!ready_) return;
  const std::uint64_t now_us = clock_.now_us();
  last_submit_us_ = now_us;
  submitted_ = true;
  if (faults != kFaultNone) {
    ++counters_.faults_reported;
    const FailsafeReason why = (faults & kFaultRadarTimeout) != 0U ? FailsafeReason::kRadarTimeout
                               : (faults & kFaultRadarFault) != 0U ? FailsafeReason::kRadarFault
                                                                   : FailsafeReason::kStageError;
    enter_failsafe(why, now_us);
    return;
  }
  if (!command.valid) {
    enter_failsafe(FailsafeReason::kNoCommand, now_us);
    return;
  }
  const auto inside = [&](std::uint16_t v) { return v >= config_.rc_min_us && v <= config_.rc_max_us; };
  if (!inside(command.roll_us) || !inside(command.pitch_us) || !inside(command.yaw_us)) {
    ++counters_.invalid_commands;
    enter_failsafe(FailsafeReason::kInvalidCommand, now_us);
    return;
  }
  command_ = {command.roll_us, command.pitch_us, command.yaw_us};
  if (good_commands_ < UINT16_MAX) ++good_commands_;
}

void FcLink::set_rangefinder(float distance_m, std::uint8_t quality) noexcept {
  if (!std::isfinite(distance_m) || distance_m < 0.0F || distance_m > 2.0e6F) {
    rangefinder_mm_ = -1;
    rangefinder_quality_ = 0;
    return;
  }
  rangefinder_mm_ = static_cast<std::int32_t>(distance_m * 1000.0F + 0.5F);
  rangefinder_quality_ = quality;
}

void FcLink::service() noexcept {
  if (!ready_) return;
  const std::uint64_t now_us = clock_.now_us();

  std::array<std::uint8_t, 64> chunk;  // filled by read() before use
  std::size_t total = 0;
  while (total < kMaxBytesPerService) {
    const std::size_t n = port_.read(chunk);
    if (n == 0U) break;
    total += n;
    last_byte_us_ = now_us;
    for (std::size_t i = 0; i < n; ++i) {
      const ParseEvent ev = parser_.feed(chunk[i]);
      if (ev == ParseEvent::kFrame || ev == ParseEvent::kErrorReply) {
        handle_frame(parser_.frame(), ev == ParseEvent::kErrorReply, now_us);
      }
    }
  }

  if (total == 0U && parser_.in_frame() && now_us - last_byte_us_ > kRxGapResetUs) {
    parser_.reset();
    ++counters_.rx_gap_resets;
  }
  check_timeouts(now_us);
  check_port(now_us);
  update_stream(now_us);
  if (port_stalled_) return;  // writing more would only queue stale frames
  if (!try_send_rc(now_us)) (void)try_send_request(now_us);
}

void FcLink::check_port(std::uint64_t now_us) noexcept {
  const std::size_t free = port_.tx_free();
  if (free > tx_free_max_) tx_free_max_ = free;
  const bool empty = free >= tx_free_max_;
  if (empty || free > tx_free_last_) tx_progress_us_ = now_us;  // a byte left
  tx_free_last_ = free;
  if (!port_stalled_) {
    if (!empty && now_us - tx_progress_us_ > kTxStallUs) {
      port_stalled_ = true;
      ++counters_.port_stalls;
      enter_failsafe(FailsafeReason::kPortStalled, now_us);
    }
    return;
  }
  if (!empty) return;
  // Moving again, and everything queued before the stall has left: whatever
  // stale frame was among it is followed by a whole neutral period.
  port_stalled_ = false;
  if (telemetry_.stream == StreamState::kNeutral) {
    neutral_until_us_ = now_us + static_cast<std::uint64_t>(config_.neutral_period_ms) * kUsPerMs;
  }
}

void FcLink::handle_frame(const Frame& f, bool error, std::uint64_t now_us) noexcept {
  if (f.direction == Direction::kRequest) {
    ++counters_.unexpected_frames;
    return;
  }
  if (error) {
    ++counters_.error_replies;
  } else {
    // Only a valid reply shows an FC that works: one that answers nothing but
    // errors is "not answering" after fc_timeout_ms and is identified again.
    last_rx_us_ = now_us;
    telemetry_.fc_answering = true;
  }

  if (telemetry_.stream == StreamState::kIdentifying) {
    handle_handshake_reply(f, error, now_us);
    return;
  }
  if (f.command == kMspSetRawRc) {
    if (!error) {
      ++counters_.acks;
      return;
    }
    // The FC refuses our RC frames (msp.md: too many channels, no MSP RC
    // support): whatever it does with them, it is not what we meant.
    ++counters_.rc_rejected;
    enter_failsafe(FailsafeReason::kFcErrorReply, now_us);
    return;
  }
  int poll = -1;
  switch (f.command) {
    case kMspAttitude:
      poll = kPollAttitude;
      break;
    case kMspAltitude:
      poll = kPollAltitude;
      break;
    case kMspRc:
      poll = kPollRc;
      break;
    case kMspStatus:
      poll = kPollStatus;
      break;
    case kMsp2SensorRangefinder:
      poll = kPollRangefinder;
      break;
    default:
      break;
  }
  if (poll < 0) {
    ++counters_.unexpected_frames;  // for example a late handshake reply
    return;
  }
  poll_pending_since_us_[static_cast<std::size_t>(poll)] = kNever;
  if (error) return;
  ++counters_.replies;
  bool ok = true;
  switch (poll) {
    case kPollAttitude:
      ok = decode_attitude(f.payload, telemetry_.attitude) == DecodeStatus::kOk;
      if (ok) telemetry_.attitude_us = now_us;
      break;
    case kPollAltitude:
      ok = decode_altitude(f.payload, telemetry_.altitude) == DecodeStatus::kOk;
      if (ok) telemetry_.altitude_us = now_us;
      break;
    case kPollRc:
      handle_rc_reply(f.payload, now_us);
      break;
    case kPollStatus: {
      std::uint32_t flags = 0;
      ok = decode_status_mode_flags(f.payload, flags) == DecodeStatus::kOk;
      if (!ok) break;
      telemetry_.status_us = now_us;
      bool active = false;
      if (handshake_.override_box_index == HandshakeInfo::kNoBox ||
          decode_status_box_active(f.payload, handshake_.override_box_index,
                                   handshake_.variant == FcVariant::kBetaflight, active) != DecodeStatus::kOk) {
        telemetry_.override_switch = OverrideSwitch::kUnknown;
      } else {
        telemetry_.override_switch = active ? OverrideSwitch::kOn : OverrideSwitch::kOff;
      }
      break;
    }
    default:
      break;
  }
  if (!ok) ++counters_.malformed_replies;
}

void FcLink::handle_handshake_reply(const Frame& f, bool error, std::uint64_t now_us) noexcept {
  if (hs_sent_us_ == kNever || f.command != kHandshakeCommands[hs_step_]) {
    ++counters_.unexpected_frames;  // a stray ack or a reply from before a restart
    return;
  }
  if (error) {
    handshake_.status = HandshakeStatus::kErrorReply;
    restart_handshake(now_us, static_cast<std::uint64_t>(config_.handshake_retry_ms) * kUsPerMs);
    return;
  }
  ++counters_.replies;
  DecodeStatus s = DecodeStatus::kOk;
  switch (f.command) {
    case kMspApiVersion:
      s = decode_api_version(f.payload, handshake_.api);
      break;
    case kMspFcVariant:
      s = decode_fc_variant(f.payload, handshake_.variant, handshake_.variant_text);
      break;
    case kMspFcVersion:
      s = decode_fc_version(f.payload, handshake_.version);
      break;
    case kMspBoxIds: {
      handshake_.override_box_present = false;
      handshake_.override_box_index = HandshakeInfo::kNoBox;
      const std::size_t n = f.payload.size();  // <= kMaxMspPayload (the parser's bound)
      handshake_.box_count = static_cast<std::uint8_t>(n);
      for (std::size_t i = 0; i < n; ++i) {
        if (f.payload[i] == config_.override_box_id && !handshake_.override_box_present) {
          handshake_.override_box_present = true;
          handshake_.override_box_index = static_cast<std::uint8_t>(i);
        }
      }
      break;
    }
    default:
      break;
  }
  if (s != DecodeStatus::kOk) {
    ++counters_.malformed_replies;
    handshake_.status = HandshakeStatus::kMalformedReply;
    restart_handshake(now_us, static_cast<std::uint64_t>(config_.handshake_retry_ms) * kUsPerMs);
    return;
  }
  ++hs_step_;
  hs_attempts_ = 0;
  hs_sent_us_ = kNever;
  if (hs_step_ < kHandshakeSteps) return;
  handshake_.status = handshake_.override_box_present ? HandshakeStatus::kOk : HandshakeStatus::kOverrideBoxMissing;
  ++handshake_.completed;
  telemetry_.stream = StreamState::kSilent;
  for (std::size_t p = 0; p < kNumPolls; ++p) poll_due_us_[p] = now_us;
}

void FcLink::handle_rc_reply(std::span<const std::uint8_t> payload, std::uint64_t now_us) noexcept {
  if (decode_rc(payload, telemetry_.fc_rc) != DecodeStatus::kOk) {
    ++counters_.malformed_replies;
    return;
  }
  telemetry_.fc_rc_us = now_us;
  if (verify_expect_count_ == 0U) return;  // nothing was being sent when the poll went out
  bool mismatch = false;
  bool conclusive = false;
  if (telemetry_.fc_rc.count < 3U) {
    mismatch = true;  // no RC source at all, or fewer channels than roll, pitch, yaw
  } else {
    const auto& rc = telemetry_.fc_rc.us;
    const std::uint16_t tol = config_.verify_tolerance_us;
    bool match = false;
    for (std::size_t k = 0; k < verify_expect_count_; ++k) {
      const Rpy& e = verify_expect_[k];
      // MSP_RC is in the FC's internal order: roll, pitch, yaw, throttle.
      if (distance_from(rc[0], e.roll_us) <= tol && distance_from(rc[1], e.pitch_us) <= tol &&
          distance_from(rc[2], e.yaw_us) <= tol) {
        match = true;
        const std::uint16_t n = config_.neutral_us;
        const std::uint16_t d = config_.verify_min_deflection_us;
        if (distance_from(e.roll_us, n) >= d || distance_from(e.pitch_us, n) >= d || distance_from(e.yaw_us, n) >= d) {
          conclusive = true;
        }
      }
    }
    if (match && config_.throttle_policy == ThrottlePolicy::kFixed && telemetry_.fc_rc.count >= 4U &&
        distance_from(rc[3], config_.throttle_us) > tol) {
      match = false;
    }
    mismatch = !match;
    if (match && config_.throttle_policy == ThrottlePolicy::kNotCommanded && telemetry_.fc_rc.count >= 4U &&
        throttle_index_ < channel_count_) {
      telemetry_.throttle_placeholder_seen = conclusive && rc[3] == config_.throttle_us;
    }
  }
  if (mismatch) {
    if (mismatches_ < UINT8_MAX) ++mismatches_;
    if (mismatches_ >= config_.verify_mismatches) telemetry_.applied = ApplyState::kNotApplied;
  } else if (conclusive) {
    mismatches_ = 0;
    telemetry_.applied = ApplyState::kApplied;
  }
}

void FcLink::check_timeouts(std::uint64_t now_us) noexcept {
  const std::uint64_t reply_timeout_us = static_cast<std::uint64_t>(config_.reply_timeout_ms) * kUsPerMs;
  if (telemetry_.stream == StreamState::kIdentifying) {
    if (hs_sent_us_ != kNever && now_us - hs_sent_us_ > reply_timeout_us) {
      ++counters_.reply_timeouts;
      hs_sent_us_ = kNever;
      if (hs_attempts_ >= config_.handshake_retries) {
        handshake_.status = HandshakeStatus::kNoReply;
        telemetry_.fc_answering = false;
        restart_handshake(now_us, static_cast<std::uint64_t>(config_.handshake_retry_ms) * kUsPerMs);
      }
    }
  } else {
    for (std::size_t p = 0; p < kNumPolls; ++p) {
      if (poll_pending_since_us_[p] != kNever && now_us - poll_pending_since_us_[p] > reply_timeout_us) {
        ++counters_.reply_timeouts;
        poll_pending_since_us_[p] = kNever;
      }
    }
    if (hs_step_ >= kHandshakeSteps &&
        now_us - last_rx_us_ > static_cast<std::uint64_t>(config_.fc_timeout_ms) * kUsPerMs) {
      ++counters_.fc_lost;
      telemetry_.fc_answering = false;
      enter_failsafe(FailsafeReason::kFcNotAnswering, now_us);
      const StreamState s = telemetry_.stream;
      handshake_.status = HandshakeStatus::kPending;
      restart_handshake(now_us, 0);
      // Neutral frames still go out (harmless if the FC cannot hear them).
      if (s == StreamState::kNeutral) telemetry_.stream = StreamState::kNeutral;
    }
  }
  if (submitted_ && now_us - last_submit_us_ > static_cast<std::uint64_t>(config_.command_timeout_ms) * kUsPerMs) {
    ++counters_.stale_commands;
    submitted_ = false;  // counted once per silence of the application
    enter_failsafe(FailsafeReason::kCommandStale, now_us);
  }
}

void FcLink::update_stream(std::uint64_t now_us) noexcept {
  if (telemetry_.stream == StreamState::kNeutral && now_us >= neutral_until_us_ && !port_stalled_) {
    telemetry_.stream = hs_step_ >= kHandshakeSteps ? StreamState::kSilent : StreamState::kIdentifying;
    verify_expect_count_ = 0;
    sent_count_ = 0;
  }
  if (telemetry_.stream == StreamState::kSilent && good_commands_ >= config_.resume_good_commands && submitted_ &&
      now_us - last_submit_us_ <= static_cast<std::uint64_t>(config_.command_timeout_ms) * kUsPerMs) {
    telemetry_.stream = StreamState::kStreaming;
    // At once, but never closer than the minimum gap to the frame before.
    next_rc_due_us_ =
        any_tx_ && last_tx_us_ + config_.min_frame_gap_us > now_us ? last_tx_us_ + config_.min_frame_gap_us : now_us;
  }
}

void FcLink::build_channels(const Rpy& v, std::array<std::uint16_t, kMaxRcChannels>& out) const noexcept {
  out.fill(config_.neutral_us);
  out[roll_index_] = v.roll_us;
  out[pitch_index_] = v.pitch_us;
  out[yaw_index_] = v.yaw_us;
  out[throttle_index_] = config_.throttle_us;
}

bool FcLink::try_send_rc(std::uint64_t now_us) noexcept {
  const StreamState s = telemetry_.stream;
  if (s != StreamState::kStreaming && s != StreamState::kNeutral) return false;
  if (now_us < next_rc_due_us_) return false;
  // A steady rate: never catch up missed slots with a burst.
  next_rc_due_us_ += rc_period_us_;
  if (next_rc_due_us_ <= now_us) next_rc_due_us_ = now_us + rc_period_us_;
  const bool neutral = s == StreamState::kNeutral;
  const Rpy values = neutral ? Rpy{config_.neutral_us, config_.neutral_us, config_.neutral_us} : command_;
  std::array<std::uint16_t, kMaxRcChannels> channels{};
  build_channels(values, channels);
  std::array<std::uint8_t, 2U * kMaxRcChannels> payload{};
  const std::size_t n = encode_raw_rc(std::span<const std::uint16_t>(channels.data(), channel_count_), payload);
  if (!send(kMspSetRawRc, std::span<const std::uint8_t>(payload.data(), n), now_us)) return true;
  if (neutral) {
    ++counters_.neutral_frames_sent;
  } else {
    ++counters_.rc_frames_sent;
  }
  sent_history_[1] = sent_history_[0];
  sent_history_[0] = values;
  last_rc_ = channels;
  if (sent_count_ < 2U) ++sent_count_;
  return true;
}

bool FcLink::request_allowed(std::uint64_t now_us) noexcept {
  if (any_tx_ && now_us - last_tx_us_ < config_.min_frame_gap_us) return false;
  const StreamState s = telemetry_.stream;
  if ((s == StreamState::kStreaming || s == StreamState::kNeutral) &&
      next_rc_due_us_ < now_us + config_.min_frame_gap_us) {
    return false;  // keep the RC slot clear
  }
  // Requests evenly spread (never a burst of polls), and a sliding one-second
  // window over the last request_budget_ requests as the hard limit.
  if (any_request_ && now_us - last_request_us_ < request_interval_us_) return false;
  const std::uint64_t oldest = request_times_us_[request_head_];
  if (oldest != kNever && now_us - oldest < kUsPerS) {
    ++counters_.budget_deferrals;
    return false;
  }
  return true;
}

bool FcLink::try_send_request(std::uint64_t now_us) noexcept {
  if (telemetry_.stream == StreamState::kIdentifying && hs_step_ < kHandshakeSteps) {
    if (hs_sent_us_ != kNever || now_us < hs_next_us_) return false;
    if (!request_allowed(now_us)) return false;
    ++hs_attempts_;
    if (send(kHandshakeCommands[hs_step_], {}, now_us)) {
      ++counters_.requests_sent;
      hs_sent_us_ = now_us;
    } else {
      hs_sent_us_ = now_us;  // a refused write times out like a lost one
    }
    return true;
  }
  if (telemetry_.stream == StreamState::kIdentifying) return false;
  // The most overdue poll.
  std::size_t best = kNumPolls;
  for (std::size_t p = 0; p < kNumPolls; ++p) {
    if (poll_period_us_[p] == kNever || poll_due_us_[p] > now_us) continue;
    if (best == kNumPolls || poll_due_us_[p] < poll_due_us_[best]) best = p;
  }
  if (best == kNumPolls || !request_allowed(now_us)) return false;
  poll_due_us_[best] += poll_period_us_[best];
  if (poll_due_us_[best] <= now_us) poll_due_us_[best] = now_us + poll_period_us_[best];
  bool ok = false;
  if (best == kPollRangefinder) {
    std::array<std::uint8_t, 5> payload{};
    const std::size_t n = encode_rangefinder(rangefinder_quality_, rangefinder_mm_, payload);
    ok = send(kMsp2SensorRangefinder, std::span<const std::uint8_t>(payload.data(), n), now_us);
    if (ok) ++counters_.rangefinder_sent;
  } else {
    static constexpr std::array<std::uint16_t, 4> kPollCommands = {kMspAttitude, kMspAltitude, kMspRc, kMspStatus};
    ok = send(kPollCommands[best], {}, now_us);
    if (ok) {
      ++counters_.requests_sent;
      poll_pending_since_us_[best] = now_us;
      if (best == kPollRc) {
        const StreamState s = telemetry_.stream;
        verify_expect_count_ = (s == StreamState::kStreaming || s == StreamState::kNeutral) ? sent_count_ : 0U;
        verify_expect_ = sent_history_;
      }
    }
  }
  return true;
}

bool FcLink::send(std::uint16_t command, std::span<const std::uint8_t> payload, std::uint64_t now_us) noexcept {
  Version v = config_.version;
  if (v == Version::kV1 && command >= kV1V2Marker) v = Version::kV2;
  std::array<std::uint8_t, kMaxMspTxFrame> frame{};
  const EncodeResult r = encode_request(v, command, payload, frame);
  RADAVOID_ASSERT(r.status == EncodeStatus::kOk);  // every request the link builds fits kMaxMspTxFrame
  const bool is_request = command != kMspSetRawRc;
  if (is_request) {
    // The request occupies a budget slot even when the port refuses it.
    request_times_us_[request_head_] = now_us;
    request_head_ = (request_head_ + 1U) % request_budget_;
    last_request_us_ = now_us;
    any_request_ = true;
  }
  if (port_.write(std::span<const std::uint8_t>(frame.data(), r.size)) != hal::SerialStatus::kOk) {
    ++counters_.tx_refused;
    return false;
  }
  tx_free_last_ = port_.tx_free();  // our own write is not a stall
  ++counters_.frames_sent;
  last_tx_us_ = now_us;
  any_tx_ = true;
  return true;
}

}  // namespace radavoid::fw::msp
