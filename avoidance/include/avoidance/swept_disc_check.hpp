#pragma once
/// @file
/// Exact convex check: does the vehicle's disc, swept along a straight path
/// over the horizon, touch an obstacle's (inflated) disc? In 3-D both are
/// extruded to unit-height prisms (a capsule-shaped slab and a cylinder), and
/// libccd's MPR decides intersection with the allocation-free call only.
/// Body frame, x forward, y left, metres.
/// (Disc against swept disc has a closed form, which the planner uses:
/// velocity_obstacle.hpp. swept_disc_contact stays as the power-on self-test
/// of the libccd build; the planner's libccd check is the ellipse below.)

#include <cstdint>

namespace radavoid::avoidance {

struct Point2 {
  float x_m = 0.0F;
  float y_m = 0.0F;
};

struct SweptDisc {
  Point2 start;           ///< centre at the start of the horizon
  Point2 end;             ///< centre at the end of the horizon
  float radius_m = 0.0F;  ///< > 0
};

struct Disc {
  Point2 centre;
  float radius_m = 0.0F;  ///< > 0
};

enum class [[nodiscard]] ContactStatus : std::uint8_t{
    kClear = 0,     ///< no contact
    kContact,       ///< the shapes touch or overlap
    kInvalidInput,  ///< a value is not finite or a radius is not positive
};

/// Upper bound of libccd's iterations for one check (bounded run time).
inline constexpr unsigned long kCcdMaxIterations = 64;

[[nodiscard]] ContactStatus swept_disc_contact(const SweptDisc& vehicle, const Disc& obstacle) noexcept;

/// An obstacle whose position is uncertain: the k-sigma ellipse of its
/// position covariance, `{c + x : x^T (k^2 Sigma)^-1 x <= 1}`, Minkowski-summed
/// with a disc of `radius_m` (>= 0). Convex; its support in direction d is
/// c + r d/|d| + k Sigma d / sqrt(d^T Sigma d).
struct InflatedEllipse {
  Point2 centre;
  float radius_m = 0.0F;                              ///< >= 0
  float cov_m2[2][2] = {{0.0F, 0.0F}, {0.0F, 0.0F}};  ///< symmetric, positive semi-definite
  float k_sigma = 0.0F;                               ///< >= 0
};

/// Does the swept disc touch the inflated ellipse? No closed form exists for
/// a stadium against an ellipse, which is why this check is libccd's MPR
/// (allocation-free ccdMPRIntersect, at most kCcdMaxIterations iterations).
/// kInvalidInput for non-finite values, a vehicle radius <= 0, a negative
/// obstacle radius or k, or a covariance that is not symmetric PSD.
[[nodiscard]] ContactStatus swept_disc_ellipse_contact(const SweptDisc& vehicle,
                                                       const InflatedEllipse& obstacle) noexcept;

}  // namespace radavoid::avoidance
