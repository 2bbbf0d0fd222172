#pragma once
/// @file
/// Every parameter of the radar scene simulator, in one place, with its unit
/// and its default. Host-only code (tools/): it never runs on the board.
///
/// Where the default comes from:
///  - [cfg]  the frame geometry and ramp come from hal::RadarConfig (the same
///           struct the board's driver gets), not from here;
///  - [P2G]  Position2Go facts (docs/position2go.md, docs/method.md): RX spacing 6.22 mm,
///           HPBW 76 x 19 deg, PGA112 x1..x128, 12-bit VADC, IF biased at
///           mid-scale of a 3.3 V reference;
///  - [typ]  typical values of the BGT24MTR12 class of 24 GHz transceivers
///           (TX power, conversion gain, noise figure) and of indoor clutter:
///           order-of-magnitude defaults, to be calibrated against recordings;
///  - [rec]  measured on the public Position2Go recordings (docs/simulation.md,
///           "Calibration against real recordings": the figures and how each
///           was measured; the recordings themselves are not in the repository).
///
/// Coordinate frames (docs/interfaces.md):
///  - arena (world): x, y horizontal, z up, metres; yaw about +z, counter-clockwise.
///  - body: x forward, y left, z up. Attitude: yaw (about z, positive left turn),
///    pitch (positive nose up), roll (positive right side down).
///  - radar: the body frame pitched up by `tilt_up_deg` about body y; x is the
///    antenna boresight. Bearing (azimuth) positive to the left.

#include <array>
#include <cstdint>

