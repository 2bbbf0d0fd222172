#include "sim/ifx_txt.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>

#include "hal/radar_front_end.hpp"

namespace radavoid::sim {

bool write_ifx_txt_frame(std::ostream& out, std::span<const std::uint16_t> codes) {
  for (const std::uint16_t c : codes) {
    if (c > hal::kAdcMaxCode) return false;
  }
  char buf[32];
  for (const std::uint16_t c : codes) {
    const double v = static_cast<double>(c) / static_cast<double>(hal::kAdcMaxCode);
    const int len = std::snprintf(buf, sizeof buf, "%.9g\n", v);
    if (len <= 0) return false;
    out.write(buf, len);
  }
  return static_cast<bool>(out);
}

bool IfxTxtReader::next_line(std::string_view& line) {
  constexpr std::size_t kBlock = 1U << 16;
  for (;;) {
    const std::size_t nl = buf_.find('\n', pos_);
    if (nl != std::string::npos) {
      line = std::string_view(buf_).substr(pos_, nl - pos_);
      pos_ = nl + 1;
      return true;
    }
    if (eof_) {
      if (pos_ >= buf_.size()) return false;
      line = std::string_view(buf_).substr(pos_);
      pos_ = buf_.size();
      return true;
    }
    buf_.erase(0, pos_);
    pos_ = 0;
    const std::size_t kept = buf_.size();
    buf_.resize(kept + kBlock);
    in_.read(buf_.data() + kept, static_cast<std::streamsize>(kBlock));
    const auto got = static_cast<std::size_t>(in_.gcount());
    buf_.resize(kept + got);
    if (got < kBlock) eof_ = true;
  }
}

IfxTxtStatus IfxTxtReader::read_frame(std::span<std::uint16_t> codes) {
  std::string_view text;
  for (std::size_t i = 0; i < codes.size(); ++i) {
    if (!next_line(text)) return i == 0 ? IfxTxtStatus::kEndOfInput : IfxTxtStatus::kTruncated;
    ++line_;
    if (!text.empty() && text.back() == '\r') text.remove_suffix(1);  // files written on Windows
    // leading/trailing blanks are tolerated, anything else is not
    std::size_t b = 0;
    std::size_t e = text.size();
    while (b < e && (text[b] == ' ' || text[b] == '\t')) ++b;
    while (e > b && (text[e - 1] == ' ' || text[e - 1] == '\t')) --e;
    double v = 0.0;
    const char* first = text.data() + b;
    const char* last = text.data() + e;
    if (b < e && *first == '+') ++first;
    const auto [ptr, ec] = std::from_chars(first, last, v);
    if (b == e || ec != std::errc{} || ptr != last || !std::isfinite(v)) return IfxTxtStatus::kMalformed;
    if (v < 0.0 || v > 1.0) return IfxTxtStatus::kOutOfRange;
    codes[i] = static_cast<std::uint16_t>(std::lround(v * static_cast<double>(hal::kAdcMaxCode)));
  }
  ++frames_;
  return IfxTxtStatus::kOk;
}

}  // namespace radavoid::sim
