#include "ifrb_reader.hpp"

#include <cstring>

namespace radavoid::tools {
namespace {

constexpr std::int32_t kHeaderFieldsBytes = 19 * 4;
constexpr std::int32_t kMaxHeaderBytes = 1 << 16;

std::uint32_t be32(const std::uint8_t* p) {
  return (static_cast<std::uint32_t>(p[0]) << 24U) | (static_cast<std::uint32_t>(p[1]) << 16U) |
         (static_cast<std::uint32_t>(p[2]) << 8U) | static_cast<std::uint32_t>(p[3]);
}

std::int32_t be_i32(const std::uint8_t* p) {
  return static_cast<std::int32_t>(be32(p));
}

float be_f32(const std::uint8_t* p) {
  const std::uint32_t bits = be32(p);
  float f = 0.0F;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}

}  // namespace

bool IfrbReader::read_header(std::string& error) {
  std::uint8_t start[12];
  if (!in_.read(reinterpret_cast<char*>(start), sizeof start)) {
    error = "the file ends inside the header";
    return false;
  }
  if (std::memcmp(start, "IFRB", 4) != 0) {
    error = "expected 'IFRB' at the start";
    return false;
  }
  const float version = be_f32(start + 4);
  if (version != 1.0F) {
    error = "file format version " + std::to_string(version) + ": only version 1 is read";
    return false;
  }
  const std::int32_t header_bytes = be_i32(start + 8);
  if (header_bytes < kHeaderFieldsBytes || header_bytes > kMaxHeaderBytes) {
    error = "header size " + std::to_string(header_bytes) + ": expected " + std::to_string(kHeaderFieldsBytes) + ".." +
            std::to_string(kMaxHeaderBytes) + " bytes";
    return false;
  }
  bytes_.resize(static_cast<std::size_t>(header_bytes));
  if (!in_.read(reinterpret_cast<char*>(bytes_.data()), header_bytes)) {
    error = "the file ends inside the header";
    return false;
  }
  const std::uint8_t* p = bytes_.data();
  IfxRecordingHeader& h = header_;
  h.num_tx_antennas = be_i32(p + 0);
  h.num_rx_antennas = be_i32(p + 4);
  h.mask_tx_antennas = be_i32(p + 8);
  h.mask_rx_antennas = be_i32(p + 12);
  h.rx_interleaved = be_i32(p + 16);
  h.modulation_type = be_i32(p + 20);
  h.chirp_shape = be_i32(p + 24);
  h.lower_rf_khz = static_cast<double>(be_f32(p + 28));
  h.upper_rf_khz = static_cast<double>(be_f32(p + 32));
  h.sampling_khz = static_cast<double>(be_f32(p + 36));
  h.adc_bits = be_i32(p + 40);
  h.normalized = be_i32(p + 44);
  h.data_format = be_i32(p + 48);
  h.chirps_per_frame = be_i32(p + 52);
  h.samples_per_chirp = be_i32(p + 56);
  h.samples_per_frame = be_i32(p + 60);
  h.chirp_time_s = static_cast<double>(be_f32(p + 64));
  h.pulse_repetition_s = static_cast<double>(be_f32(p + 68));
  h.frame_period_s = static_cast<double>(be_f32(p + 72));
  if (!check_ifx_header(h, error)) return false;
  return true;
}

IfxReadStatus IfrbReader::read_frame(std::vector<std::uint16_t>& codes, std::uint32_t& frame_number) {
  const std::size_t values = ifx_values_per_frame(header_);
  if (values == 0) {
    detail_ = "no header read";
    return IfxReadStatus::kFatal;
  }
  const std::size_t size = 4U + values * 4U;
  bytes_.resize(size);
  in_.read(reinterpret_cast<char*>(bytes_.data()), static_cast<std::streamsize>(size));
  const auto got = static_cast<std::size_t>(in_.gcount());
  ++frame_index_;
  if (got == 0) return IfxReadStatus::kEndOfInput;
  if (got < size) {
    drops_.add("truncated frame");
    detail_ = "frame " + std::to_string(frame_index_) + ": the file ends inside it (" + std::to_string(got) + " of " +
              std::to_string(size) + " bytes; frame dropped)";
    return IfxReadStatus::kBadFrame;
  }
  frame_number = be32(bytes_.data());
  values_.resize(values);
  for (std::size_t i = 0; i < values; ++i) values_[i] = be_f32(bytes_.data() + 4U + 4U * i);
  std::string reason;
  if (!ifx_values_to_codes(header_, values_, codes, reason)) {
    return drop(reason,
                "frame " + std::to_string(frame_index_) + " (Frame_Number " + std::to_string(frame_number) + ")");
  }
  return IfxReadStatus::kOk;
}

}  // namespace radavoid::tools
