#pragma once
/// @file
/// The detector's first stage (dsp::Detector composes the stages): per chirp
/// and RX, DC removal, range window, q15 conversion and the pruned range FFT,
/// whose kept bins go straight into the range-Doppler cube; on the way it
/// checks the codes (12 bit, clipping, a dead front end).
///
/// Scaling: with d the largest |code - mean| of the chirp's I and Q (d < 2^b),
/// (code - mean) * w >> s with s = min(14, b + 3) is below 2^(b + 15 - s), so
/// the FFT input has at least s - b bits of headroom (3 for every b <= 11, so
/// for every code deviation below 2048: a weak chirp keeps its precision
/// without a normalising pass, a saturated one's first stages need no extra
/// halving pass); the chirp's exponent counts the 12 - s bits it was scaled up
/// by (negative: scaled down). The cube word of a
/// kept bin is then X / 2^(chirp exponent), X the windowed DFT of the codes
/// minus their mean (times the chirp's Doppler weight / 32768 when no clutter
/// removal is configured: the Doppler stage then has nothing left to weight).

#include <cstddef>
#include <cstdint>
#include <span>

#include "common/capacities.hpp"
#include "dsp/detection.hpp"
#include "dsp/fft.hpp"

namespace radavoid::dsp {

struct DetectorConfig;
struct DetectorGeometry;

/// The range window is kept times 2^(16 - s) for each input shift
/// s = kMinRangeShift..kMaxRangeShift (s = 3 only for a constant chirp, whose
/// products are 0 with any table): SMULWB / SMULWT of these with a code
/// difference give (d * w) >> s.
inline constexpr unsigned kMinRangeShift = 4;
inline constexpr unsigned kMaxRangeShift = 14;
/// The shift the chirp exponent is counted from (the cube's unit: 2^3 times the codes' with a q15 window).
inline constexpr unsigned kReferenceRangeShift = 12;
inline constexpr std::size_t kRangeWindowShifts = kMaxRangeShift - kMinRangeShift + 1;

/// The exponent of a chirp that is all zeros (constant, or left out): below any real one.
inline constexpr int kNoChirpExponent = -100;

/// What Detector::init designed for the range stage.
struct RangeStageTables {
  const std::int32_t* window_scaled = nullptr;   ///< kRangeWindowShifts tables of samples_per_chirp
  const std::int16_t* doppler_window = nullptr;  ///< chirps_per_frame q15 weights
  FftOutputPlan plan{};                          ///< the kept range bins, slots into the cube
  unsigned range_log2 = 0;                       ///< log2 of the range FFT points
};

/// What the range stage saw in the codes.
struct RangeStageResult {
  std::uint32_t signal = 0;    ///< non-zero unless every channel of every chirp is constant
  std::uint32_t ored = 0;      ///< the largest codes OR-ed (a bit above 11 means an invalid code)
  std::uint32_t clipped = 0;   ///< codes at 0 or 4095
  std::uint32_t flat_top = 0;  ///< codes on flat tops inside the range (see range_stage())
  /// The last chirp's four channel means minus mid-scale (2048), squared and
  /// summed, codes^2: the leakage's scale (LeakageGuard).
  std::uint32_t chirp_mean_power = 0;
};

/// Runs the range stage over one frame of config.chirps_per_frame x
/// samples_per_chirp x 4 codes (the layout of FrameView). `fft_buffer` holds
/// geometry.range_fft_points words; `cube` is [range bin][rx][Doppler point],
/// chirp c of each row written (the Doppler points past the chirps are not
/// touched); chirp_exponent[c][rx] receives each chirp's exponent
/// (kNoChirpExponent for an all-zero one). A chirp with an invalid code is
/// skipped (the frame is rejected), as is the transform of a chirp of Doppler
/// weight 0 when no clutter mean needs it (its bins are written as 0).
///
/// Saturation inside the ADC range: a receiver chain saturates before the
/// converter's rails (the Position2Go's at codes 12..15 and 4048..4052), so the
/// codes pile up on flat tops that count_clipped never sees. Per ADC channel
/// over the frame: the codes within config.flat_top_tolerance_codes of the
/// channel's own lowest (highest) code form a flat top when they are more than
/// config.flat_top_min_share of its codes and that extreme lies at least
/// config.flat_top_min_swing_codes below (above) the channel's mean; `flat_top`
/// counts their codes (codes on the rails stay in `clipped` only). The
/// channels' sums and extremes come from the stage's own block scans; the
/// count is made only when some chirp swings that far from its mean (a compare
/// on every other frame), by a second read of that frame's codes (and of the
/// blocks before the first that swings, for their extremes).
RangeStageResult range_stage(const DetectorConfig& config, const DetectorGeometry& geometry,
                             const RangeStageTables& tables, const std::uint16_t* codes, std::uint32_t* fft_buffer,
                             std::uint32_t* cube, std::int8_t (*chirp_exponent)[kNumRx]) noexcept;

/// The TX-to-RX leakage guard (docs/method.md, "Leakage"). The leakage is a
/// static echo at a path far below one range cell (the Position2Go's at most
/// config.leakage_range_m = 0.25 m, bounded by the public recordings), the same
/// on every chirp, so it dominates each channel's chirp mean. The per-chirp mean
/// removal takes out its DC but leaves a remainder in the first range bins at
/// zero Doppler (bin 1, 0.5..0.75 m, the strongest, about 47 dB over the
/// board's noise; bin 4 still 12 dB) that the CFAR would report as a static
/// object and whose cells would sit in the training cells of every cell up
/// to 5 bins away. The remainder of a path of leakage_range_m per unit power
/// of the chirp mean is known from the windows alone: remainder[bin][Doppler
/// 0, +1, -1], in the power map's unit per code^2, designed at init() for the
/// bins below kLeakageMapBins. Off (enabled false) with leakage_range_m 0 or
/// with clutter removal (its background holds the static leakage already).
/// How far (power ratio, 2 dB) a Doppler +-1 cell may stand over its bin's
/// Doppler 0 cell times the Doppler window's ratio and still be the leakage's
/// spill (LeakageGuard::spill_below).
inline constexpr float kLeakageSpillTolerance = 1.585F;
/// The widest Doppler span the guard covers (cells 0, +-1 .. +-this): half the
/// smallest Doppler FFT less one, so the cells a cleared one takes its level
/// from (span + 1) are never the span's own. A static echo's Doppler main lobe
/// (the window's, LeakageGuard::doppler_span) is about that wide at the
/// fewest chirps (8, zero-padded to 16): Chebyshev 100 dB +-6.3 cells (its
/// null), Hann +-4.
inline constexpr std::uint32_t kLeakageMaxDopplerSpan = static_cast<std::uint32_t>(kMinDopplerFftPoints) / 2U - 1U;
/// The guard's Doppler cells: index 0 Doppler 0, 2m - 1 Doppler +m, 2m Doppler -m.
inline constexpr std::uint32_t kLeakageDopplerCells = 2U * kLeakageMaxDopplerSpan + 1U;
struct LeakageGuard {
  /// Predicted cell power per unit chirp-mean power, per Doppler cell (index
  /// 0, then +1, -1, +2, -2, ...: kLeakageDopplerCells), up to doppler_span.
  float remainder[kLeakageMapBins][kLeakageDopplerCells] = {};
  float clear_below[kLeakageMapBins][kLeakageDopplerCells] = {};  ///< a cell under this (per unit) is cleared:
                                                                  ///< margin x remainder in the bins below
                                                                  ///< kLeakageGuardBins, the remainder beyond
  /// Doppler +-m (index 2m - 1, 2m): a cell is cleared only under this times its
  /// bin's Doppler 0 cell (the Doppler window's ratio of a static echo, times
  /// kLeakageSpillTolerance): a mover at Doppler +-m stands above its bin's
  /// leakage spill and keeps its cell (only the prediction is subtracted).
  float spill_below[kLeakageDopplerCells] = {};
  float margin = 0.0F;  ///< 10^(leakage_guard_db / 10)
  /// The Doppler window's transform at each Doppler cell over its value at 0
  /// (re, im): a static echo's cube value at Doppler +-m is its value at 0
  /// times this.
  float doppler_ratio[kLeakageDopplerCells][2] = {};
  /// The Doppler cells +-1 .. +-doppler_span the guard works on besides 0: the
  /// Doppler window's main lobe (a static echo's cells up to the first null of
  /// the window's transform, found on a quarter-cell grid), at least 1 and at most
  /// kLeakageMaxDopplerSpan. Hann and rectangular windows at 16 chirps: 1
  /// (Hann's null at 2); Blackman 2; Blackman-Harris 3; Chebyshev
  /// 60 dB at 16 chirps 2 (its null at 2.5 cells), 100 dB 3. A cleared cell
  /// takes the lower of its bin's Doppler +-(doppler_span + 1) cells.
  std::uint32_t doppler_span = 1U;
  /// The leakage's cube value at Doppler 0 per unit complex chirp mean (re,
  /// im; |shape|^2 = remainder[b][0]) in the bins below kLeakageGuardBins: a
  /// frame whose chirp means were removed before the detector (LeakageScale)
  /// gives the leakage's level as the fit of its cells to this shape.
  float shape[kLeakageGuardBins][2] = {};
  float shape_inv_norm = 0.0F;  ///< 1 / the sum of |shape|^2 over the kept bins below kLeakageGuardBins
  bool enabled = false;         ///< leakage_range_m > 0 and no clutter removal
};
/// Designs the guard for the windows the stages apply (`range_window`,
/// `doppler_window`: the detector's q15 tables, at least samples_per_chirp and
/// chirps_per_frame long; a Chebyshev window is read from its table). Returns
/// false for a guard that is on but could not act (no finite, positive
/// remainder at Doppler 0 below kLeakageGuardBins): init() refuses that
/// configuration instead of running with a guard that does nothing.
[[nodiscard]] bool design_leakage_guard(const DetectorConfig& config, const DetectorGeometry& geometry,
                                        std::span<const std::int16_t> range_window,
                                        std::span<const std::int16_t> doppler_window, LeakageGuard& guard) noexcept;
/// The shortest leakage path a guard may be designed for (0 turns it off):
/// a nearer path is a DC the chirp mean takes out whole, and its remainder
/// underflows the guard's float tables (at 1e-30 m every one was 0).
inline constexpr float kMinLeakageRange_m = 0.01F;

/// Takes the predicted leakage out of the power map before the CFAR scan, so
/// that neither the scan's cell under test nor its training cells hold it.
/// The prediction is the guard's table times the frame's own chirp-mean power
/// (RangeStageResult::chirp_mean_power: the channels' DC offsets and near
/// echoes add to it, so it is an upper bound of the leakage's share). Per cell
/// of bins below kLeakageMapBins at Doppler 0 and +-1 .. +-doppler_span: under
/// margin x the prediction (bins below kLeakageGuardBins; the prediction itself
/// beyond, where it is small) the cell is the leakage and is cleared (it takes
/// the lower of its bin's Doppler +-(doppler_span + 1) cells, past the Doppler
/// window's main lobe: a noise level, not a hole in the training cells around
/// it); else the
/// prediction is subtracted (down to that level at most). So a near object stronger than the margin over
/// the leakage stays (one nearer than the path: its own mean then dominates
/// and its power grows faster with its range than the leakage's, 0.4 m: 7.7 dB
/// over a 0.25 m path's), the leakage's remainder is no detection, and no
/// cell near it is masked. Returns the number of cells cleared; `map` is the
/// power map ([bin - first_bin][Doppler]).
/// Bins whose guarded cells it leaves alone (bit b - first_bin:
/// cancel_leakage() took their leakage out of the cube already).
/// `power`: the leakage's scale, code^2 (the frame's chirp-mean power, or
/// LeakageScale::power where the chirp means were removed).
std::uint32_t subtract_leakage(const DetectorGeometry& geometry, const LeakageGuard& guard, float power, float* map,
                               std::uint32_t cancelled_bins = 0U) noexcept;

/// The leakage as the frames show it, learnt over frames (state that outlives
/// a frame; Detector::reset() forgets it). The leakage is the one echo whose
/// complex cube value at Doppler 0 stays the same from frame to frame (a fixed
/// path and gain): a mover's, or any echo's while the vehicle moves, turns its
/// phase between frames (0.3 m/s: 15 rad per 50 ms frame), so a slow average
/// of the frames whose value stays within kLeakageTolerance of the average is
/// the leakage's alone, and a near mover cannot bias it (it only holds the
/// average). A chirp-mean power (the power guard's scale, which a near mover
/// or a DC offset raises but a gain step moves by 6 dB) outside
/// kLeakageGainStep of the one learnt with forgets it.
struct LeakageEstimate {
  float re[kLeakageGuardBins][kNumRx] = {};  ///< the leakage's cube value at Doppler 0, the power map's unit
  float im[kLeakageGuardBins][kNumRx] = {};
  float mean_power = 0.0F;                           ///< the chirp-mean power it was learnt with
  std::uint8_t confidence[kLeakageGuardBins] = {};   ///< consistent frames, at most kLeakageHoldFrames
  std::uint8_t held_frames[kLeakageGuardBins] = {};  ///< frames since the last consistent one
  std::uint8_t off_gain_frames = 0;                  ///< frames in a row with the chirp-mean power off
};
/// A cell within this power ratio of the estimate (-10 dB) is the leakage's.
inline constexpr float kLeakageTolerance = 0.1F;
/// The estimate's averaging weight per consistent frame.
inline constexpr float kLeakageAverageWeight = 0.125F;
/// Consistent frames before the estimate is used; frames it is held while
/// something else stands in its cell (5 s at 20 frames/s: a walker passing
/// close), after which a cell the power guard explains seeds it afresh.
inline constexpr std::uint8_t kLeakageSeedFrames = 3;
inline constexpr std::uint8_t kLeakageHoldFrames = 100;
/// A chirp-mean power more than this factor from the learnt one (4.5 dB; a
/// PGA step is 6 dB, a near walker moved it by up to 3 dB) starts over.
inline constexpr float kLeakageGainStep = 2.8F;

/// Recordings whose chirp means the recording driver removed (the ODA data
/// set's radar.csv; its reader puts mid-scale back): every channel's mean
/// within a code of 2048, a chirp-mean power of at most this. A raw frame
/// never has one so low: the Position2Go's DC offsets alone give hundreds of
/// code^2 at any gain, its leakage about 23 000 at PGA x16.
inline constexpr std::uint32_t kLeakageMeansRemovedPower = 4U;
/// Such a frame's leakage level: the Doppler 0 cells of the bins below
/// kLeakageGuardBins fitted to LeakageGuard::shape per RX (least squares), when
/// the fit leaves at most this share of their power (-20 dB: the leakage and
/// noise leave -30 dB or less; an echo at 0.42 m or farther alone leaves more,
/// 0.75 m -13 dB; the shapes of paths 0.26 and R m, Hann, 16 x 64).
inline constexpr float kLeakageShapeTolerance = 0.01F;

/// The scale cancel_leakage() took the frame's leakage by, for
/// subtract_leakage(): the frame's chirp-mean power; for a frame whose chirp
/// means were removed (kLeakageMeansRemovedPower), the power of the chirp
/// means its cells fit (kLeakageShapeTolerance), else the one the estimate was
/// learnt with (0 before one was).
struct LeakageScale {
  std::uint32_t cancelled_bins = 0U;  ///< bins cancelled (bit b - first_bin), which subtract_leakage() leaves alone
  float power = 0.0F;                 ///< code^2
  bool means_removed = false;         ///< the frame's chirp means were removed before the detector
};

/// The cube of one accepted frame, as the power map reads it.
struct LeakageCube {
  std::uint32_t* cube = nullptr;                            ///< [bin][rx][Doppler position]
  const std::uint8_t* doppler_position = nullptr;           ///< per Doppler bin
  const std::int8_t (*doppler_exponent)[kNumRx] = nullptr;  ///< per kept bin and RX
  int frame_exponent = 0;
};
/// Takes the learnt leakage (LeakageEstimate) out of the cube's cells at
/// Doppler 0 and +-1 .. +-doppler_span of the bins below kLeakageGuardBins, in complex values,
/// so that the power map, the interpolation and the monopulse see what else
/// is there (a near object or mover keeps its own power, phase and bearing;
/// the power guard's margin cleared a walker within 6 dB of the leakage).
/// `learn`: the frame may update the estimate (not a saturated frame). Seeds
/// the estimate from a frame whose Doppler 0 cell the power guard explains
/// (under margin x its prediction), uses it after kLeakageSeedFrames
/// consistent frames. A frame whose chirp means were removed gives no power
/// guard to seed from: its scale is the fit of its cells to the leakage's
/// shape (LeakageScale), and only a frame that fits seeds. Returns the bins
/// cancelled and the scale.
LeakageScale cancel_leakage(const DetectorGeometry& geometry, const LeakageGuard& guard, std::uint32_t chirp_mean_power,
                            bool learn, const LeakageCube& cube, LeakageEstimate& estimate) noexcept;

}  // namespace radavoid::dsp
