#pragma once
/// @file
/// Reader of the Infineon Radar GUI / ComLib binary recording (`IFRB`,
/// docs/interfaces.md). Everything big-endian:
///   char[4] "IFRB", float32 version (1.0), int32 header size H (the bytes
///   after this field, at least 76), then the header's 19 fields (int32
///   unless noted): Num_Tx_Antennas, Num_Rx_Antennas, Mask_Tx_Antennas,
///   Mask_Rx_Antennas, Are_Rx_Antennas_Interleaved, Modulation_Type_Enum,
///   Chirp_Shape_Enum, float32 Lower_RF_Frequency_kHz, float32
///   Upper_RF_Frequency_kHz, float32 Sampling_Frequency_kHz,
///   ADC_Resolution_Bits, Are_ADC_Samples_Normalized, Data_Format_Enum,
///   Chirps_per_Frame, Samples_per_Chirp, Samples_per_Frame, float32
///   Chirp_Time_sec, float32 Pulse_Repetition_Time_sec, float32
///   Frame_Period_sec; the rest of H skipped;
///   then per frame: int32 frame number, float32 x chirps x samples x RX x 2.
/// A frame with a value outside the ADC's range is dropped and counted; a
/// file ending inside a frame drops (and counts) that last frame.
#include <cstdint>
#include <istream>
#include <string>
#include <vector>

#include "ifx_recording.hpp"

namespace radavoid::tools {

class IfrbReader final : public IfxRecordingReader {
 public:
  explicit IfrbReader(std::istream& in) : IfxRecordingReader(in) {}
  bool read_header(std::string& error) override;
  /// A dropped frame's detail() starts with its place in the file ("frame N").
  IfxReadStatus read_frame(std::vector<std::uint16_t>& codes, std::uint32_t& frame_number) override;

 private:
  std::uint64_t frame_index_ = 0;
  std::vector<std::uint8_t> bytes_;
};

}  // namespace radavoid::tools
