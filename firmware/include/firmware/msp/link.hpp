#pragma once
/// @file
/// The flight-controller link: identifies the FC (handshake), streams the
/// avoidance stage's stick values as MSP_SET_RAW_RC at a fixed rate, polls
/// attitude, altitude and RC inside a frame budget, verifies through MSP_RC
/// that the FC really applies the values, and fails safe (neutral sticks for a
/// short time, then silence) on any fault. Only whole MSP frames are ever
/// written to the port (SerialPort::write is all-or-nothing).
///
/// Use: init(config) once; submit(command, faults) once per control step (each
/// radar frame); service() as often as the main loop runs (at least every
/// millisecond or two: it reads replies and writes at most one frame per call).

#include <array>
#include <cstddef>
#include <cstdint>

#include "avoidance/command.hpp"
#include "common/capacities.hpp"
#include "firmware/msp/codec.hpp"
#include "firmware/msp/messages.hpp"
#include "hal/clock.hpp"
#include "hal/serial_port.hpp"

namespace radavoid::fw::msp {

/// What the link does with the throttle channel when it lies inside the
/// channels sent (for example CH3 with the default AETR order).
enum class ThrottlePolicy : std::uint8_t {
  /// The channel carries `throttle_us` only as a placeholder; the FC's
  /// override mask must exclude it (README), so the pilot keeps throttle.
  /// The throttle channel is never counted as overridden.
  kNotCommanded = 0,
  /// The link commands `throttle_us` (bench set-ups with MSP as the receiver).
  kFixed = 1,
};

/// Link configuration. Key names in brackets; each field's range: link_keys.hpp
/// (kLinkLimits' fields have no key yet), checked by init() with the rules joining fields.
struct LinkConfig {
  /// [msp_version = v1 | v2 | v2_over_v1] Framing of every request. With v1,
  /// messages with ids above 254 (MSP2_SENSOR_RANGEFINDER) go out as native v2.
  Version version = Version::kV1;
  /// [msp_rc_rate_hz] MSP_SET_RAW_RC stream rate (msp.md: steady 20..50 Hz,
  /// never below 5).
  std::uint16_t rc_rate_hz = 50;
  /// [msp_attitude_hz, msp_altitude_hz] polls, 0: off.
  std::uint16_t attitude_poll_hz = 10;
  std::uint16_t altitude_poll_hz = 3;
  /// [msp_status_hz] MSP_STATUS poll (the pilot's override switch), 0: off.
  std::uint16_t status_poll_hz = 2;
  /// [msp_rc_poll_hz] MSP_RC poll (the "FC applies the commands" check).
  std::uint16_t rc_poll_hz = 5;
  /// [msp_rangefinder_hz] MSP2_SENSOR_RANGEFINDER, 0: off.
  std::uint16_t rangefinder_hz = 0;
  /// [msp_frame_budget] frames per second to the FC, all kinds together
  /// (a real FC serves one frame per 10 ms). The
  /// rates above must add up to no more than this. Requests (polls,
  /// handshake) are spread evenly, one per 1 s / (budget - rc rate).
  std::uint16_t frame_budget_per_s = 70;
  /// [msp_min_frame_gap_us] shortest gap between two frames, less than half the RC period (a poll goes between two RC frames).
  std::uint32_t min_frame_gap_us = 5000;
  /// [rc_channel_order] the receiver's raw order of CH1..CH4: a permutation
  /// of 'A' (roll), 'E' (pitch), 'T' (throttle), 'R' (yaw). Default AETR.
  std::array<char, 4> channel_order = {'A', 'E', 'T', 'R'};
  /// [rc_min_us, rc_max_us] limits of every value sent, min < neutral < max.
  std::uint16_t rc_min_us = 1000;
  std::uint16_t rc_max_us = 2000;
  /// [rc_neutral_us] centred stick, sent during the neutral period.
  std::uint16_t neutral_us = 1500;
  /// [msp_throttle_policy = not_commanded | fixed], [msp_throttle_us] (within the limits).
  ThrottlePolicy throttle_policy = ThrottlePolicy::kNotCommanded;
  std::uint16_t throttle_us = 1000;
  /// [msp_neutral_period_ms] neutral frames after a fault before silence,
  /// at least one RC period (iNav holds the last values ~0.9 s after silence,
  /// so they must be neutral ones; Betaflight falls back ~0.37 s after it).
  std::uint32_t neutral_period_ms = 100;
  /// [msp_resume_good_commands] good commands in a row before streaming
  /// (again).
  std::uint16_t resume_good_commands = 10;
  /// [msp_command_timeout_ms] no submit() for this long is a fault; two radar
  /// frame periods (2 x 50 ms).
  std::uint32_t command_timeout_ms = 100;
  /// [msp_fc_timeout_ms] no valid frame from the FC for this long: "FC not
  /// answering", a fault, and the handshake starts again; at least two poll
  /// intervals.
  std::uint32_t fc_timeout_ms = 300;
  /// [msp_reply_timeout_ms] wait for one reply.
  std::uint32_t reply_timeout_ms = 100;
  /// [msp_handshake_retries] tries per handshake request;
  /// [msp_handshake_retry_ms] pause before a failed handshake starts again.
  std::uint8_t handshake_retries = 3;
  std::uint32_t handshake_retry_ms = 1000;
  /// [msp_override_box_id] permanent id of the FC's RC-override mode (50 on
  /// Betaflight and current iNav, 51 on some older iNav).
  std::uint8_t override_box_id = 50;
  /// [msp_verify_tolerance_us] MSP_RC may differ this much from what was sent.
  std::uint16_t verify_tolerance_us = 5;
  /// [msp_verify_min_deflection_us] a match only proves something when a value
  /// sent is at least this far from neutral (the pilot's centred sticks would
  /// match neutral values too).
  std::uint16_t verify_min_deflection_us = 30;
  /// [msp_verify_mismatches] MSP_RC replies in a row that contradict the
  /// values sent before "not applied" is reported.
  std::uint8_t verify_mismatches = 3;
};

enum class [[nodiscard]] LinkStatus : std::uint8_t{
    kOk = 0,
    kInvalidConfig,  ///< a field out of range: FcLink::invalid_field() names it; the link stays inert
};

/// Fault indications the application passes with each command (bit set).
enum LinkFault : std::uint8_t {
  kFaultNone = 0,
  kFaultRadarTimeout = 1U << 0U,  ///< no radar frame for two frame periods
  kFaultStageError = 1U << 1U,    ///< a pipeline stage reported an error
  kFaultRadarFault = 1U << 2U,    ///< the front end reported a chip fault (silent reset) or an overrun
};

enum class HandshakeStatus : std::uint8_t {
  kPending = 0,         ///< in progress (or waiting to retry)
  kOk,                  ///< identified, override box found in MSP_BOXIDS
  kOverrideBoxMissing,  ///< identified, but MSP_BOXIDS lacks override_box_id (Betaflight with a zero mask)
  kNoReply,             ///< a request went unanswered handshake_retries times
  kErrorReply,          ///< the FC answered a handshake request with an error reply
  kMalformedReply,      ///< a reply too short for its message
};

struct HandshakeInfo {
  HandshakeStatus status = HandshakeStatus::kPending;
  ApiVersion api{};
  FcVariant variant = FcVariant::kUnknown;
  std::array<char, 5> variant_text{};
  FcVersion version{};
  bool override_box_present = false;
  std::uint8_t box_count = 0;  ///< permanent ids in MSP_BOXIDS
  /// Position of override_box_id in MSP_BOXIDS (its bit in MSP_STATUS); kNoBox when absent.
  std::uint8_t override_box_index = 0xFF;
  static constexpr std::uint8_t kNoBox = 0xFF;
  std::uint32_t completed = 0;  ///< handshakes completed since init (more than 1: the FC was lost and found)
};

enum class StreamState : std::uint8_t {
  kIdentifying = 0,  ///< handshake not complete: nothing but handshake requests
  kSilent,           ///< not streaming RC (no command, fault, or waiting for good commands)
  kStreaming,        ///< sending the submitted stick values at rc_rate_hz
  kNeutral,          ///< failsafe: sending neutral values until the neutral period ends
};

/// Does the FC apply the values (checked against MSP_RC)?
enum class ApplyState : std::uint8_t {
  kUnknown = 0,  ///< no conclusive MSP_RC yet (or not streaming)
  kApplied,      ///< MSP_RC echoed deflected values: override on (or MSP is the receiver)
  kNotApplied,   ///< MSP_RC contradicts what was sent: "FC not using MSP" (override switch off or FC not configured)
};

/// The pilot's override switch as the FC reports it (MSP_STATUS mode flags).
enum class OverrideSwitch : std::uint8_t {
  kUnknown = 0,  ///< no MSP_STATUS yet, no override box, or its bit not in MSP_STATUS (iNav: beyond 32 boxes)
  kOn,
  kOff,
};

/// Why the link last left kStreaming.
enum class FailsafeReason : std::uint8_t {
  kNone = 0,
  kRadarTimeout,
  kStageError,
  kInvalidCommand,  ///< a value outside [rc_min_us, rc_max_us]
  kCommandStale,    ///< no submit() for command_timeout_ms
  kNoCommand,       ///< StickCommand::valid == false (not a fault: avoidance has nothing to say)
  kFcNotAnswering,
  kRadarFault,      ///< kFaultRadarFault from the application
  kFcErrorReply,    ///< the FC answered MSP_SET_RAW_RC with an error reply: it refuses the values
  kPortStalled,     ///< the FC port moved no byte for kTxStallUs with bytes queued
};

struct LinkCounters {
  std::uint32_t frames_sent = 0;          ///< every frame written
  std::uint32_t rc_frames_sent = 0;       ///< MSP_SET_RAW_RC with command values
  std::uint32_t neutral_frames_sent = 0;  ///< MSP_SET_RAW_RC with neutral values
  std::uint32_t requests_sent = 0;        ///< handshake requests and polls
  std::uint32_t rangefinder_sent = 0;
  std::uint32_t acks = 0;               ///< MSP_SET_RAW_RC acks (prove nothing by themselves)
  std::uint32_t replies = 0;            ///< other valid replies
  std::uint32_t error_replies = 0;      ///< '!' frames
  std::uint32_t unexpected_frames = 0;  ///< requests from the FC, replies nobody asked for
  std::uint32_t rx_gap_resets = 0;      ///< partial frames dropped after a line gap of kRxGapResetUs
  std::uint32_t malformed_replies = 0;  ///< replies too short or odd for their message
  std::uint32_t reply_timeouts = 0;
  std::uint32_t tx_refused = 0;        ///< a frame the port could not take whole (skipped, never split)
  std::uint32_t budget_deferrals = 0;  ///< polls postponed by the frame budget
  std::uint32_t failsafe_entries = 0;  ///< kStreaming -> kNeutral transitions
  std::uint32_t invalid_commands = 0;
  std::uint32_t stale_commands = 0;
  std::uint32_t faults_reported = 0;  ///< submit() calls with fault bits set
  std::uint32_t fc_lost = 0;          ///< "FC not answering" events
  std::uint32_t rc_rejected = 0;      ///< error replies to MSP_SET_RAW_RC (each a failsafe while streaming)
  std::uint32_t port_stalls = 0;      ///< the FC port stopped moving bytes (counted once per stall)
};

/// What the application gets back.
struct Telemetry {
  Attitude attitude{};
  std::uint64_t attitude_us = 0;  ///< receive time; 0 = never
  Altitude altitude{};
  std::uint64_t altitude_us = 0;
  RcChannels fc_rc{};  ///< last MSP_RC, the FC's internal order (roll, pitch, yaw, throttle, aux...)
  std::uint64_t fc_rc_us = 0;
  OverrideSwitch override_switch = OverrideSwitch::kUnknown;
  std::uint64_t status_us = 0;
  StreamState stream = StreamState::kIdentifying;
  ApplyState applied = ApplyState::kUnknown;
  FailsafeReason last_failsafe = FailsafeReason::kNone;
  bool fc_answering = false;
  /// kNotCommanded policy only: MSP_RC's throttle equals the placeholder while
  /// roll/pitch/yaw are applied: the FC's mask may include throttle (check it).
  bool throttle_placeholder_seen = false;
};

/// A frame that stops for this long mid-way is dropped (a reply arrives in
/// one burst: 200 bytes at 115200 baud take 17 ms, a byte 87 us).
inline constexpr std::uint64_t kRxGapResetUs = 3000;
/// The FC port is stalled when bytes are queued and none has left for this
/// long (a byte takes 87 us at 115200 baud, 1 ms at 9600). While stalled the
/// link writes nothing (a stalled UART would only pile up stale frames); at
/// most the frames written before it was noticed leave late, and neutral
/// frames for the whole neutral period follow them once the port moves again.
inline constexpr std::uint64_t kTxStallUs = 10000;

class FcLink {
 public:
  FcLink(hal::SerialPort& port, const hal::Clock& clock) noexcept : port_(port), clock_(clock) {}

