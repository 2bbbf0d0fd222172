#pragma once
/// @file
/// What the Infineon Radar GUI / ComLib recordings, text (`IFRT`,
/// ifrt_reader.hpp) and binary (`IFRB`, ifrb_reader.hpp), have in common: the
/// header's fields, the checks that refuse what the firmware cannot process,
/// the header's radar settings as the configuration, and one frame's samples
/// in the recording's layout turned into the firmware's 12-bit codes
/// (docs/interfaces.md, recording formats).
///
/// Sample layout of one chirp (N samples, R RX antennas, from Infineon's own
/// parser of these files), index into the chirp's N x R x 2 values:
///   RX not interleaved, complex (Data_Format_Enum 1): I = 2aN + n, Q = (2a + 1)N + n
///   RX not interleaved, complex interleaved (2):      I = 2aN + 2n, Q = 2aN + 2n + 1
///   RX interleaved, complex (1):                      I = nR + a,  Q = (N + n)R + a
/// (a = antenna, n = sample). Infineon's formula for RX interleaved with
/// complex interleaved samples (2) gives overlapping indices for two RX, so
/// that layout is refused rather than guessed.
///
/// IfxRecordingReader is what both readers are: the header read and checked,
/// then frame by frame the codes, a dropped frame counted with its reason.
#include <cstddef>
#include <cstdint>
#include <istream>
#include <span>
#include <string>
#include <vector>

#include "drop_counts.hpp"
#include "hal/radar_front_end.hpp"

namespace radavoid::tools {

struct IfxRecordingHeader {
  std::int32_t num_tx_antennas = 0;
  std::int32_t num_rx_antennas = 0;
  std::int32_t mask_tx_antennas = 0;
  std::int32_t mask_rx_antennas = 0;
  std::int32_t rx_interleaved = 0;    ///< Are_Rx_Antennas_Interleaved
  std::int32_t modulation_type = -1;  ///< 0 pulsed Doppler, 1 FMCW
  std::int32_t chirp_shape = 0;       ///< 0 up, 1 down, 2 up-down, 3 down-up
  double lower_rf_khz = 0.0;
  double upper_rf_khz = 0.0;
  double sampling_khz = 0.0;
  std::int32_t adc_bits = 12;
  std::int32_t normalized = 1;    ///< 1: value = code / (2^bits - 1); 0: value = code
  std::int32_t data_format = -1;  ///< 0 real, 1 complex, 2 complex interleaved
  std::int32_t chirps_per_frame = 0;
  std::int32_t samples_per_chirp = 0;
  std::int32_t samples_per_frame = 0;  ///< as written; not used (the frame size follows from the rest)
  double chirp_time_s = 0.0;
  double pulse_repetition_s = 0.0;
  double frame_period_s = 0.0;
};

/// Values of one frame: chirps x samples x RX x 2 (I and Q).
[[nodiscard]] std::size_t ifx_values_per_frame(const IfxRecordingHeader& h) noexcept;

/// Refuses what the firmware cannot process, with a sentence naming the
/// header field: pulsed Doppler (no ramp: no range), real-only samples (no
/// I/Q), not 2 RX, not an up-chirp, the overlapping layout, a geometry above
/// the capacities, an ADC resolution outside 1..16 bits.
[[nodiscard]] bool check_ifx_header(const IfxRecordingHeader& h, std::string& error);

/// The header's settings into the radar configuration: chirps, samples,
/// sample rate, chirp time, chirp repetition, frame period, start frequency
/// and bandwidth. A field the header leaves 0 keeps the configuration's value
/// (what `--config` gave, else the default).
void apply_ifx_header(const IfxRecordingHeader& h, hal::RadarConfig& radar);

/// One frame's values (ifx_values_per_frame of them, the recording's layout)
/// as the firmware's codes (per chirp [RX1 I][RX1 Q][RX2 I][RX2 Q], 12 bits).
/// False with `reason` ("not a finite number", "value out of range") when a
/// value is not a sample of the header's ADC.
[[nodiscard]] bool ifx_values_to_codes(const IfxRecordingHeader& h, std::span<const float> values,
                                       std::vector<std::uint16_t>& codes, std::string& reason);

enum class IfxReadStatus : std::uint8_t {
  kOk = 0,
  kEndOfInput,
  kBadFrame,  ///< dropped and counted (reason in detail()); go on reading
  kFatal,     ///< cannot go on (detail() says why)
};

/// A reader of one of the two formats (IfrtReader, IfrbReader): the interface
/// replay and the fuzzers use, and the state both keep.
class IfxRecordingReader {
 public:
  IfxRecordingReader(const IfxRecordingReader&) = delete;
  IfxRecordingReader& operator=(const IfxRecordingReader&) = delete;
  virtual ~IfxRecordingReader() = default;

  /// Reads and checks the header (check_ifx_header); false with `error`.
  virtual bool read_header(std::string& error) = 0;
  /// The next frame as the firmware's codes, and its Frame_Number.
  virtual IfxReadStatus read_frame(std::vector<std::uint16_t>& codes, std::uint32_t& frame_number) = 0;

  [[nodiscard]] const IfxRecordingHeader& header() const noexcept { return header_; }
  /// Where and why of the last dropped frame (or of the fatal error).
  [[nodiscard]] const std::string& detail() const noexcept { return detail_; }
  [[nodiscard]] const DropCounts& drops() const noexcept { return drops_; }

 protected:
  explicit IfxRecordingReader(std::istream& in) : in_(in) {}
  /// Counts a dropped frame under `reason`; detail() becomes
  /// "<where>: <reason> (frame dropped)".
  IfxReadStatus drop(const std::string& reason, const std::string& where);

  std::istream& in_;
  IfxRecordingHeader header_{};
  std::string detail_;
  DropCounts drops_;
  std::vector<float> values_;  ///< one frame's values, the recording's layout
};

}  // namespace radavoid::tools
