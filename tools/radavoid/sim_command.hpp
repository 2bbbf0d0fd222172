#pragma once
/// @file
/// `radavoid sim`: the closed loop. The scene simulator makes the IF samples,
/// the firmware's application runs on them, its MSP bytes drive the
/// flight-controller model and the vehicle, and the vehicle moves in the scene.

#include <cstddef>
#include <iosfwd>
#include <string>
#include <vector>

namespace radavoid::tools {

/// One trial of a batch, as trials.csv holds it.
struct TrialRow {
  bool succeeded = false;
  bool collided = false;
  bool reached_goal = false;
  double min_clearance_m = 0.0;
  bool goal_reachable = true;  ///< false: a dead end, success is stopping without contact
  double time_ratio = 0.0;     ///< time to the goal / sim::straight_line_time_s (when reached_goal)
  int side_switches = 0;       ///< sim::SideSwitchCounter over the trial
  double wait_s = 0.0;         ///< time slower than 0.2 m/s after first flying faster (stop-and-go)
};

/// A batch's figures: counts and the distribution of the per-trial minimum
/// clearance (percentiles by linear interpolation between order statistics,
/// p in [0, 100]: position (n - 1) p / 100 of the sorted values).
struct BatchStats {
  std::size_t trials = 0;
  std::size_t succeeded = 0;
  std::size_t collisions = 0;
  std::size_t reached_goal = 0;
  double clearance_min_m = 0.0;
  double clearance_p5_m = 0.0;
  double clearance_p50_m = 0.0;
  double clearance_p95_m = 0.0;
  /// Successful trials that reached the goal, and those of them within
  /// sim::kOnTimeFactor of the straight flight's time.
  std::size_t succeeded_at_goal = 0;
  std::size_t on_time = 0;
  /// The side switches of all trials together.
  std::size_t side_switches = 0;
  /// The waits (TrialRow::wait_s) of all trials together, and the trials that waited 1 s or more.
  double wait_s = 0.0;
  std::size_t waited = 0;
  /// Trials whose goal is unreachable (dead ends), and those that ended
  /// without contact.
  std::size_t dead_ends = 0;
  std::size_t dead_ends_stopped = 0;
};

/// Percentile p of `values` (unsorted; empty gives 0).
double percentile(std::vector<double> values, double p);
BatchStats batch_stats(const std::vector<TrialRow>& rows);
/// The batch's summary.json: set, mode, seed, counts, success rate, the
/// clearance figures, the on-time share, side switches per trial and the dead
/// ends, one object and a newline.
void write_batch_summary_json(std::ostream& os, const std::string& set, const std::string& mode,
                              unsigned long long seed, const BatchStats& s);

int sim_main(int argc, const char* const argv[]);

}  // namespace radavoid::tools
