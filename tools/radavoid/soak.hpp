#pragma once
/// @file
/// `radavoid sim --soak N`: N frames through the closed loop (scene simulator,
/// the firmware's application, the flight-controller model, the vehicle),
/// randomised trials back to back, one injected fault per trial (every kind
/// of the emulated HAL's and the FC model's fault knobs in turn, and trials
/// without a fault), with invariants checked on what leaves the firmware:
///  - the FC receives only whole, valid MSP frames;
///  - every RC value lies inside [rc_min_us, rc_max_us], the throttle channel
///    is the placeholder, the channel count is the configured one;
///  - every non-neutral RC frame carries the sticks of a command the
///    application computed at most command_timeout_ms + one RC period before
///    it arrived (never a stale one), and every valid command is finite;
///  - every injected fault is detected (its counter moves) within its bound
///    (a stalled port: within kTxStallUs and a tick of holding a byte, since
///    a stall shows only when the link has something to send);
///    from then on the FC gets neutral frames only, none after the neutral
///    period while the fault lasts, and streaming resumes after it clears;
///  - the FC model's queue, the FC port's queue and the process's resident
///    memory stay bounded; the log's health counters never go backwards.
/// Host only.

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "firmware/config/config.hpp"
#include "sim/scenario.hpp"

namespace radavoid::tools {

/// The faults the soak run injects, one per trial, in this order.
enum class SoakFault : std::uint8_t {
  kNone = 0,
  kMissingFrames,
  kOverrun,
  kStuckChannel,
  kSaturatedAdc,
  kChipReset,
  kPortStall,
  kFcSilent,
  kFcErrorReplies,
  kNanInStage,
  kCount,
};
[[nodiscard]] const char* soak_fault_name(SoakFault f) noexcept;
inline constexpr std::size_t kSoakFaultKinds = static_cast<std::size_t>(SoakFault::kCount);

struct SoakOptions {
  std::uint64_t frames = 1'000'000;
  std::uint64_t seed = 1;
  sim::ScenarioSet set = sim::ScenarioSet::kPaper;
  bool inject_faults = true;
  /// Longest trial in seconds (0: the scenario's duration); CI's short soak
  /// uses 8 s so that every fault kind comes round in a few seconds.
  double max_trial_s = 0.0;
  /// Checks the checker: writes one MSP_SET_RAW_RC frame with made-up values
  /// straight onto the FC port (bypassing the firmware) in the first trial;
  /// the run must report it as a violation.
  bool inject_foreign_rc_frame = false;
  /// Runs only this trial of the sequence (same scenario, fault and schedule
  /// as in the whole run): how a reported violation is looked at alone.
  std::optional<std::uint64_t> only_trial;
};

struct SoakReport {
  std::uint64_t frames = 0;  ///< radar frames made by the simulator
  std::uint64_t frames_processed = 0;
  std::uint64_t trials = 0;
  std::uint64_t succeeded = 0;
  std::uint64_t collided = 0;
  double host_seconds = 0.0;
  std::uint64_t rc_frames = 0;            ///< MSP_SET_RAW_RC frames the FC received
  std::uint64_t neutral_frames = 0;       ///< of which neutral
  std::uint64_t delayed_after_stall = 0;  ///< command frames queued before a port stall was noticed, delivered late
  std::array<std::uint64_t, kSoakFaultKinds> injected{};
  std::array<std::uint64_t, kSoakFaultKinds> detected{};
  std::array<std::uint64_t, kSoakFaultKinds> resumed{};
  std::array<std::uint64_t, kSoakFaultKinds> resume_not_checked{};  ///< the trial ended too soon after the fault
  std::uint64_t worst_detection_us[kSoakFaultKinds] = {};
  /// Application and link counters summed over the trials.
  std::vector<std::pair<std::string, std::uint64_t>> health;
  std::size_t max_fc_backlog = 0;
  std::size_t max_fc_port_queue = 0;
  long rss_first_trial_kb = 0;
  long rss_end_kb = 0;
  bool rss_checked = false;  ///< not under AddressSanitizer (its quarantine keeps freed memory)
  std::uint64_t violations = 0;
  std::vector<std::string> first_violations;  ///< the first few, one line each
};

/// Runs the soak; `progress(frames_done)` is called after every trial.
/// Returns false (with `error`) when the configuration is refused.
bool run_soak(const SoakOptions& options, const fw::config::FirmwareConfig& config, SoakReport& report,
              std::string& error, const std::function<void(std::uint64_t)>& progress = {});

/// The report as text (what `radavoid sim --soak` prints and writes to soak.txt).
std::string format_soak_report(const SoakOptions& options, const SoakReport& report);

}  // namespace radavoid::tools
