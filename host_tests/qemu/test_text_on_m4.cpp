// The text code on the Cortex-M4F, as the board builds it: TextWriter out of
// line (f32 optimised for size) and config::describe_error. The same pinned
// texts as the host tests (test_text_writer.cpp, test_config.cpp), and the
// float writer's round trip checked by a reader of our own in double
// precision (newlib's strtof would pull in the heap).
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string_view>

#include "common/text_writer.hpp"
#include "firmware/config/config.hpp"
#include "qtest.hpp"

namespace radavoid {
namespace {

bool f32_is(float v, int digits, std::string_view expect) {
  std::array<char, 32> buf{};
  TextWriter w(buf);
  w.f32(v, digits);
  return w.view() == expect && !w.truncated();
}

void floats_in_plain_and_scientific_notation() {
  QCHECK(f32_is(0.0F, 7, "0"));
  QCHECK(f32_is(1.5F, 7, "1.5"));
  QCHECK(f32_is(-8.0F, 7, "-8"));
  QCHECK(f32_is(100.0F, 7, "100"));
  QCHECK(f32_is(0.00622F, 7, "0.00622"));
  QCHECK(f32_is(213333.0F, 7, "213333"));
  QCHECK(f32_is(9.9999999F, 3, "10"));
  QCHECK(f32_is(2.4025e10F, 5, "2.4025e10"));
  QCHECK(f32_is(1.25e-5F, 7, "1.25e-5"));
  QCHECK(f32_is(std::nanf(""), 7, "nan"));
  QCHECK(f32_is(-INFINITY, 7, "-inf"));
  // The plain / scientific boundaries (1e-4 and 1e8) and rounding to 7 digits.
  QCHECK(f32_is(0.0001F, 7, "0.0001"));
  QCHECK(f32_is(1e-5F, 7, "1e-5"));
  QCHECK(f32_is(1e8F, 7, "1e8"));
  QCHECK(f32_is(12345678.0F, 7, "12345680"));
}

/// The number a TextWriter::f32 text stands for, in double: [-]digits[.digits][e[-]digits].
double read_decimal(std::string_view s) {
  std::size_t i = 0;
  const bool negative = i < s.size() && s[i] == '-';
  if (negative) ++i;
  std::uint64_t mantissa = 0;
  int exponent = 0;
  bool fraction = false;
  for (; i < s.size() && s[i] != 'e'; ++i) {
    if (s[i] == '.') {
      fraction = true;
      continue;
    }
    mantissa = mantissa * 10U + static_cast<std::uint64_t>(s[i] - '0');
    if (fraction) --exponent;
  }
  if (i < s.size()) {  // 'e'
    ++i;
    const bool minus = i < s.size() && s[i] == '-';
    if (minus) ++i;
    int e = 0;
    for (; i < s.size(); ++i) e = e * 10 + (s[i] - '0');
    exponent += minus ? -e : e;
  }
  double v = static_cast<double>(mantissa);
  for (; exponent > 0; --exponent) v *= 10.0;
  for (; exponent < 0; ++exponent) v /= 10.0;
  return negative ? -v : v;
}

void nine_digits_read_back_within_two_ulp() {
  // As the host test against strtof: the writer scales in float (two
  // roundings), so a correct reader gets the float back within 2 ulp.
  std::uint32_t x = 3U;
  int worst_ok = 1;
  for (int i = 0; i < 3000; ++i) {
    x ^= x << 13U;
    x ^= x >> 17U;
    x ^= x << 5U;
    // |v| from about 1e-12 to 1e12, either sign.
    const float mantissa = 1.0F + static_cast<float>(x >> 8U) * (9.0F / 16777216.0F);
    const int e10 = static_cast<int>(x % 25U) - 12;
    float v = mantissa;
    for (int k = 0; k < e10; ++k) v *= 10.0F;
    for (int k = 0; k > e10; --k) v /= 10.0F;
    if ((x & 0x80U) != 0U) v = -v;
    std::array<char, 32> buf{};
    TextWriter w(buf);
    w.f32(v, 9);
    const double back = read_decimal(w.view());
    const double ulp = static_cast<double>(std::nextafter(std::fabs(v), INFINITY) - std::fabs(v));
    if (std::fabs(back - static_cast<double>(v)) > 2.0 * ulp) worst_ok = 0;
  }
  QCHECK(worst_ok == 1);
}

std::string_view describe(const fw::config::ConfigError& e, std::span<char> buf) {
  TextWriter w(buf);
  fw::config::describe_error(e, w);
  return w.view();
}

void config_errors_have_their_sentences() {
  using fw::config::ConfigStatus;
  fw::config::FirmwareConfig c{};
  fw::config::ConfigReport report;
  std::array<char, 160> buf{};
  QCHECK(fw::config::load_config_text("chirps_per_frame = 16\n\nchirps_per_frame 16\n", c, report) ==
         ConfigStatus::kRejected);
  QCHECK(describe(report.errors[0], buf) == "line 3: not a 'key = value' line (or longer than 160 characters)");
  QCHECK(fw::config::load_config_text("chirps_per_frame = 16\nchirps_per_frame = 32\n", c, report) ==
         ConfigStatus::kRejected);
  QCHECK(describe(report.errors[0], buf) == "line 2: key 'chirps_per_frame' given twice");
  QCHECK(fw::config::load_config_text("samples_per_chirp = 300\npga_gain_code = 9\ntx_enabled = maybe\n"
                                      "range_window = kaiser\nrc_channel_order = AETT\nrx_spacing_m = 0\n"
                                      "cruise_speed_mps = 30\nchirp_per_frame = 16\n",
                                      c, report) == ConfigStatus::kRejected);
  QCHECK(report.count == 8U);
  QCHECK(describe(report.errors[0], buf) ==
         "line 1: samples_per_chirp = 300: out of range, allowed 32..256, a power of two");
  QCHECK(describe(report.errors[1], buf) == "line 2: pga_gain_code = 9: out of range, allowed 0..7");
  QCHECK(describe(report.errors[2], buf) == "line 3: tx_enabled = maybe: not a valid value, allowed true or false");
  QCHECK(describe(report.errors[3], buf) ==
         "line 4: range_window = kaiser: not a valid value, allowed rectangular | hann | blackman | "
         "blackman_harris | chebyshev");
  QCHECK(describe(report.errors[4], buf) ==
         "line 5: rc_channel_order = AETT: not a valid value, allowed a permutation of AETR");
  QCHECK(describe(report.errors[5], buf) == "line 6: rx_spacing_m = 0: out of range, allowed (0, 0.02]");
  QCHECK(describe(report.errors[6], buf) == "line 7: cruise_speed_mps = 30: out of range, allowed [0, 20]");
  QCHECK(describe(report.errors[7], buf) == "line 8: unknown key 'chirp_per_frame'");
  fw::config::ConfigError inconsistent;
  inconsistent.kind = fw::config::ConfigErrorKind::kInconsistent;
  inconsistent.detail = "a rule";
  QCHECK(describe(inconsistent, buf) == "inconsistent configuration: a rule");
}

void a_small_buffer_gets_the_prefix() {
  fw::config::FirmwareConfig c{};
  fw::config::ConfigReport report;
  QCHECK(fw::config::load_config_text("samples_per_chirp = 300\n", c, report) == fw::config::ConfigStatus::kRejected);
  const std::string_view whole = "line 1: samples_per_chirp = 300: out of range, allowed 32..256, a power of two";
  int all_ok = 1;
  for (std::size_t n = 1; n <= whole.size() + 1U; ++n) {
    std::array<char, 96> buf{};
    buf.fill('x');
    TextWriter w(std::span<char>(buf.data(), n));
    fw::config::describe_error(report.errors[0], w);
    const bool ok = w.view() == whole.substr(0, n - 1U) && w.truncated() == (whole.size() > n - 1U) &&
                    buf[n - 1U] == '\0' && buf[n] == 'x';
    if (!ok) all_ok = 0;
  }
  QCHECK(all_ok == 1);
}

}  // namespace
}  // namespace radavoid

extern "C" int app_main() {
  radavoid::floats_in_plain_and_scientific_notation();
  radavoid::nine_digits_read_back_within_two_ulp();
  radavoid::config_errors_have_their_sentences();
  radavoid::a_small_buffer_gets_the_prefix();
  radavoid::qtest::finish();
}