  LinkStatus init(const LinkConfig& config) noexcept;
  /// Name of the config field init() rejected (nullptr after kOk).
  [[nodiscard]] const char* invalid_field() const noexcept { return invalid_field_; }

  /// Once per control step. `faults` is a LinkFault bit set.
  void submit(const avoidance::StickCommand& command, std::uint8_t faults) noexcept;
  /// Nearest obstacle ahead for MSP2_SENSOR_RANGEFINDER (when enabled);
  /// non-finite or negative distance = out of range.
  void set_rangefinder(float distance_m, std::uint8_t quality) noexcept;
  /// Reads and handles the FC's bytes, checks timeouts, writes at most one frame.
  void service() noexcept;

  [[nodiscard]] const Telemetry& telemetry() const noexcept { return telemetry_; }
  /// The channels of the last MSP_SET_RAW_RC sent, in the configured channel
  /// order; empty while the link is not streaming (or neutral).
  [[nodiscard]] std::span<const std::uint16_t> last_rc_sent() const noexcept {
    const bool sending = telemetry_.stream == StreamState::kStreaming || telemetry_.stream == StreamState::kNeutral;
    return {last_rc_.data(), sending && sent_count_ > 0U ? channel_count_ : 0U};
  }
  [[nodiscard]] const HandshakeInfo& handshake() const noexcept { return handshake_; }
  [[nodiscard]] const LinkCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] const ParserCounters& parser_counters() const noexcept { return parser_.counters(); }
  /// Channels in every MSP_SET_RAW_RC (up to the highest overridden one).
  [[nodiscard]] std::size_t channels_sent() const noexcept { return channel_count_; }
  /// True while the FC port is stalled (kTxStallUs without progress).
  [[nodiscard]] bool port_stalled() const noexcept { return port_stalled_; }

