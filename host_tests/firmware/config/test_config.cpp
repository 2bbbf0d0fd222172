#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <string>
#include <vector>

#include "firmware/config/config.hpp"

namespace radavoid::fw::config {
namespace {

std::string describe(const ConfigError& e) {
  std::array<char, 256> buf{};
  TextWriter w(buf);
  describe_error(e, w);
  return std::string(w.view());
}

std::string text_of(const FirmwareConfig& c) {
  static std::array<char, kMaxConfigTextBytes> buf{};
  TextWriter w(buf);
  write_config_text(c, w);
  EXPECT_FALSE(w.truncated());
  return std::string(w.view());
}

bool same(const FirmwareConfig& a, const FirmwareConfig& b) {
  return text_of(a) == text_of(b);
}

TEST(Config, DefaultsAreInterfaceDefaultsAndRoundTrip) {
  const FirmwareConfig defaults{};
  const std::string text = text_of(defaults);
  EXPECT_NE(text.find("chirps_per_frame = 16\n"), std::string::npos);
  EXPECT_NE(text.find("start_frequency_hz = 24025000000\n"), std::string::npos);
  FirmwareConfig changed{};
  changed.radar.chirps_per_frame = 32;
  ConfigReport report;
  ASSERT_EQ(load_config_text(text, changed, report), ConfigStatus::kOk);
  EXPECT_TRUE(same(changed, defaults));
  EXPECT_EQ(report.keys_set, keys().size());
}

TEST(Config, LoadsTheInterfaceExampleSubset) {
  FirmwareConfig c{};
  ConfigReport report;
  const char* text =
      "# Position2Go, ODA-like geometry\n"
      "chirps_per_frame = 16\n"
      "samples_per_chirp = 128\n"
      "sample_rate_hz = 426667   # 128 samples in 300 us\n"
      "chirp_time_us = 300\n"
      "\n"
      "frame_period_ms = 40\n";
  ASSERT_EQ(load_config_text(text, c, report), ConfigStatus::kOk) << describe(report.errors[0]);
  EXPECT_EQ(c.radar.samples_per_chirp, 128);
  EXPECT_EQ(c.radar.sample_rate_hz, 426'667U);
  EXPECT_EQ(c.radar.frame_period_ms, 40U);
  EXPECT_EQ(report.keys_set, 5U);
}

TEST(Config, UnknownKeyIsNamedAndNothingChanges) {
  FirmwareConfig c{};
  ConfigReport report;
  EXPECT_EQ(load_config_text("chirps_per_frame = 32\nchirp_per_frame = 16\n", c, report), ConfigStatus::kRejected);
  EXPECT_EQ(c.radar.chirps_per_frame, 16);  // the valid first line was not applied either
  ASSERT_EQ(report.count, 1U);
  EXPECT_EQ(report.errors[0].kind, ConfigErrorKind::kUnknownKey);
  EXPECT_EQ(describe(report.errors[0]), "line 2: unknown key 'chirp_per_frame'");
}

TEST(Config, OutOfRangeNamesTheKeyAndItsRange) {
  FirmwareConfig c{};
  ConfigReport report;
  EXPECT_EQ(load_config_text("samples_per_chirp = 300\npga_gain_code = 9\ntx_enabled = maybe\n", c, report),
            ConfigStatus::kRejected);
  ASSERT_EQ(report.count, 3U);
  EXPECT_EQ(describe(report.errors[0]),
            "line 1: samples_per_chirp = 300: out of range, allowed 32..256, a power of two");
  EXPECT_EQ(describe(report.errors[1]), "line 2: pga_gain_code = 9: out of range, allowed 0..7");
  EXPECT_EQ(describe(report.errors[2]), "line 3: tx_enabled = maybe: not a valid value, allowed true or false");
  // 96 is inside 32..256 but not a power of two.
  EXPECT_EQ(load_config_text("samples_per_chirp = 96\n", c, report), ConfigStatus::kRejected);
  EXPECT_EQ(report.errors[0].kind, ConfigErrorKind::kOutOfRange);
  EXPECT_EQ(load_config_text("sample_rate_hz = -5\n", c, report), ConfigStatus::kRejected);
  EXPECT_EQ(load_config_text("sample_rate_hz = 99999999999999999999999\n", c, report), ConfigStatus::kRejected);
  EXPECT_EQ(report.errors[0].kind, ConfigErrorKind::kOutOfRange);
}

TEST(Config, CrossFieldRulesAreCheckedAfterAllKeys) {
  FirmwareConfig c{};
  ConfigReport report;
  // 128 samples at the default 213 333 Hz cannot fit a 300 us chirp.
  EXPECT_EQ(load_config_text("samples_per_chirp = 128\n", c, report), ConfigStatus::kRejected);
  ASSERT_EQ(report.count, 1U);
  EXPECT_EQ(report.errors[0].kind, ConfigErrorKind::kInconsistent);
  EXPECT_NE(describe(report.errors[0]).find("samples_per_chirp"), std::string::npos);
  EXPECT_EQ(c.radar.samples_per_chirp, 64);
  // Leaving the ISM band.
  EXPECT_EQ(load_config_text("start_frequency_hz = 24100000000\n", c, report), ConfigStatus::kRejected);
  EXPECT_NE(describe(report.errors[0]).find("24.225 GHz"), std::string::npos);
}

TEST(Config, MalformedDuplicateAndOverlongLinesAreRejected) {
  FirmwareConfig c{};
  ConfigReport report;
  EXPECT_EQ(load_config_text("chirps_per_frame 16\n", c, report), ConfigStatus::kRejected);
  EXPECT_EQ(report.errors[0].kind, ConfigErrorKind::kMalformedLine);
  EXPECT_EQ(load_config_text("chirps_per_frame = 16\nchirps_per_frame = 32\n", c, report), ConfigStatus::kRejected);
  EXPECT_EQ(report.errors[0].kind, ConfigErrorKind::kDuplicateKey);
  EXPECT_EQ(report.errors[0].line, 2U);
  const std::string long_line = "chirps_per_frame = 16 #" + std::string(kMaxConfigLineChars, 'x') + "\n";
  EXPECT_EQ(load_config_text(long_line, c, report), ConfigStatus::kRejected);
  EXPECT_EQ(load_config_text(std::string(kMaxConfigTextBytes + 1, '\n'), c, report), ConfigStatus::kRejected);
  EXPECT_EQ(report.errors[0].kind, ConfigErrorKind::kTextTooLong);
}

TEST(Config, ManyErrorsAreCountedBeyondTheKeptOnes) {
  FirmwareConfig c{};
  ConfigReport report;
  std::string text;
  for (int i = 0; i < 20; ++i) text += "nonsense_" + std::to_string(i) + " = 1\n";
  EXPECT_EQ(load_config_text(text, c, report), ConfigStatus::kRejected);
  EXPECT_EQ(report.count, kMaxConfigErrors);
  EXPECT_EQ(report.errors_total, 20U);
}

TEST(Config, SetAndGetOneKey) {
  FirmwareConfig c{};
  ConfigError error;
  EXPECT_EQ(set_config_value(c, "frame_period_ms", " 100 ", error), ConfigStatus::kOk);
  EXPECT_EQ(c.radar.frame_period_ms, 100U);
  std::array<char, 32> buf{};
  TextWriter w(buf);
  EXPECT_EQ(write_config_value(c, "frame_period_ms", w), ConfigStatus::kOk);
  EXPECT_EQ(w.view(), "100");
  // Alone in range, together impossible: 64 chirps x 500 us = 32 ms > 20 ms.
  EXPECT_EQ(set_config_value(c, "frame_period_ms", "20", error), ConfigStatus::kOk);
  EXPECT_EQ(set_config_value(c, "chirps_per_frame", "64", error), ConfigStatus::kRejected);
  EXPECT_EQ(error.kind, ConfigErrorKind::kInconsistent);
  EXPECT_EQ(c.radar.chirps_per_frame, 16);
  EXPECT_EQ(set_config_value(c, "no_such_key", "1", error), ConfigStatus::kRejected);
  EXPECT_EQ(error.kind, ConfigErrorKind::kUnknownKey);
}

TEST(Config, EveryKeyIsDocumentedAndUnique) {
  for (std::size_t i = 0; i < keys().size(); ++i) {
    EXPECT_FALSE(keys()[i].meaning.empty()) << keys()[i].name;
    for (std::size_t j = i + 1; j < keys().size(); ++j) EXPECT_NE(keys()[i].name, keys()[j].name);
  }
}

}  // namespace
}  // namespace radavoid::fw::config

namespace radavoid::fw::config {
namespace {

TEST(ConfigStages, TheInterfaceExampleLoadsWhole) {
  FirmwareConfig c{};
  ConfigReport report;
  const char* text =
      "chirps_per_frame = 16\nsamples_per_chirp = 64\nsample_rate_hz = 213333\nchirp_time_us = 300\n"
      "chirp_repetition_us = 500\nframe_period_ms = 50\nstart_frequency_hz = 24025000000\n"
      "bandwidth_hz = 200000000\nrx_spacing_m = 0.00622\nangle_offset_deg = 0\niq_swap = false\nrx_swap = false\n";
  ASSERT_EQ(load_config_text(text, c, report), ConfigStatus::kOk) << describe(report.errors[0]);
  EXPECT_EQ(report.keys_set, 12U);
  EXPECT_FLOAT_EQ(c.detector.rx_spacing_m, 0.00622F);
}

TEST(ConfigStages, EnumsChannelOrderAndIntervalsWithTheirAllowedValues) {
  FirmwareConfig c{};
  ConfigReport report;
  ASSERT_EQ(load_config_text("range_window = blackman\ncfar_kind = os\navoid_mode = sidestep\n"
                             "command_mode = attitude\nmsp_version = v2\nrc_channel_order = TAER\n"
                             "tracker.motion_model = ca\n",
                             c, report),
            ConfigStatus::kOk)
      << describe(report.errors[0]);
  EXPECT_EQ(c.detector.range_window, dsp::WindowKind::kBlackman);
  EXPECT_EQ(c.detector.cfar_kind, dsp::CfarKind::kOrderedStatistic);
  EXPECT_EQ(c.planner.mode, avoidance::PlannerMode::kSidestep);
  EXPECT_EQ(c.shaper.mode, avoidance::CommandMode::kAttitude);
  EXPECT_EQ(c.link.version, msp::Version::kV2);
  EXPECT_EQ(c.link.channel_order, (std::array<char, 4>{'T', 'A', 'E', 'R'}));
  EXPECT_EQ(c.tracker.motion_model, tracking::MotionModel::kConstantAcceleration);

  EXPECT_EQ(load_config_text("range_window = kaiser\nrc_channel_order = AETT\nrx_spacing_m = 0\n"
                             "tracker.detection_probability = 1\n",
                             c, report),
            ConfigStatus::kRejected);
  ASSERT_EQ(report.count, 4U);
  EXPECT_EQ(
      describe(report.errors[0]),
      "line 1: range_window = kaiser: not a valid value, allowed rectangular | hann | blackman | blackman_harris | "
      "chebyshev");
  EXPECT_EQ(describe(report.errors[1]),
            "line 2: rc_channel_order = AETT: not a valid value, allowed a permutation of AETR");
  EXPECT_EQ(describe(report.errors[2]), "line 3: rx_spacing_m = 0: out of range, allowed (0, 0.02]");
  EXPECT_EQ(describe(report.errors[3]), "line 4: tracker.detection_probability = 1: out of range, allowed (0, 1)");
}

TEST(ConfigStages, StagesAreCheckedTogetherAndShareOneValuePerKey) {
  FirmwareConfig c{};
  ConfigReport report;
  // 50 m is beyond the unambiguous range c fs / 4S = 24 m at the defaults.
  EXPECT_EQ(load_config_text("max_range_m = 50\n", c, report), ConfigStatus::kRejected);
  EXPECT_EQ(report.errors[0].kind, ConfigErrorKind::kInconsistent);
  EXPECT_EQ(load_config_text("rc_neutral_us = 2100\n", c, report), ConfigStatus::kRejected);
  EXPECT_NE(describe(report.errors[0]).find("rc_neutral_us"), std::string::npos);
  // One key, every stage: the detector's geometry follows the radar's, the
  // shaper's limits follow the link's.
  ASSERT_EQ(load_config_text("samples_per_chirp = 128\nsample_rate_hz = 426667\nrc_max_us = 1900\n", c, report),
            ConfigStatus::kOk);
  const FirmwareConfig d = c.derived();
  EXPECT_EQ(d.detector.samples_per_chirp, 128);
  EXPECT_EQ(d.detector.sample_rate_hz, 426'667U);
  EXPECT_EQ(d.shaper.rc_max_us, 1900);
  EXPECT_EQ(dsp::validate(d.detector), dsp::DetectorStatus::kOk);
}

TEST(ConfigStages, EveryDefaultIsInsideItsOwnRange) {
  // Writing the defaults and loading them back goes through every key's range check.
  const FirmwareConfig defaults{};
  FirmwareConfig c{};
  ConfigReport report;
  ASSERT_EQ(load_config_text(text_of(defaults), c, report), ConfigStatus::kOk) << describe(report.errors[0]);
  EXPECT_EQ(report.keys_set, keys().size());
  EXPECT_TRUE(same(c, defaults));
}

}  // namespace
}  // namespace radavoid::fw::config

namespace radavoid::fw::config {
namespace {

// describe_error's sentences, pinned: the expected text is assembled here from
// the documented wording and each key's own KeyInfo (numbers as TextWriter
// writes them, which test_text_writer.cpp pins), so a change of wording,
// order, punctuation or truncation in describe_error fails.

ConfigError error_of(ConfigErrorKind kind, std::uint16_t line, int key_index, std::string_view key,
                     std::string_view value, const char* detail = "") {
  ConfigError e;
  e.kind = kind;
  e.line = line;
  e.key_index = static_cast<std::int16_t>(key_index);
  const std::size_t nk = std::min(key.size(), e.key.size() - 1U);
  const std::size_t nv = std::min(value.size(), e.value.size() - 1U);
  std::memcpy(e.key.data(), key.data(), nk);
  std::memcpy(e.value.data(), value.data(), nv);
  e.detail = detail;
  return e;
}

std::string number(float v) {
  std::array<char, 32> buf{};
  TextWriter w(buf);
  w.f32(v);
  return std::string(w.view());
}

/// ", allowed ..." as config.hpp documents each key type.
std::string allowed(const KeyInfo& k) {
  switch (k.type) {
    case KeyType::kBool:
      return ", allowed true or false";
    case KeyType::kF32:
      return std::string(", allowed ") + (k.min_exclusive ? "(" : "[") + number(k.min_f32) + ", " + number(k.max_f32) +
             (k.max_exclusive ? ")" : "]");
    case KeyType::kEnum: {
      std::string s = ", allowed ";
      for (std::size_t i = 0; i < k.names.size(); ++i) s += (i == 0 ? "" : " | ") + std::string(k.names[i]);
      return s;
    }
    case KeyType::kChannelOrder:
      return ", allowed a permutation of AETR";
    case KeyType::kU8:
    case KeyType::kU16:
    case KeyType::kU32:
    case KeyType::kU64:
      break;
  }
  return ", allowed " + std::to_string(k.min_int) + ".." + std::to_string(k.max_int) +
         (k.power_of_two ? ", a power of two" : "");
}

TEST(ConfigErrorText, MalformedLineGivesTheLineAndTheLimit) {
  FirmwareConfig c{};
  ConfigReport report;
  ASSERT_EQ(load_config_text("chirps_per_frame = 16\n\nchirps_per_frame 16\n", c, report), ConfigStatus::kRejected);
  ASSERT_EQ(report.count, 1U);
  EXPECT_EQ(describe(report.errors[0]),
            "line 3: not a 'key = value' line (or longer than " + std::to_string(kMaxConfigLineChars) + " characters)");
}

TEST(ConfigErrorText, DuplicateKeyIsNamedWithItsSecondLine) {
  FirmwareConfig c{};
  ConfigReport report;
  ASSERT_EQ(load_config_text("chirps_per_frame = 16\nchirps_per_frame = 32\n", c, report), ConfigStatus::kRejected);
  EXPECT_EQ(describe(report.errors[0]), "line 2: key 'chirps_per_frame' given twice");
}

TEST(ConfigErrorText, UnknownKeyWithoutALineHasNoLinePrefix) {
  FirmwareConfig c{};
  ConfigError error;
  ASSERT_EQ(set_config_value(c, "no_such_key", "1", error), ConfigStatus::kRejected);
  EXPECT_EQ(describe(error), "unknown key 'no_such_key'");
}

TEST(ConfigErrorText, TooLongTextGivesTheLimitInBytes) {
  FirmwareConfig c{};
  ConfigReport report;
  ASSERT_EQ(load_config_text(std::string(kMaxConfigTextBytes + 1, '\n'), c, report), ConfigStatus::kRejected);
  EXPECT_EQ(describe(report.errors[0]),
            "configuration text longer than " + std::to_string(kMaxConfigTextBytes) + " bytes");
}

TEST(ConfigErrorText, InconsistentGivesTheRuleItBroke) {
  FirmwareConfig c{};
  ConfigReport report;
  ASSERT_EQ(load_config_text("samples_per_chirp = 128\n", c, report), ConfigStatus::kRejected);
  ASSERT_EQ(report.errors[0].kind, ConfigErrorKind::kInconsistent);
  ASSERT_NE(report.errors[0].detail[0], '\0');
  EXPECT_EQ(describe(report.errors[0]), std::string("inconsistent configuration: ") + report.errors[0].detail);
}

TEST(ConfigErrorText, InclusiveFloatRangeHasSquareBrackets) {
  // config.hpp: [cruise_speed_mps] [0, 20].
  FirmwareConfig c{};
  ConfigReport report;
  ASSERT_EQ(load_config_text("cruise_speed_mps = 30\n", c, report), ConfigStatus::kRejected);
  EXPECT_EQ(describe(report.errors[0]), "line 1: cruise_speed_mps = 30: out of range, allowed [0, 20]");
}

TEST(ConfigErrorText, EveryKeyBadOrOutOfRangeNamesItsAllowedValues) {
  ASSERT_FALSE(keys().empty());
  for (std::size_t i = 0; i < keys().size(); ++i) {
    const KeyInfo& k = keys()[i];
    const std::string key(k.name.substr(0, ConfigError{}.key.size() - 1U));  // as kept in the error
    const std::string head = "line 65535: " + key + " = 12x: ";
    EXPECT_EQ(describe(error_of(ConfigErrorKind::kBadValue, 65535, static_cast<int>(i), key, "12x")),
              head + "not a valid value" + allowed(k));
    EXPECT_EQ(describe(error_of(ConfigErrorKind::kOutOfRange, 65535, static_cast<int>(i), key, "12x")),
              head + "out of range" + allowed(k));
  }
}

TEST(ConfigErrorText, ValueErrorWithoutAKnownKeyHasNoAllowedPart) {
  const auto n = static_cast<int>(keys().size());
  EXPECT_EQ(describe(error_of(ConfigErrorKind::kOutOfRange, 0, n, "x", "1")), "x = 1: out of range");
  EXPECT_EQ(describe(error_of(ConfigErrorKind::kBadValue, 4, -1, "x", "1")), "line 4: x = 1: not a valid value");
}

TEST(ConfigErrorText, ASmallBufferGetsThePrefixOfTheWholeSentence) {
  const ConfigError errors[] = {
      error_of(ConfigErrorKind::kOutOfRange, 12, 0, std::string(keys()[0].name), "300"),
      error_of(ConfigErrorKind::kMalformedLine, 1, -1, "", ""),
      error_of(ConfigErrorKind::kInconsistent, 0, -1, "", "", "a rule"),
  };
  for (const ConfigError& e : errors) {
    const std::string whole = describe(e);
    for (std::size_t n = 1; n <= whole.size() + 1U; ++n) {
      std::vector<char> buf(n + 1U, 'x');
      TextWriter w(std::span<char>(buf.data(), n));
      describe_error(e, w);
      EXPECT_EQ(std::string(w.view()), whole.substr(0, n - 1U)) << n;
      EXPECT_EQ(w.truncated(), whole.size() > n - 1U) << n;
      EXPECT_EQ(buf[n - 1U], '\0');
      EXPECT_EQ(buf[n], 'x');  // untouched guard
    }
  }
}

}  // namespace
}  // namespace radavoid::fw::config
