#include "ifx_recording.hpp"

#include <cmath>

#include "common/capacities.hpp"

namespace radavoid::tools {

std::size_t ifx_values_per_frame(const IfxRecordingHeader& h) noexcept {
  if (h.chirps_per_frame <= 0 || h.samples_per_chirp <= 0 || h.num_rx_antennas <= 0) return 0;
  return static_cast<std::size_t>(h.chirps_per_frame) * static_cast<std::size_t>(h.samples_per_chirp) *
         static_cast<std::size_t>(h.num_rx_antennas) * 2U;
}

bool check_ifx_header(const IfxRecordingHeader& h, std::string& error) {
  if (h.modulation_type == 0) {
    error =
        "a pulsed-Doppler recording (Modulation_Type_Enum = 0): without a frequency ramp there is no range, and "
        "radavoid processes FMCW recordings only (Modulation_Type_Enum = 1)";
    return false;
  }
  if (h.modulation_type != 1) {
    error = "Modulation_Type_Enum = " + std::to_string(h.modulation_type) + ": expected 1 (FMCW)";
    return false;
  }
  if (h.data_format == 0) {
    error =
        "a real-only recording (Data_Format_Enum = 0, only I or only Q): the firmware needs the complex I/Q "
        "samples (Data_Format_Enum 1 or 2)";
    return false;
  }
  if (h.data_format != 1 && h.data_format != 2) {
    error = "Data_Format_Enum = " + std::to_string(h.data_format) + ": expected 1 or 2 (complex samples)";
    return false;
  }
  if (h.num_rx_antennas != 2) {
    error = "Num_Rx_Antennas = " + std::to_string(h.num_rx_antennas) +
            ": the firmware needs both RX antennas of the Position2Go (2) for the bearing";
    return false;
  }
  if (h.rx_interleaved != 0 && h.data_format == 2) {
    error =
        "Are_Rx_Antennas_Interleaved = 1 with Data_Format_Enum = 2: Infineon's layout for it gives two RX "
        "antennas the same sample positions, so the recording cannot be read unambiguously";
    return false;
  }
  if (h.chirp_shape != 0) {
    error = "Chirp_Shape_Enum = " + std::to_string(h.chirp_shape) + ": only up-chirps (0) are processed";
    return false;
  }
  if (h.adc_bits < 1 || h.adc_bits > 16) {
    error = "ADC_Resolution_Bits = " + std::to_string(h.adc_bits) + ": expected 1..16";
    return false;
  }
  if (h.chirps_per_frame < 1 || h.samples_per_chirp < 1 || h.chirps_per_frame > 0xFFFF ||
      h.samples_per_chirp > 0xFFFF ||
      static_cast<std::size_t>(h.chirps_per_frame) * static_cast<std::size_t>(h.samples_per_chirp) * 4U >
          kMaxFrameCodes) {
    error = "Chirps_per_Frame = " + std::to_string(h.chirps_per_frame) +
            ", Samples_per_Chirp = " + std::to_string(h.samples_per_chirp) + ": more than the firmware's " +
            std::to_string(kMaxFrameCodes) + " codes per frame, or none";
    return false;
  }
  return true;
}

void apply_ifx_header(const IfxRecordingHeader& h, hal::RadarConfig& radar) {
  radar.chirps_per_frame = static_cast<std::uint16_t>(h.chirps_per_frame);
  radar.samples_per_chirp = static_cast<std::uint16_t>(h.samples_per_chirp);
  const auto positive = [](double v, double limit) { return std::isfinite(v) && v > 0.0 && v < limit; };
  if (positive(h.sampling_khz, 4.0e6))
    radar.sample_rate_hz = static_cast<std::uint32_t>(std::lround(h.sampling_khz * 1e3));
  if (positive(h.chirp_time_s, 4.0e3))
    radar.chirp_time_us = static_cast<std::uint32_t>(std::lround(h.chirp_time_s * 1e6));
  if (positive(h.pulse_repetition_s, 4.0e3)) {
    radar.chirp_repetition_us = static_cast<std::uint32_t>(std::lround(h.pulse_repetition_s * 1e6));
  }
  if (positive(h.frame_period_s, 4.0e6)) {
    radar.frame_period_ms = static_cast<std::uint32_t>(std::lround(h.frame_period_s * 1e3));
  }
  if (positive(h.lower_rf_khz, 1.0e9)) {
    radar.start_frequency_hz = static_cast<std::uint64_t>(std::llround(h.lower_rf_khz * 1e3));
    if (positive(h.upper_rf_khz, 1.0e9) && h.upper_rf_khz > h.lower_rf_khz &&
        (h.upper_rf_khz - h.lower_rf_khz) * 1e3 < 4.0e9) {
      radar.bandwidth_hz = static_cast<std::uint32_t>(std::lround((h.upper_rf_khz - h.lower_rf_khz) * 1e3));
    }
  }
}

bool ifx_values_to_codes(const IfxRecordingHeader& h, std::span<const float> values, std::vector<std::uint16_t>& codes,
                         std::string& reason) {
  const std::size_t n = static_cast<std::size_t>(h.samples_per_chirp);
  const std::size_t rx = static_cast<std::size_t>(h.num_rx_antennas);
  const std::size_t chirps = static_cast<std::size_t>(h.chirps_per_frame);
  const std::size_t per_chirp = n * rx * 2U;
  if (values.size() != ifx_values_per_frame(h) || rx != 2) {
    reason = "frame size";
    return false;
  }
  // value -> 12-bit code: normalised values are code / (2^bits - 1) in [0, 1];
  // others are the code itself. Half a code of slack for the printed digits.
  const double full_scale = static_cast<double>((1U << static_cast<unsigned>(h.adc_bits)) - 1U);
  const double to_code = h.normalized != 0 ? 4095.0 : 4095.0 / full_scale;
  const double top = h.normalized != 0 ? 1.0 : full_scale;
  const double slack = h.normalized != 0 ? 0.5 / full_scale : 0.5;
  codes.assign(chirps * n * 4U, 0);
  for (std::size_t c = 0; c < chirps; ++c) {
    const std::span<const float> chirp = values.subspan(c * per_chirp, per_chirp);
    for (std::size_t a = 0; a < rx; ++a) {
      for (std::size_t s = 0; s < n; ++s) {
        std::size_t i_at = 0;
        std::size_t q_at = 0;
        if (h.rx_interleaved != 0) {
          i_at = s * rx + a;
          q_at = (n + s) * rx + a;
        } else if (h.data_format == 1) {
          i_at = 2U * a * n + s;
          q_at = (2U * a + 1U) * n + s;
        } else {
          i_at = 2U * a * n + 2U * s;
          q_at = i_at + 1U;
        }
        const float parts[2] = {chirp[i_at], chirp[q_at]};
        for (std::size_t p = 0; p < 2; ++p) {
          const double v = static_cast<double>(parts[p]);
          if (!std::isfinite(v)) {
            reason = "not a finite number";
            return false;
          }
          if (v < -slack || v > top + slack) {
            reason = "value out of range";
            return false;
          }
          const long code = std::lround(v * to_code);
          codes[c * n * 4U + (2U * a + p) * n + s] = static_cast<std::uint16_t>(code < 0      ? 0
                                                                                : code > 4095 ? 4095
                                                                                              : code);
        }
      }
    }
  }
  return true;
}

IfxReadStatus IfxRecordingReader::drop(const std::string& reason, const std::string& where) {
  drops_.add(reason);
  detail_ = where + ": " + reason + " (frame dropped)";
  return IfxReadStatus::kBadFrame;
}

}  // namespace radavoid::tools
