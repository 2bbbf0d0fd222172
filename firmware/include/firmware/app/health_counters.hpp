#pragma once
/// @file
/// The health counters: one table (kHealthCounters) of every counter the
/// board keeps (the application's, the radar front end's and the FC link's
/// fault counters), with its id in the log's health records, its name (the
/// `health` reply's "name=value" and the host's health.csv) and where its
/// value lives. The health record, the health reply, the log decoder's names
/// and health.csv are all made from it, so every counter is reported
/// everywhere. Ids are never reused; a new counter takes the next id.

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "common/capacities.hpp"
#include "firmware/msp/link.hpp"
#include "hal/radar_front_end.hpp"

namespace radavoid::fw {

/// The application's health counters (never reset while running); each is in kHealthCounters.
struct AppHealth {
  std::uint32_t frames = 0;           ///< frames taken from the front end
  std::uint32_t frames_rejected = 0;  ///< the detector refused the frame (size, codes, clipped, silent)
  std::uint32_t stage_errors = 0;     ///< tracker, planner or shaper refused their input
  std::uint32_t radar_timeouts = 0;   ///< no frame for two frame periods (counted once per outage)
  std::uint32_t commands = 0;         ///< valid commands handed to the link
  std::uint32_t no_commands = 0;      ///< "no command" handed to the link
  std::uint32_t avoiding_frames = 0;
  std::uint32_t ego_from_radar = 0;        ///< frames whose own velocity came from the radar estimate
  std::uint32_t log_records = 0;           ///< log records written
  std::uint32_t log_dropped = 0;           ///< log records dropped (the log port was full)
  std::uint32_t events = 0;                ///< event records made (handshake results, configuration source)
  std::uint32_t frames_missed = 0;         ///< frames missing between two frames' timestamps (> 1.5 periods apart)
  std::uint32_t stuck_channel_frames = 0;  ///< frames rejected because an ADC channel was constant (stuck_adc_channel)
  std::uint32_t nonfinite_outputs = 0;     ///< a stage's output held a NaN or infinity (that stage started afresh)
  std::uint32_t radar_faults = 0;    ///< chip faults or overruns the front end reported (each a faulted control step)
  std::uint32_t radar_restarts = 0;  ///< the front end programmed again after a chip fault
  std::uint32_t radar_restart_failures = 0;  ///< reprogramming refused (retried every frame period)
  // The host link (commands and raw-frame recording on the log port).
  std::uint32_t host_commands = 0;         ///< valid command frames handled
  std::uint32_t host_bad_frames = 0;       ///< command frames ignored (CRC, COBS, type, overlong)
  std::uint32_t host_replies_dropped = 0;  ///< replies the port never took
  std::uint32_t reconfigurations = 0;      ///< configurations applied by `set` / `defaults`
  std::uint32_t reconfigure_frames_skipped =
      0;                    ///< frames not processed while re-configuring or saving (no command to the FC meanwhile)
  std::uint32_t saves = 0;  ///< successful `save`s
  std::uint32_t frames_recorded = 0;  ///< raw-frame records sent
  std::uint32_t record_dropped = 0;   ///< frames not recorded: the port had no room (or a reply was waiting)
  std::uint32_t record_errors = 0;    ///< frames not recorded: too large, bad, or a broken record
  std::uint32_t gain_changes = 0;     ///< IF gain changes by the AGC (radar reconfigured)
  // Part "sat" of issue 16: saturation inside the ADC range.
  std::uint32_t saturated_frames = 0;  ///< frames with flat tops (the receiver chain saturated inside the ADC range)
  // Part "movers" of issue 17: the tracker's counters (tracking::TrackerCounters), added up frame by frame
  // (the tracker's own restart at every configuration).
  std::uint32_t tracker_extent_cells = 0;     ///< Detection::extent cells: no track input (the world model's)
  std::uint32_t tracker_births_on_ridge = 0;  ///< unassigned hits marked bearing_ambiguous: no birth
};

/// Health counter ids in the log's health records (kHealthCounters[id - 1]).
enum HealthId : std::uint8_t {
  kHealthFrames = 1,
  kHealthFramesRejected,
  kHealthStageErrors,
  kHealthRadarTimeouts,
  kHealthCommands,
  kHealthNoCommands,
  kHealthAvoiding,
  kHealthLogDropped,
  kHealthRadarOverruns,
  kHealthRadarChipFaults,
  kHealthMspFramesSent,
  kHealthMspRepliesOk,
  kHealthMspFailsafes,
  kHealthFramesMissed,
  kHealthStuckChannelFrames,
  kHealthNonFiniteOutputs,
  kHealthRadarFaults,
  kHealthRadarRestarts,
  kHealthMspErrorReplies,
  kHealthMspRcRejected,
  kHealthMspFcLost,
  kHealthMspPortStalls,
  kHealthMspTxRefused,
  kHealthHostCommands,
  kHealthReconfigurations,
  kHealthReconfigureSkipped,
  kHealthFramesRecorded,
  kHealthRecordDropped,
  kHealthRecordErrors,
  kHealthEgoFromRadar,
  kHealthLogRecords,
  kHealthEvents,
  kHealthRadarRestartFailures,
  kHealthHostBadFrames,
  kHealthHostRepliesDropped,
  kHealthSaves,
  kHealthGainChanges,
  // Part "sat" of issue 16.
  kHealthSaturatedFrames,
  // Part "movers" of issue 17.
  kHealthTrackerExtentCells,
  kHealthTrackerBirthsOnRidge,
};

/// One health counter: its id, its name and where its value lives (a member
/// of the application's, the radar's or the link's counters).
struct HealthCounterInfo {
  enum class Source : std::uint8_t { kApp, kRadar, kLink };
  std::uint8_t id;
  std::string_view name;
  Source source;
  union {
    std::uint32_t AppHealth::*app;
    std::uint32_t hal::RadarHealth::*radar;
    std::uint32_t msp::LinkCounters::*link;
  };
  constexpr HealthCounterInfo(std::uint8_t i, std::string_view n, std::uint32_t AppHealth::*m) noexcept
      : id(i), name(n), source(Source::kApp), app(m) {}
  constexpr HealthCounterInfo(std::uint8_t i, std::string_view n, std::uint32_t hal::RadarHealth::*m) noexcept
      : id(i), name(n), source(Source::kRadar), radar(m) {}
  constexpr HealthCounterInfo(std::uint8_t i, std::string_view n, std::uint32_t msp::LinkCounters::*m) noexcept
      : id(i), name(n), source(Source::kLink), link(m) {}

