#pragma once
/// @file
/// One raw frame (12-bit codes, chirps x 2 RX x I/Q) to a bounded list of
/// detections: per-chirp DC removal, window, q15 block-floating-point range
/// FFT (optional zero padding), optional static-clutter removal, window and
/// Doppler FFT for the range bins between min_range_m and max_range_m, power
/// map (|X1|^2 + |X2|^2), detection (the row scan of cfar.hpp by default:
/// peaks over the range row's median, extents of walls; or a 2-D CFAR),
/// sub-bin interpolation in range and Doppler, bearing by phase monopulse at
/// the peak cell.
///
/// Each stage has its own header and source file, and Detector composes them
/// in this order: range_stage.hpp, doppler_stage.hpp, power_map.hpp, the
/// scan in cfar.hpp, interpolation.hpp (sub-bin range and Doppler; the
/// range bias below about 3 m is described there), monopulse.hpp (the bearing
/// and its sign convention). Detector holds their tables and buffers.
///
/// Signal convention (docs/interfaces.md): x = I + jQ, beat frequency f_b = 2RS/c
/// at positive frequency, the phase of an approaching target decreases from
/// chirp to chirp (positive radial velocity = receding); the bearing's sign
/// is in monopulse.hpp.

#include <cstddef>
#include <cstdint>
#include <span>

#include "common/capacities.hpp"
#include "dsp/cfar.hpp"
#include "dsp/detection.hpp"
#include "dsp/doppler_stage.hpp"
#include "dsp/fft.hpp"
#include "dsp/interpolation.hpp"
#include "dsp/monopulse.hpp"
#include "dsp/power_map.hpp"
#include "dsp/range_stage.hpp"
#include "dsp/window.hpp"

namespace radavoid::dsp {

/// A raw frame, in the layout of hal::RadarFrontEnd (chirp-major; per chirp
/// [RX1 I][RX1 Q][RX2 I][RX2 Q] blocks of samples_per_chirp codes, 0..4095).
struct FrameView {
  std::span<const std::uint16_t> codes;
  std::uint16_t chirps_per_frame = 0;
  std::uint16_t samples_per_chirp = 0;
  std::uint32_t sequence = 0;
  std::uint64_t timestamp_us = 0;
};

/// Future configuration values (key `clutter_removal`): off, frame_mean, exponential.
enum class ClutterRemoval : std::uint8_t {
  kOff = 0,
  kFrameMean,    ///< subtract each range bin's mean over the frame's chirps
  kExponential,  ///< subtract a background averaged across frames (clutter_alpha)
};

/// The detector's configuration. Each field's key name, range and meaning:
/// kDetectorKeys and kDetectorGeometryLimits (dsp/detector_keys.hpp); the
/// comments here give only the rules that join fields. validate() checks all.
/// Defaults: docs/interfaces.md's configuration.
struct DetectorConfig {
  std::uint16_t chirps_per_frame = 16;                   ///< chirps_per_frame: power of two
  std::uint16_t samples_per_chirp = 64;                  ///< samples_per_chirp: power of two
  std::uint32_t sample_rate_hz = 213333;                 ///< sample_rate_hz: (N - 1) / fs <= chirp time
  std::uint32_t chirp_time_us = 300;                     ///< chirp_time_us
  std::uint32_t chirp_repetition_us = 500;               ///< chirp_repetition_us: >= chirp_time_us
  std::uint64_t start_frequency_hz = 24'025'000'000ULL;  ///< start_frequency_hz
  std::uint32_t bandwidth_hz = 200'000'000;              ///< bandwidth_hz
  float rx_spacing_m = 0.00622F;                         ///< rx_spacing_m
  float angle_offset_deg = 0.0F;                         ///< angle_offset_deg: subtracted from the measured bearing
  bool iq_swap = false;                                  ///< iq_swap: x = Q + jI instead of I + jQ
  bool rx_swap = false;                                  ///< rx_swap: the frame's second RX block is RX1

