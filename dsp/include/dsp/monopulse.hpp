#pragma once
/// @file
/// The detector's bearing (dsp::Detector composes the stages): phase monopulse
/// at a hit's cell. Signal convention (docs/interfaces.md): psi_rx2 - psi_rx1 =
/// 2 pi d sin(theta) / lambda with theta positive to the left, so the phase
/// difference is arg(X2 * conj(X1)) (docs/method.md writes arg(X1 * conj(X2)), the
/// opposite sign; docs/interfaces.md is the contract).

#include <cstdint>

namespace radavoid::dsp {

/// The bearing in [-pi/2, pi/2] - angle offset from the two RX channels' cube
/// words (packed q15, the same scale) of one cell:
/// asin(clamp(arg(X2 conj(X1)) lambda / (2 pi d), -1, 1)) - angle_offset_deg (in rad).
[[nodiscard]] float monopulse_bearing_rad(std::uint32_t x1, std::uint32_t x2, float wavelength_m, float rx_spacing_m,
                                          float angle_offset_deg) noexcept;

}  // namespace radavoid::dsp
