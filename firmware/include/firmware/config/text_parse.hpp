#pragma once
/// @file
/// Bounded parsing of the key = value configuration text (docs/interfaces.md):
/// one key per line, `#` starts a comment, blanks ignored. No strtod (newlib's
/// allocates), no locale, no exceptions: every function reads only the
/// characters of its string_view and reports what it could not parse.

#include <cstdint>
#include <string_view>

namespace radavoid::fw::config {

enum class [[nodiscard]] ParseStatus : std::uint8_t{
    kOk = 0,
    kSyntax,      ///< not a number / boolean of the accepted forms
    kOutOfRange,  ///< a number that does not fit the type (or a float beyond +-3.4e38)
};

/// Unsigned decimal integer: digits only, at most 20, no sign.
ParseStatus parse_u64(std::string_view text, std::uint64_t& out) noexcept;
/// Signed decimal integer: optional '+' or '-', then digits.
ParseStatus parse_i64(std::string_view text, std::int64_t& out) noexcept;
/// [+-]digits[.digits][(e|E)[+-]digits] or [+-].digits[...]; finite results
/// only (no "nan", "inf"). At most 19 significant digits are used.
/// Correctly rounded for up to 7 significant digits with |exponent| <= 10
/// (every configuration value in practice), within 2 ulp otherwise.
ParseStatus parse_float(std::string_view text, float& out) noexcept;
/// true/false, 1/0, yes/no, on/off (lower case).
ParseStatus parse_bool(std::string_view text, bool& out) noexcept;

[[nodiscard]] std::string_view trim(std::string_view text) noexcept;

struct KeyValueLine {
  enum class Kind : std::uint8_t {
    kBlank,      ///< empty or only a comment
    kPair,       ///< key and value, both trimmed and non-empty
    kMalformed,  ///< no '=', an empty key or an empty value
  };
  Kind kind = Kind::kBlank;
  std::string_view key;
  std::string_view value;
};

/// Splits one line (without its newline) at the first '='.
[[nodiscard]] KeyValueLine split_line(std::string_view line) noexcept;

}  // namespace radavoid::fw::config