  WindowKind range_window = WindowKind::kHann;                ///< range_window
  WindowKind doppler_window = WindowKind::kHann;              ///< doppler_window
  float chebyshev_sidelobe_db = kDefaultChebyshevSidelobeDb;  ///< chebyshev_sidelobe_db: for chebyshev windows
  std::uint8_t range_zero_padding = 1;                        ///< range_zero_padding: samples x padding <= 512
  ClutterRemoval clutter_removal = ClutterRemoval::kOff;      ///< clutter_removal
  float clutter_alpha = 0.1F;                                 ///< clutter_alpha: background update weight per frame

  CfarKind cfar_kind =
      CfarKind::kCellAveraging;         ///< cfar_kind: ca (the closed loop's default, see docs/method.md), os, row
  std::uint8_t cfar_guard_range = 1;    ///< cfar_guard_range: cells each side
  std::uint8_t cfar_train_range = 4;    ///< cfar_train_range: cells each side
  std::uint8_t cfar_guard_doppler = 1;  ///< cfar_guard_doppler: cells each side
  std::uint8_t cfar_train_doppler = 2;  ///< cfar_train_doppler: cells each side; 1 <= 2 (train sums) <= max
  float cfar_pfa = 1.0e-4F;             ///< cfar_pfa: false-alarm probability per cell
  float cfar_os_rank = 0.75F;           ///< cfar_os_rank: OS rank as a fraction of the training cells
  float min_range_m = 0.3F;             ///< min_range_m
  float max_range_m = 15.0F;            ///< max_range_m: > min_range_m, <= c fs / (4 S) (half the complex band)
  float max_clipped_fraction = 0.05F;   ///< max_clipped_fraction: more clipped codes reject the frame
  // Saturation inside the ADC range (range_stage.hpp): a channel's codes within
  // flat_top_tolerance_codes of its own extreme, more than flat_top_min_share of
  // its samples, that extreme at least flat_top_min_swing_codes from its mean.
  std::uint16_t flat_top_tolerance_codes = 4;     ///< flat_top_tolerance_codes
  float flat_top_min_share = 0.05F;               ///< flat_top_min_share: of one channel's samples, at one extreme
  std::uint16_t flat_top_min_swing_codes = 1024;  ///< flat_top_min_swing_codes: extreme minus the channel's mean
  // TX-to-RX leakage guard (range_stage.hpp; parts "near" and "leak" of issue 16).
  float leakage_range_m = 0.26F;  ///< leakage_range_m: the leakage path (0.26 m measured, default), 0 = no guard
  float leakage_guard_db = 6.0F;  ///< leakage_guard_db: margin over the leakage's remainder
};

enum class [[nodiscard]] DetectorStatus : std::uint8_t{
    kOk = 0,
    kInvalidConfig,      ///< a DetectorConfig field is out of range (validate())
    kWorkspaceTooSmall,  ///< init(): the workspace spans are smaller than required_*()
    kNotInitialised,     ///< process() before a successful init()
    kWrongFrameSize,     ///< geometry or code count differs from the configuration
    kInvalidCodes,       ///< a code above 4095 (not a 12-bit ADC value)
    kClippedFrame,       ///< more than max_clipped_fraction of the codes at 0 or 4095 (incl. all-zero frames)
    kSilentFrame,        ///< every channel constant: no signal and no noise (dead front end)
};

/// Checks every field; kOk or kInvalidConfig.
[[nodiscard]] DetectorStatus validate(const DetectorConfig& config) noexcept;

/// Derived figures of a configuration (valid only for a validated one).
struct DetectorGeometry {
  std::uint32_t range_fft_points = 0;    ///< samples x zero padding
  std::uint32_t doppler_fft_points = 0;  ///< max(chirps, 16)
  std::uint32_t first_bin = 0;           ///< first range bin kept (one margin bin below min range)
  std::uint32_t range_bins = 0;          ///< range bins kept (min..max range plus margins)
  float range_bin_m = 0.0F;              ///< range per FFT bin
  float velocity_bin_mps = 0.0F;         ///< radial velocity per Doppler bin
  float wavelength_m = 0.0F;             ///< at the centre of the ramp
};
[[nodiscard]] DetectorGeometry geometry(const DetectorConfig& config) noexcept;

/// Working memory the caller provides (static buffers on the board), sized by
/// these functions for the configuration.
[[nodiscard]] std::size_t required_sample_words(const DetectorConfig& config) noexcept;
[[nodiscard]] std::size_t required_cells(const DetectorConfig& config) noexcept;
/// Workspace for any valid configuration (the largest required_*()): for
/// callers that size their buffers once, at compile time.
inline constexpr std::size_t kMaxDetectorSampleWords =
    kMaxDetectorRangeBins * kNumRx *
        (kMaxChirpsPerFrame > kMinDopplerFftPoints ? kMaxChirpsPerFrame : kMinDopplerFftPoints) +
    kMaxRangeFftPoints;
inline constexpr std::size_t kMaxDetectorCells =
    2U * kMaxDetectorRangeBins *
        (kMaxChirpsPerFrame > kMinDopplerFftPoints ? kMaxChirpsPerFrame : kMinDopplerFftPoints) +
    kMaxDetectorRangeBins * kNumRx * 2U;

struct DetectorWorkspace {
  std::span<std::uint32_t> samples;  ///< range-Doppler cube and FFT buffer (packed q15)
  std::span<float> cells;            ///< power map, its sorting copy, clutter background
};

/// Counters since init() (never reset while running).
struct DetectorCounters {
  std::uint32_t frames_processed = 0;
  std::uint32_t wrong_size = 0;
  std::uint32_t invalid_codes = 0;
  std::uint32_t clipped_frames = 0;
  std::uint32_t silent_frames = 0;
  std::uint32_t detections_dropped = 0;
  std::uint32_t saturated_frames = 0;  ///< accepted frames with flat tops or codes on the rails
  std::uint32_t coarse_ranges = 0;     ///< FrameStats::coarse_ranges summed
};

/// A saturated frame's peaks given the full range refinement (the periodogram
/// steps of interpolation.hpp): its nearest and its strongest. Its other peaks
/// (harmonics of the clipped echo, intermodulation, weaker echoes) get the
/// three-point offset alone, counted in FrameStats::coarse_ranges: clipping
/// keeps the beat frequency, so the nearest range is measured as on a clean
/// frame, and the frame's cost stays bounded however many harmonics pass.
inline constexpr std::size_t kMaxRefinedSaturatedPeaks = 2;

class Detector {
 public:
  /// Validates the configuration, designs the windows, computes the CFAR factor
  /// (numerical for OS-CFAR: a few ms on the target) and takes the workspace.
  DetectorStatus init(const DetectorConfig& config, DetectorWorkspace workspace) noexcept;

