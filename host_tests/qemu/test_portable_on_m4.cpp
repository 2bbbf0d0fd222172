// Portable project code on the emulated Cortex-M4F: the same checks as the
// host suites, with answers worked out by hand, on the target's instruction
// set, float unit and libccd built in single precision.
#include <cmath>

#include <array>
#include <string_view>

#include "avoidance/swept_disc_check.hpp"
#include "common/text_writer.hpp"
#include "cortex_m4/startup.hpp"
#include "firmware/config/config.hpp"
#include "firmware/self_test.hpp"
#include "hal/radar_front_end.hpp"
#include "qtest.hpp"
#include "tracking/mahalanobis.hpp"

namespace {
using namespace radavoid;

void mahalanobis_on_target() {
  // S = [[2, 1, 0], [1, 2, 0], [0, 0, 4]], nu = (1, 1, 2):
  // S^-1 upper block = 1/3 [[2, -1], [-1, 2]] -> (1,1) gives 2/3; 2^2 / 4 = 1.
  tracking::MeasurementMatrix s;
  s << 2.0F, 1.0F, 0.0F, 1.0F, 2.0F, 0.0F, 0.0F, 0.0F, 4.0F;
  const tracking::MeasurementVector nu(1.0F, 1.0F, 2.0F);
  const auto r = tracking::mahalanobis_squared(nu, s);
  QCHECK(r.valid);
  QCHECK_NEAR(r.distance_squared, 2.0F / 3.0F + 1.0F, 1e-5F);
  s(0, 1) = 3.0F;
  s(1, 0) = 3.0F;  // det of the upper block < 0: indefinite
  QCHECK(!tracking::mahalanobis_squared(nu, s).valid);
}

void swept_disc_on_target() {
  using avoidance::ContactStatus;
  // Path along x from 0 to 3 m, vehicle radius 0.2 m, obstacle radius 0.3 m:
  // contact iff the obstacle is within 0.5 m of the segment.
  const avoidance::SweptDisc path{{0.0F, 0.0F}, {3.0F, 0.0F}, 0.2F};
  QCHECK(avoidance::swept_disc_contact(path, {{1.5F, 0.48F}, 0.3F}) == ContactStatus::kContact);
  QCHECK(avoidance::swept_disc_contact(path, {{1.5F, -0.52F}, 0.3F}) == ContactStatus::kClear);
  // Beyond the end: distance to (3, 0) is hypot(0.3, 0.3) = 0.424 < 0.5.
  QCHECK(avoidance::swept_disc_contact(path, {{3.3F, 0.3F}, 0.3F}) == ContactStatus::kContact);
  QCHECK(avoidance::swept_disc_contact(path, {{3.4F, 0.4F}, 0.3F}) == ContactStatus::kClear);
  QCHECK(avoidance::swept_disc_contact(path, {{1.0F, 0.0F}, -0.3F}) == ContactStatus::kInvalidInput);
}

void radar_limits_on_target() {
  hal::RadarConfig c{};
  QCHECK(hal::validate(c) == hal::RadarStatus::kOk);
  c.samples_per_chirp = 128;  // 600 us of samples in a 300 us chirp
  QCHECK(hal::validate(c) == hal::RadarStatus::kInvalidConfig);
}

void float_unit_works() {
  // The FPU must be on (CPACR) and hard-float ABI in use: sqrtf of 2 to float precision.
  volatile float two = 2.0F;
  QCHECK_NEAR(std::sqrt(static_cast<float>(two)), 1.41421356F, 1e-6F);
}

void config_on_target() {
  // The configuration text path on the target: parse, reject, write back.
  fw::config::FirmwareConfig c{};
  fw::config::ConfigReport report;
  QCHECK(fw::config::load_config_text("samples_per_chirp = 128\nsample_rate_hz = 426667\n", c, report) ==
         fw::config::ConfigStatus::kOk);
  QCHECK(c.radar.samples_per_chirp == 128);
  QCHECK(fw::config::load_config_text("samples_per_chirp = 96\n", c, report) == fw::config::ConfigStatus::kRejected);
  std::array<char, 96> buf{};
  TextWriter w(buf);
  fw::config::describe_error(report.errors[0], w);
  QCHECK(w.view() == std::string_view("line 1: samples_per_chirp = 96: out of range, allowed 32..256, a power of two"));
  TextWriter f(buf);
  f.f32(0.00622F).text(" ").f32(-8.0F).text(" ").u64(24'025'000'000ULL);
  QCHECK(f.view() == std::string_view("0.00622 -8 24025000000"));
}

// Uses about 3 KiB of stack that the compiler cannot optimise away.
[[gnu::noinline]] std::uint32_t deep_stack_use() {
  volatile std::uint8_t buffer[3072];
  for (std::size_t i = 0; i < sizeof buffer; ++i) buffer[i] = static_cast<std::uint8_t>(i);
  std::uint32_t sum = 0;
  for (std::size_t i = 0; i < sizeof buffer; i += 64) sum += buffer[i];
  return sum;
}

void stack_painting_measures_the_high_water_mark() {
  const std::uint32_t before = board::stack_high_water_bytes();
  QCHECK(before > 0U && before < board::stack_size_bytes());
  QCHECK(deep_stack_use() > 0U);
  const std::uint32_t after = board::stack_high_water_bytes();
  QCHECK(after >= 3072U);
  QCHECK(after >= before && after < board::stack_size_bytes());
}

}  // namespace

extern "C" int app_main() {
  stack_painting_measures_the_high_water_mark();
  config_on_target();
  float_unit_works();
  mahalanobis_on_target();
  swept_disc_on_target();
  radar_limits_on_target();
  QCHECK(radavoid::fw::run_self_test() == 0U);
  radavoid::qtest::finish();
}
