#pragma once
/// @file
/// The calibrated profile: a receiver and a scene that imitate the public
/// Position2Go recordings (docs/simulation.md, "Calibration against real
/// recordings"), for tests and `radavoid_sim_stats`. Not the closed loop's
/// default (SimParams{}): see the docs for why and for the figures.
///
/// Receiver: the default one [rec] (DC offsets, leakage, flat tops at 13.5
/// and 4050) with the whole noise floor from the receiver's thermal noise:
/// at the recordings' gain (PGA x16) their floor of 2.9 codes rms per channel
/// is k T0 F fs at F = 12 dB behind 44.7 dB of voltage gain before the PGA,
/// so baseband_gain_db = 18.7 and no extra IF noise. The echoes then have
/// the amplitudes a physical RCS gives at that gain; the recordings' main
/// echo (227 codes per channel at 2.2 m in the unsaturated frame) is 4 m^2.
///
/// Scene: a room (the recordings' scenes are undocumented; static echoes at
/// 2.2, 3.5, 4.7 and 6.6 m within 3 dB of one another in the unsaturated one):
/// the radar level at 1 m over the floor, a partition 2.4 m wide at 6.6 m,
/// three static objects at 2.2, 3.5 and 4.7 m, and the room's content: 60
/// objects of 0.15 m^2 x (R / 3 m)^2 mean RCS over 1.5 to 15 m inside the beam (the
/// recordings' zero-Doppler column stays 30 to 50 dB over the map median out
/// to 15 m: something reflects out there).
/// kSaturated adds a strong reflector at 3.0 m on boresight (the saturated
/// recordings' main echo: 3.07, 2.20, 3.45, 3.00 m), so strong that the IF
/// chain saturates on about a quarter of the codes.
#include <cstdint>

#include "hal/radar_front_end.hpp"
#include "sim/scene.hpp"
#include "sim/sim_params.hpp"

namespace radavoid::sim {

enum class RecordingScene : std::uint8_t {
  kUnsaturated,  ///< like f763d0d2
  kSaturated,    ///< like cb2db2dd, 51a42d64, d8580731, 66fb6426
};

/// RCS of the strong reflector of kSaturated [m^2] (a trihedral corner of
/// about 0.25 m edge has this at 24 GHz).
inline constexpr double kRecordingStrongReflectorRcsM2 = 25.0;
inline constexpr double kRecordingStrongReflectorRangeM = 3.0;

[[nodiscard]] SimParams recording_params();
/// The recordings' ramp as the repository reads them (16 x 64, default timing), PGA x16.
[[nodiscard]] hal::RadarConfig recording_radar_config();
/// The PGA gain code each kind was recorded at: 4 (x16) for the unsaturated
/// frame; 5 (x32) for the saturated ones, whose noise off zero Doppler is 5 to
/// 7 dB over the unsaturated frame's (the IF noise at twice the gain; their
/// flat tops, where the chain's noise is cut off, hold 0.5 codes rms).
[[nodiscard]] std::uint8_t recording_pga_gain_code(RecordingScene kind);
[[nodiscard]] Scene recording_scene(RecordingScene kind);
/// At rest at (0, 0, 1 m), looking along +x.
[[nodiscard]] VehicleState recording_vehicle();

}  // namespace radavoid::sim
