#include "ifrt_reader.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <string_view>

namespace radavoid::tools {
namespace {

constexpr std::size_t kMaxLineChars = 256;

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

/// "# Key = value": key and value (trimmed); false for anything else.
bool split_key_value(const std::string& line, std::string_view& key, std::string_view& value) {
  std::string_view s = trim(line);
  if (s.size() < 2 || s[0] != '#' || s[1] == '#') return false;
  s.remove_prefix(1);
  const auto eq = s.find('=');
  if (eq == std::string_view::npos) return false;
  key = trim(s.substr(0, eq));
  value = trim(s.substr(eq + 1));
  return !key.empty() && !value.empty();
}

bool to_double(std::string_view text, double& out) {
  if (text.empty() || text.size() > 64) return false;
  const std::string s(text);
  char* end = nullptr;
  errno = 0;
  out = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && errno == 0 && std::isfinite(out);
}

bool to_int(std::string_view text, std::int32_t& out) {
  double v = 0.0;
  if (!to_double(text, v) || v != std::floor(v) || v < -2147483648.0 || v > 2147483647.0) return false;
  out = static_cast<std::int32_t>(v);
  return true;
}

}  // namespace

bool parse_ifrt_frame_marker(const std::string& line, std::uint32_t& number) {
  std::string_view key;
  std::string_view value;
  if (!split_key_value(line, key, value) || key != "Frame_Number") return false;
  if (value.empty() || value.size() > 10) return false;
  std::uint64_t n = 0;
  for (const char c : value) {
    if (c < '0' || c > '9') return false;
    n = n * 10U + static_cast<std::uint64_t>(c - '0');
  }
  if (n > 0xFFFFFFFFULL) return false;
  number = static_cast<std::uint32_t>(n);
  return true;
}

bool IfrtReader::next_line() {
  if (have_line_) {
    have_line_ = false;
    return true;
  }
  if (!std::getline(in_, line_)) return false;
  ++line_no_;
  if (!line_.empty() && line_.back() == '\r') line_.pop_back();
  return true;
}

bool IfrtReader::read_header(std::string& error) {
  const auto fail = [&](const std::string& why) {
    error = "line " + std::to_string(line_no_) + ": " + why;
    return false;
  };
  if (!next_line() || trim(line_) != "IFRT") return fail("expected the first line 'IFRT'");
  struct Field {
    const char* key;
    std::int32_t* i;
    double* d;
    bool required;
    bool seen;
  };
  IfxRecordingHeader& h = header_;
  Field fields[] = {
      {"Num_Tx_Antennas", &h.num_tx_antennas, nullptr, false, false},
      {"Num_Rx_Antennas", &h.num_rx_antennas, nullptr, true, false},
      {"Mask_Tx_Antennas", &h.mask_tx_antennas, nullptr, false, false},
      {"Mask_Rx_Antennas", &h.mask_rx_antennas, nullptr, false, false},
      {"Are_Rx_Antennas_Interleaved", &h.rx_interleaved, nullptr, true, false},
      {"Modulation_Type_Enum", &h.modulation_type, nullptr, true, false},
      {"Chirp_Shape_Enum", &h.chirp_shape, nullptr, false, false},
      {"Lower_RF_Frequency_kHz", nullptr, &h.lower_rf_khz, false, false},
      {"Upper_RF_Frequency_kHz", nullptr, &h.upper_rf_khz, false, false},
      {"Sampling_Frequency_kHz", nullptr, &h.sampling_khz, false, false},
      {"ADC_Resolution_Bits", &h.adc_bits, nullptr, false, false},
      {"Are_ADC_Samples_Normalized", &h.normalized, nullptr, false, false},
      {"Data_Format_Enum", &h.data_format, nullptr, true, false},
      {"Chirps_per_Frame", &h.chirps_per_frame, nullptr, true, false},
      {"Samples_per_Chirp", &h.samples_per_chirp, nullptr, true, false},
      {"Samples_per_Frame", &h.samples_per_frame, nullptr, false, false},
      {"Chirp_Time_sec", nullptr, &h.chirp_time_s, false, false},
      {"Pulse_Repetition_Time_sec", nullptr, &h.pulse_repetition_s, false, false},
      {"Frame_Period_sec", nullptr, &h.frame_period_s, false, false},
  };
  for (;;) {
    if (!next_line()) return fail("the file ends in the header (no '# Frame_Number' line)");
    if (line_.size() > kMaxLineChars) return fail("line too long for a header line");
    const std::string_view t = trim(line_);
    if (t.empty() || t.substr(0, 2) == "##") continue;
    std::uint32_t number = 0;
    if (parse_ifrt_frame_marker(line_, number)) {
      have_line_ = true;  // the first frame starts here
      break;
    }
    std::string_view key;
    std::string_view value;
    if (!split_key_value(line_, key, value)) return fail("expected '# Key = value' in the header");
    if (key == "Version") {
      double v = 0.0;
      if (!to_double(value, v) || v != 1.0) return fail("Version = " + std::string(value) + ": only version 1 is read");
      continue;
    }
    for (Field& f : fields) {
      if (key != f.key) continue;
      if (f.seen) return fail(std::string(f.key) + " given twice");
      f.seen = true;
      if (f.i != nullptr ? !to_int(value, *f.i) : !to_double(value, *f.d)) {
        return fail(std::string(f.key) + " = " + std::string(value) + ": not a number");
      }
    }
    // Keys of later versions are ignored.
  }
  for (const Field& f : fields) {
    if (f.required && !f.seen) return fail(std::string("the header has no ") + f.key);
  }
  std::string why;
  if (!check_ifx_header(header_, why)) {
    error = why;
    return false;
  }
  values_.reserve(ifx_values_per_frame(header_));
  return true;
}

IfxReadStatus IfrtReader::read_frame(std::vector<std::uint16_t>& codes, std::uint32_t& frame_number) {
  const std::size_t expected = ifx_values_per_frame(header_);
  if (expected == 0) {
    detail_ = "no header read";
    return IfxReadStatus::kFatal;
  }
  // The frame's marker; anything else before it belongs to a dropped frame.
  std::size_t skipped = 0;
  std::size_t first_skipped = 0;
  for (;;) {
    if (!next_line()) {
      if (skipped != 0) return drop("values outside a frame", first_skipped);
      return IfxReadStatus::kEndOfInput;
    }
    if (parse_ifrt_frame_marker(line_, frame_number)) break;
    if (trim(line_).empty()) continue;
    if (skipped++ == 0) first_skipped = line_no_;
  }
  if (skipped != 0) {
    have_line_ = true;  // this marker starts the next frame
    return drop("values outside a frame", first_skipped);
  }
  const std::size_t marker_line = line_no_;
  values_.clear();
  std::string bad;
  std::size_t bad_line = 0;
  while (next_line()) {
    std::uint32_t next_number = 0;
    if (parse_ifrt_frame_marker(line_, next_number)) {
      have_line_ = true;
      break;
    }
    const std::string_view t = trim(line_);
    if (t.empty()) continue;
    if (!bad.empty()) continue;  // the frame is already lost: skip to the next marker
    double v = 0.0;
    if (!to_double(t, v)) {
      bad = "not a number";
      bad_line = line_no_;
      continue;
    }
    if (values_.size() == expected) {
      bad = "too many values";
      bad_line = line_no_;
      continue;
    }
    values_.push_back(static_cast<float>(v));
  }
  if (!bad.empty()) return drop(bad, bad_line);
  if (values_.size() != expected) {
    return drop("truncated frame", marker_line);
  }
  std::string reason;
  if (!ifx_values_to_codes(header_, values_, codes, reason)) return drop(reason, marker_line);
  return IfxReadStatus::kOk;
}

}  // namespace radavoid::tools
