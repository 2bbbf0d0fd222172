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
};

/// Percentile p of `values` (unsorted; empty gives 0).
double percentile(std::vector<double> values, double p);
BatchStats batch_stats(const std::vector<TrialRow>& rows);
/// The batch's summary.json: set, mode, seed, counts, success rate and the
/// clearance figures, one object and a newline.
void write_batch_summary_json(std::ostream& os, const std::string& set, const std::string& mode,
                              unsigned long long seed, const BatchStats& s);

int sim_main(int argc, const char* const argv[]);

}  // namespace radavoid::tools
