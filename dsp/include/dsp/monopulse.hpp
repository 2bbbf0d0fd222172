#pragma once
/// @file
/// The detector's bearing (dsp::Detector composes the stages): phase monopulse
/// at a hit's cell. Signal convention (docs/interfaces.md): psi_rx2 - psi_rx1 =
/// 2 pi d sin(theta) / lambda with theta positive to the left, so the phase
/// difference is arg(X2 * conj(X1)) (docs/method.md writes arg(X1 * conj(X2)), the
/// opposite sign; docs/interfaces.md is the contract).

#include <cstddef>
#include <cstdint>

#include "common/capacities.hpp"

namespace radavoid::dsp {

/// The bearing in [-pi/2, pi/2] - angle offset from the two RX channels' cube
/// words (packed q15, the same scale) of one cell:
/// asin(clamp(arg(X2 conj(X1)) lambda / (2 pi d), -1, 1)) - angle_offset_deg (in rad).
[[nodiscard]] float monopulse_bearing_rad(std::uint32_t x1, std::uint32_t x2, float wavelength_m, float rx_spacing_m,
                                          float angle_offset_deg) noexcept;

/// One reflector, or several at one bearing, gives X2 = g e^{j psi} X1 in every
/// cell of its main lobe (g the RX gain ratio, 1 by design); reflectors at two
/// bearings in one cell (two walls of a corridor at one range and Doppler)
/// give a bearing between them, and their channels do not fit one bearing:
/// their amplitudes differ, or (at slightly different ranges) their phase
/// difference changes from one range cell to the next. The misfit over the
/// hit's range cell b and one neighbour (b - 1 or b + 1) at its Doppler bin,
/// with R = sum of [X1 X2]^H [X1 X2]: 1 - 2 |R12| / (R11 + R22), 0 for one
/// bearing and equal gains. Above this for both neighbours it is ambiguous
/// (one neighbour may hold another reflector's main lobe: a pole 1.5 cells
/// nearer, at another bearing, is not this cell's). 0.05 passes an RX gain
/// mismatch up to 2.7 dB. Measured in the closed loop (docs/method.md): of
/// the row scan's peaks within 5 m in four `room` trials, 1.3 % of those
/// below it are more than 0.5 m from any surface, 25 % of those above it.
inline constexpr float kMaxBearingMisfit = 0.05F;

/// True when neither pair of the hit's range cell and a neighbour fits one
/// bearing (kMaxBearingMisfit). `rx1`: the cube word (packed q15) of RX1 at the hit's
/// kept bin b and Doppler bin, RX2 `rx2_offset` words later, the next kept bin
/// `bin_stride` words later (b - 1 and b + 1 must exist); `scale`: the cube
/// word to map unit factors [bin][rx] at b (value_scale, power_map.hpp).
[[nodiscard]] bool monopulse_ambiguous(const std::uint32_t* rx1, std::size_t rx2_offset, std::size_t bin_stride,
                                       const float (*scale)[kNumRx]) noexcept;

}  // namespace radavoid::dsp
