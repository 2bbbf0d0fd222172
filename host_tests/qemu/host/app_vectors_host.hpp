#pragma once
/// @file
/// The host's side of the application's host-versus-Cortex-M4F check
/// (host_tests/qemu/app_vectors.hpp has the format and the shared driver):
/// making a stimulus from a closed-loop run, running it through the host
/// build of the application on the emulated HAL, and comparing two results
/// files. Used by the tool radavoid_app_vectors and by its tests.
#include <cstdint>
#include <string>
#include <vector>

#include "dsp/cfar.hpp"

namespace radavoid::test::app_vectors {

struct GenerateOptions {
  std::uint32_t frames = 60;  ///< radar frames (50 ms each at the default frame period)
  std::uint64_t seed = 1;     ///< the radar simulator's noise
  /// The detector of the run (and of the configuration in the stimulus). The
  /// row scan (kDopplerRow) comes with its stages' keys as docs/method.md
  /// measures it (tracker.birth_min_snr_db = world.occupancy_min_snr_db = 20)
  /// and a wall across the view beyond the poles, so that extent cells are
  /// part of what is compared.
  dsp::CfarKind cfar_kind = dsp::CfarKind::kCellAveraging;
};

/// A closed loop (scene simulator, the application on the emulated HAL, the
/// iNav flight-controller model and the vehicle) flying at two poles; every
/// frame delivered and every byte the FC model sent, with their times.
bool generate_stimulus(const GenerateOptions& options, std::vector<std::uint8_t>& stimulus, std::string& error);

/// The stimulus through a fresh host application (EmulatedRadarFrontEnd,
/// EmulatedSerialPort, EmulatedClock): the results file's bytes.
bool run_on_host(const std::vector<std::uint8_t>& stimulus, std::vector<std::uint8_t>& results, std::string& error);

/// A copy of the stimulus in which frame `frame_index` has every code's
/// least significant bit flipped (for the check that a difference is seen).
bool perturb_frame(const std::vector<std::uint8_t>& stimulus, std::uint32_t frame_index,
                   std::vector<std::uint8_t>& perturbed, std::string& error);

struct CompareReport {
  bool equal = false;
  std::vector<std::string> mismatches;  ///< the first few, one line each
  std::uint32_t frames = 0;
  std::uint32_t detections = 0;
  std::uint32_t extent_detections = 0;       ///< of those, extent cells (row scan: along a wall's ridge)
  std::uint32_t confirmed_track_frames = 0;  ///< sum over frames of confirmed tracks
  std::uint32_t avoiding_frames = 0;
  std::uint32_t saturated_frames = 0;  ///< frames the detector flagged saturated (flat tops)
  std::uint32_t valid_commands = 0;
  std::uint64_t fc_bytes = 0;
  std::uint64_t log_bytes = 0;
  bool log_identical = false;
  float max_track_diff = 0.0F;    ///< largest |a - b| of any track float (0 when they agree)
  float max_command_diff = 0.0F;  ///< largest |a - b| of any command float (0 when they agree)
  std::uint32_t track_floats_not_bitwise = 0;
};

/// Compares the host's results (`expected`) with the target's (`actual`):
/// every frame record; detections, tracks and commands bit for bit (no
/// tolerance: the libraries compute the same IEEE operations on both); the FC
/// bytes with their times, the log stream and the health counters byte for
/// byte.
CompareReport compare_results(const std::vector<std::uint8_t>& expected, const std::vector<std::uint8_t>& actual);

}  // namespace radavoid::test::app_vectors