  [[nodiscard]] constexpr std::uint32_t value(const AppHealth& a, const hal::RadarHealth& r,
                                              const msp::LinkCounters& l) const noexcept {
    switch (source) {
      case Source::kApp:
        return a.*app;
      case Source::kRadar:
        return r.*radar;
      case Source::kLink:
        return l.*link;
    }
    return 0;
  }
};

/// Every counter, in id order: the order of the health record and of the
/// `health` reply.
inline constexpr HealthCounterInfo kHealthCounters[] = {
    {kHealthFrames, "frames", &AppHealth::frames},
    {kHealthFramesRejected, "rejected", &AppHealth::frames_rejected},
    {kHealthStageErrors, "stage_errors", &AppHealth::stage_errors},
    {kHealthRadarTimeouts, "radar_timeouts", &AppHealth::radar_timeouts},
    {kHealthCommands, "commands", &AppHealth::commands},
    {kHealthNoCommands, "no_commands", &AppHealth::no_commands},
    {kHealthAvoiding, "avoiding", &AppHealth::avoiding_frames},
    {kHealthLogDropped, "log_dropped", &AppHealth::log_dropped},
    {kHealthRadarOverruns, "radar_overruns", &hal::RadarHealth::overruns},
    {kHealthRadarChipFaults, "chip_faults", &hal::RadarHealth::chip_faults},
    {kHealthMspFramesSent, "msp_sent", &msp::LinkCounters::frames_sent},
    {kHealthMspRepliesOk, "msp_replies", &msp::LinkCounters::replies},
    {kHealthMspFailsafes, "msp_failsafes", &msp::LinkCounters::failsafe_entries},
    {kHealthFramesMissed, "frames_missed", &AppHealth::frames_missed},
    {kHealthStuckChannelFrames, "stuck_channel", &AppHealth::stuck_channel_frames},
    {kHealthNonFiniteOutputs, "nonfinite", &AppHealth::nonfinite_outputs},
    {kHealthRadarFaults, "radar_faults", &AppHealth::radar_faults},
    {kHealthRadarRestarts, "radar_restarts", &AppHealth::radar_restarts},
    {kHealthMspErrorReplies, "msp_errors", &msp::LinkCounters::error_replies},
    {kHealthMspRcRejected, "msp_rc_rejected", &msp::LinkCounters::rc_rejected},
    {kHealthMspFcLost, "msp_fc_lost", &msp::LinkCounters::fc_lost},
    {kHealthMspPortStalls, "msp_port_stalls", &msp::LinkCounters::port_stalls},
    {kHealthMspTxRefused, "msp_tx_refused", &msp::LinkCounters::tx_refused},
    {kHealthHostCommands, "host_commands", &AppHealth::host_commands},
    {kHealthReconfigurations, "reconfigurations", &AppHealth::reconfigurations},
    {kHealthReconfigureSkipped, "reconfig_skipped", &AppHealth::reconfigure_frames_skipped},
    {kHealthFramesRecorded, "recorded", &AppHealth::frames_recorded},
    {kHealthRecordDropped, "record_dropped", &AppHealth::record_dropped},
    {kHealthRecordErrors, "record_errors", &AppHealth::record_errors},
    {kHealthEgoFromRadar, "ego_from_radar", &AppHealth::ego_from_radar},
    {kHealthLogRecords, "log_records", &AppHealth::log_records},
    {kHealthEvents, "events", &AppHealth::events},
    {kHealthRadarRestartFailures, "restart_failures", &AppHealth::radar_restart_failures},
    {kHealthHostBadFrames, "host_bad_frames", &AppHealth::host_bad_frames},
    {kHealthHostRepliesDropped, "replies_dropped", &AppHealth::host_replies_dropped},
    {kHealthSaves, "saves", &AppHealth::saves},
    {kHealthGainChanges, "gain_changes", &AppHealth::gain_changes},
    // Part "sat" of issue 16.
    {kHealthSaturatedFrames, "saturated", &AppHealth::saturated_frames},
    // Part "movers" of issue 17: the tracker's.
    {kHealthTrackerExtentCells, "extent_cells_skipped", &AppHealth::tracker_extent_cells},
    {kHealthTrackerBirthsOnRidge, "births_on_ridge", &AppHealth::tracker_births_on_ridge},
};
inline constexpr std::size_t kHealthCounterCount = sizeof(kHealthCounters) / sizeof(kHealthCounters[0]);
static_assert(kHealthCounterCount <= kMaxHealthCounters, "a health record holds every counter");
static_assert(kHealthCounterCount == kHealthTrackerBirthsOnRidge, "one entry per id");
static_assert(sizeof(AppHealth) == 30 * sizeof(std::uint32_t),
              "a new AppHealth counter needs its kHealthCounters entry");
inline constexpr bool health_ids_in_order() noexcept {
  for (std::size_t i = 0; i < kHealthCounterCount; ++i) {
    if (kHealthCounters[i].id != i + 1) return false;
  }
  return true;
}
static_assert(health_ids_in_order(), "kHealthCounters[id - 1] has that id");

/// A counter's name by its id in a health record ("" for an id this firmware does not know).
[[nodiscard]] constexpr std::string_view health_counter_name(std::uint8_t id) noexcept {
  return id >= 1 && id <= kHealthCounterCount ? kHealthCounters[id - 1].name : std::string_view{};
}

}  // namespace radavoid::fw