 private:
  struct Rpy {
    std::uint16_t roll_us = 0;
    std::uint16_t pitch_us = 0;
    std::uint16_t yaw_us = 0;
  };
  enum Poll : std::uint8_t { kPollAttitude = 0, kPollAltitude, kPollRc, kPollStatus, kPollRangefinder, kNumPolls };
  static constexpr std::size_t kHandshakeSteps = 4;

  void handle_frame(const Frame& f, bool error, std::uint64_t now_us) noexcept;
  void handle_handshake_reply(const Frame& f, bool error, std::uint64_t now_us) noexcept;
  void handle_rc_reply(std::span<const std::uint8_t> payload, std::uint64_t now_us) noexcept;
  void check_timeouts(std::uint64_t now_us) noexcept;
  void check_port(std::uint64_t now_us) noexcept;
  void enter_failsafe(FailsafeReason why, std::uint64_t now_us) noexcept;
  void update_stream(std::uint64_t now_us) noexcept;
  bool try_send_rc(std::uint64_t now_us) noexcept;
  bool try_send_request(std::uint64_t now_us) noexcept;
  bool request_allowed(std::uint64_t now_us) noexcept;
  bool send(std::uint16_t command, std::span<const std::uint8_t> payload, std::uint64_t now_us) noexcept;
  void restart_handshake(std::uint64_t now_us, std::uint64_t delay_us) noexcept;
  void build_channels(const Rpy& v, std::array<std::uint16_t, kMaxRcChannels>& out) const noexcept;

