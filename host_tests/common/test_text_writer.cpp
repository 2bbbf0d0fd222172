#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <random>
#include <string>

#include "common/text_writer.hpp"

namespace radavoid {
namespace {

std::string f32(float v, int digits = 7) {
  std::array<char, 64> buf{};
  TextWriter w(buf);
  w.f32(v, digits);
  return std::string(w.view());
}

TEST(TextWriter, Integers) {
  std::array<char, 64> buf{};
  TextWriter w(buf);
  w.u64(0).text(" ").u64(18446744073709551615ULL).text(" ").i64(-42).text(" ").i64(INT64_MIN);
  EXPECT_EQ(w.view(), "0 18446744073709551615 -42 -9223372036854775808");
  EXPECT_FALSE(w.truncated());
}

TEST(TextWriter, FloatsInPlainAndScientificNotation) {
  EXPECT_EQ(f32(0.0F), "0");
  EXPECT_EQ(f32(1.5F), "1.5");
  EXPECT_EQ(f32(-8.0F), "-8");
  EXPECT_EQ(f32(100.0F), "100");
  EXPECT_EQ(f32(0.00622F), "0.00622");
  EXPECT_EQ(f32(213333.0F), "213333");
  EXPECT_EQ(f32(9.9999999F, 3), "10");
  EXPECT_EQ(f32(2.4025e10F, 5), "2.4025e10");
  EXPECT_EQ(f32(1.25e-5F), "1.25e-5");
  EXPECT_EQ(f32(std::nanf("")), "nan");
  EXPECT_EQ(f32(-INFINITY), "-inf");
}

TEST(TextWriter, NineDigitsRoundTripThroughStrtof) {
  // An independent reader (the C library's strtof) must get the float back
  // within two units in the last place (the writer scales in float, so up to
  // two roundings; documented in text_writer.hpp).
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> mantissa(1.0F, 10.0F);
  std::uniform_int_distribution<int> exponent(-12, 12);
  for (int i = 0; i < 5000; ++i) {
    const float v = mantissa(rng) * std::pow(10.0F, static_cast<float>(exponent(rng)));
    const std::string s = f32(v, 9);
    const float back = std::strtof(s.c_str(), nullptr);
    EXPECT_LE(std::fabs(back - v), 2.0F * (std::nextafter(v, INFINITY) - v)) << s;
  }
}

TEST(TextWriter, NeverWritesPastItsBuffer) {
  std::array<char, 8> buf{};
  buf.fill('x');
  TextWriter w(std::span<char>(buf.data(), 5));
  w.text("abcdefgh");
  EXPECT_TRUE(w.truncated());
  EXPECT_EQ(w.view(), "abcd");
  EXPECT_EQ(buf[4], '\0');
  EXPECT_EQ(buf[5], 'x');  // untouched guard
}

TEST(TextWriter, ACutFloatIsThePrefixOfTheWholeText) {
  // f32 collects its characters before writing them: cut anywhere, the
  // output must still be the prefix of the whole text, flagged as cut.
  for (const float v : {-1.25e-5F, 213333.0F, -INFINITY, 0.00622F, -2.4025e10F}) {
    const std::string whole = f32(v, 9);
    for (std::size_t n = 1; n <= whole.size() + 1U; ++n) {
      std::array<char, 40> buf{};
      buf.fill('x');
      TextWriter w(std::span<char>(buf.data(), n));
      w.f32(v, 9);
      EXPECT_EQ(std::string(w.view()), whole.substr(0, n - 1U)) << whole << " in " << n;
      EXPECT_EQ(w.truncated(), whole.size() > n - 1U) << whole << " in " << n;
      EXPECT_EQ(buf[n], 'x');  // untouched guard
    }
  }
}

}  // namespace
}  // namespace radavoid