  /// Forgets what earlier frames left behind, cheaply (a few instructions),
  /// for recovery inside the frame loop: the exponential clutter background
  /// (ClutterRemoval::kExponential) is marked empty, so the next accepted frame
  /// starts it afresh from its own means, exactly as the first frame after
  /// init() does, and the learnt TX-to-RX leakage (LeakageEstimate) is
  /// forgotten (the power guard stands in until it is learnt again). Nothing
  /// else carries over from one frame to the next (every
  /// other buffer is rewritten by each frame before it is read), so after
  /// reset() the same frames give the same detections and power map, bit for
  /// bit, as after a fresh init() with the same configuration and workspace.
  /// What stays: the configuration, the workspace, everything init() designed
  /// or computed (windows and their scaled tables, the CFAR factor, the FFT
  /// output plan, interpolation phases) and the counters (still since init()).
  /// Before a successful init() it does nothing (process() still answers
  /// kNotInitialised).
  void reset() noexcept;

  /// Processes one frame. On any status but kOk `out` holds no detections
  /// (count 0) and its stats say what was seen; never allocates.
  DetectorStatus process(const FrameView& frame, DetectionList& out) noexcept;

  [[nodiscard]] const DetectorCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] const DetectorGeometry& derived() const noexcept { return geom_; }
  /// The power map of the last processed frame (LSB^2 of the windowed 2-D DFT
  /// of the codes, |X1|^2 + |X2|^2), [range bin - first_bin][Doppler bin].
  [[nodiscard]] std::span<const float> power_map() const noexcept;

