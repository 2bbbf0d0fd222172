#include "firmware/config/text_parse.hpp"

#include <array>
#include <cstddef>

namespace radavoid::fw::config {
namespace {

constexpr bool is_digit(char c) noexcept {
  return c >= '0' && c <= '9';
}
constexpr bool is_space(char c) noexcept {
  return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

// 10^0 .. 10^10 are exact in float (10^k = 2^k * 5^k with 5^k < 2^24).
constexpr std::array<float, 11> kExactPow10 = {1e0F, 1e1F, 1e2F, 1e3F, 1e4F, 1e5F, 1e6F, 1e7F, 1e8F, 1e9F, 1e10F};

}  // namespace

std::string_view trim(std::string_view text) noexcept {
  std::size_t b = 0;
  std::size_t e = text.size();
  while (b < e && is_space(text[b])) ++b;
  while (e > b && is_space(text[e - 1])) --e;
  return text.substr(b, e - b);
}

ParseStatus parse_u64(std::string_view text, std::uint64_t& out) noexcept {
  if (text.empty()) return ParseStatus::kSyntax;
  std::uint64_t v = 0;
  for (const char c : text) {
    if (!is_digit(c)) return ParseStatus::kSyntax;
    const auto d = static_cast<std::uint64_t>(c - '0');
    if (v > (UINT64_MAX - d) / 10U) return ParseStatus::kOutOfRange;
    v = v * 10U + d;
  }
  out = v;
  return ParseStatus::kOk;
}

ParseStatus parse_i64(std::string_view text, std::int64_t& out) noexcept {
  bool negative = false;
  if (!text.empty() && (text[0] == '+' || text[0] == '-')) {
    negative = text[0] == '-';
    text.remove_prefix(1);
  }
  std::uint64_t magnitude = 0;
  const ParseStatus s = parse_u64(text, magnitude);
  if (s != ParseStatus::kOk) return s;
  constexpr std::uint64_t kMaxPositive = static_cast<std::uint64_t>(INT64_MAX);
  if (magnitude > kMaxPositive + (negative ? 1U : 0U)) return ParseStatus::kOutOfRange;
  out = negative ? static_cast<std::int64_t>(~magnitude + 1U) : static_cast<std::int64_t>(magnitude);
  return ParseStatus::kOk;
}

ParseStatus parse_float(std::string_view text, float& out) noexcept {
  std::size_t i = 0;
  bool negative = false;
  if (i < text.size() && (text[i] == '+' || text[i] == '-')) {
    negative = text[i] == '-';
    ++i;
  }
  std::uint64_t mantissa = 0;
  int significant = 0;
  int exponent10 = 0;  // value = mantissa * 10^exponent10
  int digits_seen = 0;
  for (; i < text.size() && is_digit(text[i]); ++i, ++digits_seen) {
    if (significant < 19) {
      if (mantissa != 0U || text[i] != '0') ++significant;
      mantissa = mantissa * 10U + static_cast<std::uint64_t>(text[i] - '0');
    } else {
      ++exponent10;  // digits beyond 19 only scale
    }
  }
  if (i < text.size() && text[i] == '.') {
    ++i;
    for (; i < text.size() && is_digit(text[i]); ++i, ++digits_seen) {
      if (significant < 19) {
        if (mantissa != 0U || text[i] != '0') ++significant;
        mantissa = mantissa * 10U + static_cast<std::uint64_t>(text[i] - '0');
        --exponent10;
      }
    }
  }
  if (digits_seen == 0) return ParseStatus::kSyntax;
  if (i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
    ++i;
    bool exp_negative = false;
    if (i < text.size() && (text[i] == '+' || text[i] == '-')) {
      exp_negative = text[i] == '-';
      ++i;
    }
    if (i == text.size()) return ParseStatus::kSyntax;
    int e = 0;
    for (; i < text.size() && is_digit(text[i]); ++i) {
      if (e < 10000) e = e * 10 + (text[i] - '0');
    }
    exponent10 += exp_negative ? -e : e;
  }
  if (i != text.size()) return ParseStatus::kSyntax;
  if (mantissa == 0U) {
    out = negative ? -0.0F : 0.0F;
    return ParseStatus::kOk;
  }
  // Decimal exponent of the leading digit decides the range quickly.
  const int leading = exponent10 + significant - 1;
  if (leading > 38) return ParseStatus::kOutOfRange;
  if (leading < -45) return ParseStatus::kOutOfRange;  // would underflow to zero
  float value = static_cast<float>(mantissa);
  // Scale in exact steps of at most 10^10: one rounding per step.
  while (exponent10 > 0) {
    const int step = exponent10 > 10 ? 10 : exponent10;
    value *= kExactPow10[static_cast<std::size_t>(step)];
    exponent10 -= step;
  }
  while (exponent10 < 0) {
    const int step = -exponent10 > 10 ? 10 : -exponent10;
    value /= kExactPow10[static_cast<std::size_t>(step)];
    exponent10 += step;
  }
  if (!(value <= 3.4028235e38F) || value == 0.0F) return ParseStatus::kOutOfRange;
  out = negative ? -value : value;
  return ParseStatus::kOk;
}

ParseStatus parse_bool(std::string_view text, bool& out) noexcept {
  if (text == "true" || text == "1" || text == "yes" || text == "on") {
    out = true;
    return ParseStatus::kOk;
  }
  if (text == "false" || text == "0" || text == "no" || text == "off") {
    out = false;
    return ParseStatus::kOk;
  }
  return ParseStatus::kSyntax;
}

KeyValueLine split_line(std::string_view line) noexcept {
  const std::size_t hash = line.find('#');
  if (hash != std::string_view::npos) line = line.substr(0, hash);
  line = trim(line);
  if (line.empty()) return {};
  const std::size_t eq = line.find('=');
  if (eq == std::string_view::npos) return {KeyValueLine::Kind::kMalformed, line, {}};
  const std::string_view key = trim(line.substr(0, eq));
  const std::string_view value = trim(line.substr(eq + 1));
  if (key.empty() || value.empty()) return {KeyValueLine::Kind::kMalformed, key, value};
  return {KeyValueLine::Kind::kPair, key, value};
}

}  // namespace radavoid::fw::config
