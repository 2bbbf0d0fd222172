#pragma once
/// @file
/// Formats text into a caller's fixed buffer, without printf (newlib's pulls
/// in the heap) and without allocating. Output that does not fit is cut and
/// remembered (`truncated()`), never written past the buffer. Always
/// NUL-terminated when the buffer is not empty.
///
/// Text is never on a fast path (replies, start-up, configuration), so the
/// writing methods are out of line (`[[gnu::noinline]]`): messages are
/// chains of calls, and inlined each call was a copy of the character loop
/// with its bounds checks (about 140 bytes of flash per call, 15 KB in
/// config::describe_error alone). f32 is also `[[gnu::cold]]` (optimised
/// for size): with -O3 every one of its digit loops was peeled (2 KB).

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

namespace radavoid {

class TextWriter {
 public:
  explicit TextWriter(std::span<char> buffer) noexcept : buffer_(buffer) { terminate(); }

  [[gnu::noinline]] TextWriter& text(std::string_view s) noexcept {
    for (const char c : s) put(c);
    terminate();
    return *this;
  }

  [[gnu::noinline]] TextWriter& u64(std::uint64_t v) noexcept {
    char digits[20];
    std::size_t n = 0;
    do {
      digits[n++] = static_cast<char>('0' + static_cast<int>(v % 10U));
      v /= 10U;
    } while (v != 0U);
    while (n > 0) put(digits[--n]);
    terminate();
    return *this;
  }

  [[gnu::noinline]] TextWriter& i64(std::int64_t v) noexcept {
    if (v < 0) {
      put('-');
      // Two's complement magnitude, correct for INT64_MIN too.
      return u64(~static_cast<std::uint64_t>(v) + 1U);
    }
    return u64(static_cast<std::uint64_t>(v));
  }

  /// Decimal with up to `significant` digits (1..9), plain notation between
  /// 1e-4 and 1e8, scientific (d.ddde-N) outside; "nan"/"inf" for those.
  /// The scaling is done in float: with 9 digits a correct reader gets the
  /// value back within 2 ulp (relative 2.4e-7).
  [[gnu::noinline, gnu::cold]] TextWriter& f32(float v, int significant = 7) noexcept {
    if (v != v) return text("nan");
    // The characters are collected here and written by one text() call (a
    // put() per character, each inlined with its bounds check, made this
    // function 2.7 KB). Longest: "-0.000" and 9 digits (15 characters);
    // scientific: "-d." and 8 digits and 'e' (12), then the exponent.
    char s[16];
    std::size_t n = 0;
    if (v < 0.0F) {
      s[n++] = '-';
      v = -v;
    }
    if (v > 3.4028235e38F) return text(std::string_view(s, n)).text("inf");
    if (v == 0.0F) return text("0");
    if (significant < 1) significant = 1;
    if (significant > 9) significant = 9;
    // Decimal exponent e with 10^e <= v < 10^(e+1), found by comparison
    // (no rounding), then v scaled into [1, 10) by exact powers of ten
    // (10^0..10^10 are exact in float): at most two roundings up to 1e+-20.
    int e = 0;
    while (e < 38 && v >= pow10(e + 1)) ++e;
    while (e > -45 && v < pow10(e)) --e;
    float scaled = v;
    for (int k = e; k > 0; k -= 10) scaled /= exact_pow10(k > 10 ? 10 : k);
    for (int k = -e; k > 0; k -= 10) scaled *= exact_pow10(k > 10 ? 10 : k);
    if (scaled >= 10.0F) {  // the comparison and the scaling may disagree by an ulp
      scaled /= 10.0F;
      ++e;
    } else if (scaled < 1.0F) {
      scaled *= 10.0F;
      --e;
    }
    // The digits as an integer, rounded to `significant` digits (at most
    // 9 digits of at most 10 each, plus the rounding: below 2^31).
    std::uint32_t digits = 0;
    for (int i = 0; i < significant; ++i) {
      const int d = static_cast<int>(scaled);
      digits = digits * 10U + static_cast<std::uint32_t>(d);
      scaled = (scaled - static_cast<float>(d)) * 10.0F;
    }
    if (scaled >= 5.0F) ++digits;
    std::uint32_t limit = 1;
    for (int i = 0; i < significant; ++i) limit *= 10U;
    if (digits >= limit) {  // rounding carried into a new digit (9.99 -> 10.0)
      digits /= 10U;
      ++e;
    }
    char d[9];
    for (int i = significant - 1; i >= 0; --i) {
      d[i] = static_cast<char>('0' + static_cast<int>(digits % 10U));
      digits /= 10U;
    }
    int last = significant - 1;  // drop trailing zeros of the fraction
    const bool scientific = e < -4 || e >= 8;
    const int point = scientific ? 0 : e;  // digit index after which the point goes
    while (last > 0 && last > point && d[last] == '0') --last;
    if (scientific) {
      s[n++] = d[0];
      if (last > 0) {
        s[n++] = '.';
        for (int i = 1; i <= last; ++i) s[n++] = d[i];
      }
      s[n++] = 'e';
      return text(std::string_view(s, n)).i64(e);
    }
    if (e < 0) {
      s[n++] = '0';
      s[n++] = '.';
      for (int i = -1; i > e; --i) s[n++] = '0';
      for (int i = 0; i <= last; ++i) s[n++] = d[i];
    } else {
      for (int i = 0; i <= last || i <= e; ++i) {
        s[n++] = i <= last ? d[i] : '0';
        if (i == e && i < last) s[n++] = '.';
      }
    }
    return text(std::string_view(s, n));
  }

  [[nodiscard]] std::string_view view() const noexcept { return {buffer_.data(), length_}; }
  [[nodiscard]] std::size_t size() const noexcept { return length_; }
  [[nodiscard]] bool truncated() const noexcept { return truncated_; }

 private:
  /// 10^k for 0 <= k <= 10: every one exact in float (10^10 = 2^10 * 9765625,
  /// 9765625 < 2^24), so the same values as multiplying by 10 k times.
  static float exact_pow10(int k) noexcept {
    static constexpr float kPowers[11] = {1e0F, 1e1F, 1e2F, 1e3F, 1e4F, 1e5F, 1e6F, 1e7F, 1e8F, 1e9F, 1e10F};
    return kPowers[k < 0 ? 0 : (k > 10 ? 10 : k)];
  }
  // 10^k as the nearest float (|k| <= 45), for the exponent search only.
  [[gnu::noinline]] static float pow10(int k) noexcept {
    float p = 1.0F;
    if (k >= 0) {
      for (; k > 10; k -= 10) p *= 1e10F;
      return p * exact_pow10(k);
    }
    k = -k;
    for (; k > 10; k -= 10) p /= 1e10F;
    return p / exact_pow10(k);
  }

  void put(char c) noexcept {
    if (length_ + 1U < buffer_.size()) {
      buffer_[length_++] = c;
    } else {
      truncated_ = true;
    }
  }
  void terminate() noexcept {
    if (!buffer_.empty()) buffer_[length_] = '\0';
  }

  std::span<char> buffer_;
  std::size_t length_ = 0;
  bool truncated_ = false;
};

}  // namespace radavoid