  hal::SerialPort& port_;
  const hal::Clock& clock_;
  LinkConfig config_{};
  bool ready_ = false;
  const char* invalid_field_ = nullptr;

  // Derived from the config.
  std::uint64_t rc_period_us_ = 0;
  std::array<std::uint64_t, kNumPolls> poll_period_us_{};
  std::size_t request_budget_ = 0;         // requests per sliding second (budget - rc rate)
  std::uint64_t request_interval_us_ = 0;  // requests evenly spaced: 1 s / request_budget_
  std::size_t channel_count_ = 0;
  std::size_t roll_index_ = 0, pitch_index_ = 0, yaw_index_ = 0, throttle_index_ = 0;

  Parser parser_{};
  HandshakeInfo handshake_{};
  Telemetry telemetry_{};
  LinkCounters counters_{};

  // Handshake.
  std::size_t hs_step_ = 0;
  std::uint8_t hs_attempts_ = 0;
  std::uint64_t hs_sent_us_ = 0;  // 0 = step not yet sent
  std::uint64_t hs_next_us_ = 0;  // earliest time for the next handshake request

  // Stream.
  Rpy command_{};
  std::uint16_t good_commands_ = 0;
  std::uint64_t last_submit_us_ = 0;
  bool submitted_ = false;
  std::uint64_t next_rc_due_us_ = 0;
  std::array<std::uint16_t, kMaxRcChannels> last_rc_{};  ///< channels of the last RC frame sent
  std::uint64_t neutral_until_us_ = 0;
  std::array<Rpy, 2> sent_history_{};  // [0] newest RC values written, [1] the one before
  std::size_t sent_count_ = 0;

