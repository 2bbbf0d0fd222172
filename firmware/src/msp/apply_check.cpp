#include "firmware/msp/apply_check.hpp"

#include "firmware/msp/messages.hpp"

namespace radavoid::fw::msp {
namespace {

std::uint16_t distance_from(std::uint16_t a, std::uint16_t b) noexcept {
  return static_cast<std::uint16_t>(a > b ? a - b : b - a);
}

}  // namespace

void ApplyCheck::on_rc_reply(std::span<const std::uint8_t> payload, std::uint64_t now_us, Telemetry& t,
                             LinkCounters& counters) noexcept {
  if (decode_rc(payload, t.fc_rc) != DecodeStatus::kOk) {
    ++counters.malformed_replies;
    return;
  }
  t.fc_rc_us = now_us;
  if (expect_count_ == 0U) return;  // nothing was being sent when the poll went out
  bool mismatch = false;
  bool conclusive = false;
  if (t.fc_rc.count < 3U) {
    mismatch = true;  // no RC source at all, or fewer channels than roll, pitch, yaw
  } else {
    const auto& rc = t.fc_rc.us;
    const std::uint16_t tol = params_.tolerance_us;
    bool match = false;
    for (std::size_t k = 0; k < expect_count_; ++k) {
      const StickValues& e = expect_[k];
      // MSP_RC is in the FC's internal order: roll, pitch, yaw, throttle.
      if (distance_from(rc[0], e.roll_us) <= tol && distance_from(rc[1], e.pitch_us) <= tol &&
          distance_from(rc[2], e.yaw_us) <= tol) {
        match = true;
        const std::uint16_t n = params_.neutral_us;
        const std::uint16_t d = params_.min_deflection_us;
        if (distance_from(e.roll_us, n) >= d || distance_from(e.pitch_us, n) >= d || distance_from(e.yaw_us, n) >= d) {
          conclusive = true;
        }
      }
    }
    if (match && params_.throttle_fixed && t.fc_rc.count >= 4U && distance_from(rc[3], params_.throttle_us) > tol) {
      match = false;
    }
    mismatch = !match;
    if (match && !params_.throttle_fixed && t.fc_rc.count >= 4U && params_.throttle_sent) {
      t.throttle_placeholder_seen = conclusive && rc[3] == params_.throttle_us;
    }
  }
  if (mismatch) {
    if (mismatches_ < UINT8_MAX) ++mismatches_;
    if (mismatches_ >= params_.mismatches) t.applied = ApplyState::kNotApplied;
  } else if (conclusive) {
    mismatches_ = 0;
    t.applied = ApplyState::kApplied;
  }
}

}  // namespace radavoid::fw::msp
