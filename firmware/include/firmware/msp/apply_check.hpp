#pragma once
/// @file
/// The applied-values check: does the FC use the values the link sends?
/// Each MSP_RC reply is compared with the values of the last two RC frames
/// written before its poll went out (the FC may not have taken the newest
/// yet). A match with a value far enough from neutral proves the override
/// (kApplied); `mismatches` contradicting replies in a row mean "not applied"
/// (the override switch off, or the FC not configured for MSP). A match with
/// neutral values proves nothing: the pilot's centred sticks look the same.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "firmware/msp/link_types.hpp"

namespace radavoid::fw::msp {

/// The check's part of LinkConfig (ranges checked by FcLink::init).
struct ApplyCheckParams {
  std::uint16_t tolerance_us = 5;        ///< msp_verify_tolerance_us
  std::uint16_t min_deflection_us = 30;  ///< msp_verify_min_deflection_us
  std::uint16_t neutral_us = 1500;       ///< rc_neutral_us
  std::uint16_t throttle_us = 1000;      ///< msp_throttle_us
  std::uint8_t mismatches = 3;           ///< msp_verify_mismatches
  bool throttle_fixed = false;           ///< msp_throttle_policy = fixed: MSP_RC's throttle must match too
  /// The throttle channel is among the channels sent (kNotCommanded: its
  /// placeholder may reach the FC when the FC's mask includes it).
  bool throttle_sent = false;
};

class ApplyCheck {
 public:
  /// Takes the parameters; nothing expected, no mismatch counted.
  void configure(const ApplyCheckParams& params) noexcept {
    params_ = params;
    expect_count_ = 0;
    mismatches_ = 0;
  }
  /// The MSP_RC poll went out: its reply should show one of `sent` ([0]
  /// newest), the first `count` of them (0: nothing was being sent).
  void expect(const std::array<StickValues, 2>& sent, std::size_t count) noexcept {
    expect_count_ = count;
    expect_ = sent;
  }
  /// Nothing sent any more (the neutral period over): no expectation.
  void clear() noexcept { expect_count_ = 0; }
  /// An MSP_RC reply: decodes it into t.fc_rc (a malformed one counted in
  /// malformed_replies) and updates t.applied and t.throttle_placeholder_seen.
  void on_rc_reply(std::span<const std::uint8_t> payload, std::uint64_t now_us, Telemetry& t,
                   LinkCounters& counters) noexcept;

  [[nodiscard]] std::uint8_t mismatches() const noexcept { return mismatches_; }

 private:
  std::array<StickValues, 2> expect_{};
  std::size_t expect_count_ = 0;
  ApplyCheckParams params_{};
  std::uint8_t mismatches_ = 0;
};

}  // namespace radavoid::fw::msp