  // Polls and the request budget.
  std::array<std::uint64_t, kNumPolls> poll_due_us_{};
  std::array<std::uint64_t, kNumPolls> poll_pending_since_us_{};  // 0 = no reply awaited
  std::array<std::uint64_t, kMaxMspFramesPerSecond> request_times_us_{};
  std::size_t request_head_ = 0;
  std::uint64_t last_tx_us_ = 0;
  bool any_tx_ = false;
  std::uint64_t last_request_us_ = 0;
  bool any_request_ = false;
  std::uint64_t last_rx_us_ = 0;
  std::uint64_t last_byte_us_ = 0;
  std::array<Rpy, 2> verify_expect_{};
  std::size_t verify_expect_count_ = 0;
  std::uint8_t mismatches_ = 0;

  // The FC port's progress (stall detection).
  std::size_t tx_free_max_ = 0;     ///< the largest tx_free() seen: the empty queue
  std::size_t tx_free_last_ = 0;    ///< tx_free() after the last check or write
  std::uint64_t tx_progress_us_ = 0;  ///< last time a byte left (or the queue was empty)
  bool port_stalled_ = false;

  std::int32_t rangefinder_mm_ = -1;
  std::uint8_t rangefinder_quality_ = 0;
};

}  // namespace radavoid::fw::msp