 private:
  /// The stages after the Doppler stage (power map, CFAR scan, interpolation,
  /// monopulse) for one accepted frame.
  void detect(DetectionList& out) noexcept;
  /// A saturated frame without a CFAR hit: its strongest cell (detector.cpp).
  void strongest_cell(DetectionList& out) const noexcept;
  /// The range offset of peak (b, m) without the refinement steps (detector.cpp).
  [[nodiscard]] float coarse_range_offset(const SpectrumView& spectrum, std::uint32_t b,
                                          std::uint32_t m) const noexcept;

  DetectorConfig config_{};
  DetectorGeometry geom_{};
  bool ready_ = false;
  unsigned range_log2_ = 0;
  unsigned doppler_log2_ = 0;
  float alpha_ = 0.0F;
  float range_sidelobe_ratio_ = 0.0F;  ///< sidelobe masks of the row scan (cfar.hpp)
  float doppler_sidelobe_ratio_ = 0.0F;
  unsigned n_train_ = 0;
  unsigned os_rank_ = 0;
  bool background_valid_ = false;
  std::uint32_t cut_first_ = 0;  ///< first / last cell under test (indices into the kept bins)
  std::uint32_t cut_last_ = 0;
  DetectorCounters counters_{};
  std::span<std::uint32_t> cube_{};  ///< [bin][rx][doppler]
  std::span<std::uint32_t> fft_{};   ///< range FFT buffer
  std::span<float> map_{};
  std::span<float> sort_{};
  std::span<float> background_{};  ///< [bin][rx][re, im]
  std::int16_t range_window_[kMaxSamplesPerChirp]{};
  /// The range window times 2^(16 - s) for each input shift s (range_stage.hpp).
  std::int32_t range_window_scaled_[kRangeWindowShifts * kMaxSamplesPerChirp]{};
  std::int16_t doppler_window_[kMaxChirpsPerFrame]{};
  FftOutput range_outputs_[kMaxDetectorRangeBins]{};     ///< the kept range bins, planned for cfft_q15_pruned
  std::uint16_t range_kind_end_[4]{};                    ///< the plan's kind_end (the plan is rebuilt per frame:
                                                         ///< it refers to range_outputs_, a copied Detector's own)
  std::uint8_t doppler_position_[kMaxChirpsPerFrame]{};  ///< bit-reversed position of each Doppler bin
  float value_scale_[kMaxDetectorRangeBins][kNumRx]{};   ///< 2^(Doppler exponent) per kept bin and RX
  std::int8_t chirp_exponent_[kMaxChirpsPerFrame][kNumRx]{};
  std::int8_t doppler_exponent_[kMaxDetectorRangeBins][kNumRx]{};
  CellValue tap_phase_[2 * kRangeTaps + 1]{};            ///< cos, sin of pi j / range points
  CellValue doppler_tap_phase_[2 * kDopplerTaps + 1]{};  ///< cos, sin of pi l / Doppler points
  int frame_exponent_ = 0;
  std::uint32_t overflow_events_ = 0;  ///< saturations in this frame (FFTs cannot saturate; see fft.cpp)
  int clutter_shift_ = 0;
  bool saturated_ = false;              ///< this frame saturated: the strongest cell stands in for an empty CFAR list
  LeakageGuard leakage_guard_{};        ///< designed at init() (range_stage.hpp)
  std::uint32_t chirp_mean_power_ = 0;  ///< this frame's (RangeStageResult), the leakage's scale
  LeakageEstimate leakage_estimate_{};  ///< learnt over frames (range_stage.hpp); reset() forgets it
};

}  // namespace radavoid::dsp
