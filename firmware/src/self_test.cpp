#include "firmware/self_test.hpp"

#include <cmath>

#include "avoidance/swept_disc_check.hpp"
#include "hal/radar_front_end.hpp"
#include "tracking/mahalanobis.hpp"

namespace radavoid::fw {
namespace {

std::uint32_t check_mahalanobis() noexcept {
  std::uint32_t failed = 0;
  // nu = (1 m, 0.1 rad, 0.5 m/s), S = diag(0.25, 0.01, 0.25): d^2 = 4 + 1 + 1 = 6.
  tracking::MeasurementVector nu;
  nu << 1.0F, 0.1F, 0.5F;
  tracking::MeasurementMatrix s = tracking::MeasurementMatrix::Zero();
  s.diagonal() << 0.25F, 0.01F, 0.25F;
  const auto r = tracking::mahalanobis_squared(nu, s);
  if (!r.valid || std::fabs(r.distance_squared - 6.0F) > 1e-4F) failed |= kSelfTestMahalanobis;
  // An indefinite "covariance" must be refused, not give a negative distance.
  s(2, 2) = -0.25F;
  if (tracking::mahalanobis_squared(nu, s).valid) failed |= kSelfTestMahalanobisRejectsIndefinite;
  return failed;
}

std::uint32_t check_swept_disc() noexcept {
  std::uint32_t failed = 0;
  // Vehicle radius 0.15 m sweeping 2 m forward; obstacle radius 0.25 m.
  // Contact exactly when the obstacle centre is within 0.40 m of the path.
  const avoidance::SweptDisc path{{0.0F, 0.0F}, {2.0F, 0.0F}, 0.15F};
  if (avoidance::swept_disc_contact(path, {{1.0F, 0.30F}, 0.25F}) != avoidance::ContactStatus::kContact) {
    failed |= kSelfTestSweptDiscContact;
  }
  if (avoidance::swept_disc_contact(path, {{1.0F, 0.50F}, 0.25F}) != avoidance::ContactStatus::kClear ||
      avoidance::swept_disc_contact(path, {{-1.0F, 0.0F}, 0.25F}) != avoidance::ContactStatus::kClear) {
    failed |= kSelfTestSweptDiscClear;
  }
  return failed;
}

std::uint32_t check_radar_limits() noexcept {
  const hal::RadarConfig defaults{};
  hal::RadarConfig out_of_band = defaults;
  out_of_band.bandwidth_hz = 250'000'000U;  // would leave the 24.025..24.225 GHz band
  const bool ok = hal::validate(defaults) == hal::RadarStatus::kOk &&
                  hal::validate(out_of_band) == hal::RadarStatus::kInvalidConfig;
  return ok ? 0U : static_cast<std::uint32_t>(kSelfTestRadarConfigLimits);
}

}  // namespace

std::uint32_t run_self_test() noexcept {
  return check_mahalanobis() | check_swept_disc() | check_radar_limits();
}

}  // namespace radavoid::fw