namespace radavoid::sim {

/// Where the radar sits on the vehicle and how it looks.
struct RadarMountParams {
  double forward_offset_m = 0.10;  ///< antenna phase centre ahead of the vehicle's reference point [typ]
  double up_offset_m = 0.0;        ///< antenna phase centre above the vehicle's reference point
  double tilt_up_deg = 10.0;       ///< boresight above the body x axis (issue 4 default)
  double rx_spacing_m = 0.00622;   ///< RX1 (left, +y) to RX2 (right, -y) spacing, board v1.2 [P2G]
};

/// Antenna pattern of each antenna (TX and both RX have the same one). A
/// separable Gaussian main lobe in azimuth and elevation of the radar frame:
/// one-way power gain g = exp(-4 ln2 ((az/HPBW_az)^2 + (el/HPBW_el)^2)), so
/// g = 1/2 at half the HPBW; floored at `sidelobe_floor_db`, and at
/// `back_floor_db` behind the antenna plane. The echo gets g_tx * g_rx.
struct AntennaParams {
  double hpbw_azimuth_deg = 76.0;    ///< [P2G]
  double hpbw_elevation_deg = 19.0;  ///< [P2G]
  double peak_gain_dbi = 12.0;       ///< [typ] ~ 0.5 * 41253 / (76 * 19) deg^2 ~ 11.6 dBi
  double sidelobe_floor_db = -25.0;  ///< one-way, relative to the peak [typ]
  double back_floor_db = -35.0;      ///< one-way, for directions behind the antenna [typ]
};

/// Transmitter, receiver, IF chain and ADC.
/// Amplitude chain: a return of power P_r [W] at the antenna gives per I/Q
/// channel a peak voltage sqrt(2 * P_r * R_ref) * g_conv * g_bb * g_pga at the
/// ADC; thermal noise gives sigma = g * sqrt(k T0 F fs R_ref) per channel, so
/// the SNR per complex sample is P_r / (k T0 F fs).
struct ReceiverParams {
  double tx_power_dbm = 11.0;             ///< BGT24MTR12 class PA output [typ]
  double conversion_gain_db = 26.0;       ///< LNA + mixer voltage gain, RF to IF [typ]
  double baseband_gain_db = 0.0;          ///< fixed IF amplification before the PGA112
  double noise_figure_db = 12.0;          ///< receiver SSB noise figure [typ]
  double noise_temperature_k = 290.0;     ///< T0
  double reference_impedance_ohm = 50.0;  ///< R_ref for power <-> voltage
  double adc_reference_v = 3.3;           ///< VADC full scale [P2G]
  double if_bias_v = 1.65;                ///< mid-scale bias of the IF [P2G]
  /// VADC's own noise, per sample, in LSB: what is left on the recordings'
  /// flat tops, where the IF chain's noise is cut off (0.52 to 0.56 codes rms
  /// from chirp to chirp with the quantisation; 0.45 without) [rec].
  double adc_noise_rms_codes = 0.45;
  bool thermal_noise_enabled = true;  ///< false: no random noise at all (tests of the deterministic part)
  /// Static DC offset of each ADC channel (RX1 I, RX1 Q, RX2 I, RX2 Q), in LSB.
  std::array<double, 4> dc_offset_codes = {14.0, -9.0, 6.0, -17.0};
  /// Noise of the IF amplifiers (PGA112 and the op-amps around it) at the ADC,
  /// rms codes per channel at PGA x16, scaled with the PGA gain: with the RF
  /// chain's thermal noise and the ADC's own it makes the real board's noise
  /// floor (about 2.9 codes rms per channel at x16) [rec].
  double if_noise_rms_codes_x16 = 2.75;
  /// TX-to-RX leakage: the transmitter's own signal reaching the mixers
  /// through the antennas' coupling and the chip, a very near static echo
  /// (delay of `leakage_range_m`, far below one range cell: its beat is a
  /// fraction of a cycle per chirp, so it shows as a DC that bends a little
  /// over the chirp). Given as what the channel means show: the leakage's I and
  /// Q averaged over a chirp (RX1 I, RX1 Q, RX2 I, RX2 Q) in codes at PGA x16,
  /// before the I/Q imbalance; scaled with the PGA gain, present only while
  /// the TX transmits, the same on every chirp (the recordings' per-chirp means
  /// vary by 0.2 to 0.9 codes rms: the noise's share). With dc_offset_codes
  /// and the default imbalance it gives the channel means of the real
  /// recordings' unsaturated frame (+45, -118, +49, +73 codes from mid-scale) [rec].
  std::array<double, 4> leakage_iq_codes_x16 = {31.0, -106.5, 43.0, 93.2};
  /// Equivalent range of the leakage path (half its extra length over the
  /// mixer's reference path: antenna coupling, near reflections of the board's
  /// surroundings). Not resolvable in the recordings (0.75 m range cells); their
  /// near-range cell (0.19 m, zero Doppler, 46.3 dB over the map median in the
  /// unsaturated frame) gives it: the calibrated profile with the measured
  /// chirp means reaches 46.1 dB at 0.26 m (45.6 at 0.25, 46.5 at 0.27; seeds
  /// 1 and 7), so 0.26 m [rec]. Its remainder after the per-chirp mean lies in
  /// the first range bins at zero Doppler (about 47 dB over the board's noise
  /// in bin 1); the detector's leakage guard (dsp/range_stage.hpp, with the
  /// same path) takes it out (docs/simulation.md, "The closed loop and the
  /// leakage's path"). The calibrated profile and the closed loop both use
  /// 0.26 m, the detector's default guard the same path. At most 0.3 m.
  double leakage_range_m = 0.26;
  /// Where the IF chain saturates before the ADC's rails: codes below
  /// saturation_low_codes (above saturation_high_codes) sit on a flat top at
  /// that level plus the ADC's noise. Position2Go: 12..15 and 4048..4052 [rec].
  /// 0 and 4095: only the rails.
  double saturation_low_codes = 13.5;
  double saturation_high_codes = 4050.0;
  /// I/Q imbalance per RX: Q' = (1 + e) * (Q cos(phi) + I sin(phi)), with
  /// 20 log10(1 + e) = iq_gain_imbalance_db and phi = iq_phase_imbalance_deg.
  std::array<double, 2> iq_gain_imbalance_db = {0.3, -0.2};
  std::array<double, 2> iq_phase_imbalance_deg = {2.0, -1.5};
  /// RX2 relative to RX1 (trace lengths, mixer spread): a board's calibration
  /// offset. Added to the geometric phase difference; 0 = the ideal convention.
  double rx2_phase_offset_deg = 0.0;
  double rx2_gain_offset_db = 0.0;
  /// Board wiring (docs/interfaces.md: handled by the firmware's `iq_swap`,
  /// `rx_swap`): I and Q swapped on both RX, RX1 and RX2 swapped.
  bool wiring_iq_swapped = false;
  bool wiring_rx_swapped = false;
};

/// Distributed clutter (the floor, the diffuse part of walls).
/// The floor is a world-fixed grid of cells, each a scatterer with a complex
/// Gaussian amplitude fixed per cell and seed (Rayleigh clutter), mean RCS
/// sigma0 * area with the constant-gamma model sigma0 = gamma * sin(grazing).
/// Clutter cells are synthesised on an oversampled fast-time frequency grid
/// (see if_synthesizer.hpp): their beat frequency is exact to fs / (N * oversampling).
struct ClutterParams {
  bool floor_enabled = true;
  double floor_gamma_db = -20.0;    ///< indoor floor (concrete, linoleum) [typ]
  double floor_cell_m = 0.7;        ///< grid spacing of the floor cells (several per range-azimuth resolution cell)
  double floor_max_range_m = 10.0;  ///< cells farther from the radar are ignored
  double wall_gamma_db = -10.0;     ///< diffuse part of walls [typ]
  double wall_cell_m = 0.5;         ///< grid spacing of wall cells (along and up)
  double wall_max_range_m = 15.0;
  std::uint32_t oversampling = 4;  ///< fast-time frequency grid: fs / (N * oversampling), power of two
};

/// Walking person (body plus limb micro-Doppler). A torso, a head, two arms
/// and two legs as point scatterers; limbs swing as pendulums about shoulder
/// and hip at the stride frequency, scaled with walking speed.
struct PersonParams {
  double torso_rcs_m2 = 0.5;  ///< [typ] human at 24 GHz ~ 0.3..1 m^2
  double head_rcs_m2 = 0.05;
  double arm_rcs_m2 = 0.05;  ///< each
  double leg_rcs_m2 = 0.12;  ///< each
  double height_m = 1.75;
  double stride_frequency_hz = 0.9;  ///< gait cycles per second at `nominal_speed_mps`
  double nominal_speed_mps = 1.4;
  double leg_swing_deg = 30.0;  ///< amplitude at the nominal speed
  double arm_swing_deg = 25.0;
};

/// Everything the simulator needs besides hal::RadarConfig and the scene.
struct SimParams {
  RadarMountParams mount{};
  AntennaParams antenna{};
  ReceiverParams receiver{};
  ClutterParams clutter{};
  PersonParams person{};
  /// Line-of-sight occlusion: a scatterer (point or clutter cell) whose straight
  /// path to the radar crosses a pole or a wall below its top is not seen.
  /// Geometric shadowing only: no diffraction, no multipath.
  bool occlusion_enabled = true;
  /// A pole returns a specular glint plus a diffuse part. The glint is one
  /// point on the surface nearest the radar, at the radar's height (clamped to
  /// the pole): the stationary-phase point of a smooth cylinder, whose first
  /// Fresnel zone makes its coherent echo. The diffuse part (roughness, seams,
  /// edges) is `pole_points_around` x `pole_points_up` points on the visible
  /// surface, phi = +-60 deg about the glint, shares proportional to cos(phi).
  double pole_diffuse_fraction = 0.3;    ///< share of the pole's RCS in the diffuse points, 0..1
  std::uint32_t pole_points_around = 5;  ///< 1..kMaxPolePointsAround
  std::uint32_t pole_points_up = 3;      ///< 1..kMaxPolePointsUp
  double pole_point_spacing_up_m = 0.3;  ///< vertical spacing of the diffuse points around the radar's height
};

inline constexpr std::uint32_t kMaxPolePointsAround = 16;
inline constexpr std::uint32_t kMaxPolePointsUp = 16;

}  // namespace radavoid::sim
