#pragma once
/// @file
/// The radar-only ego-velocity estimator's configuration keys and the ranges
/// of its other fields, written here once: EgoVelocityEstimator::init checks
/// them with the tables; the firmware's key = value parser uses kEgoVelocityKeys.

#include "common/capacities.hpp"
#include "common/config_key.hpp"
#include "tracking/ego_velocity.hpp"

namespace radavoid::tracking {

using EgoVelocityKey = keys::Key<EgoVelocityConfig>;

/// The keys, in the order the configuration text lists them.
inline constexpr EgoVelocityKey kEgoVelocityKeys[] = {
    keys::float_key("ego.inlier_threshold_mps", &EgoVelocityConfig::inlier_threshold_mps, 0.0F, true, 5.0F, false,
                    "RANSAC inlier residual, m/s"),
    keys::integer_key("ego.min_inliers", &EgoVelocityConfig::min_inliers, 3, kMaxDetections,
                      "fewest inliers of a valid estimate"),
    keys::integer_key("ego.ransac_iterations", &EgoVelocityConfig::ransac_iterations, 1, kMaxEgoRansacIterations,
                      "RANSAC hypotheses"),
};

/// The fields without a configuration key: their ranges (meaning: the struct's comments), checked by
/// init() like the keys'.
inline constexpr EgoVelocityKey kEgoVelocityLimits[] = {
    keys::float_key("ego.radial_velocity_sigma_mps", &EgoVelocityConfig::radial_velocity_sigma_mps, 0.0F, true, 5.0F,
                    false, ""),
    keys::float_key("ego.min_inlier_fraction", &EgoVelocityConfig::min_inlier_fraction, 0.0F, false, 1.0F, false, ""),
    keys::float_key("ego.max_velocity_sigma_mps", &EgoVelocityConfig::max_velocity_sigma_mps, 0.0F, true, 10.0F, false,
                    ""),
    keys::float_key("ego.max_range_m", &EgoVelocityConfig::max_range_m, 0.0F, true, 1000.0F, false, ""),
    keys::float_key("ego.max_radial_velocity_mps", &EgoVelocityConfig::max_radial_velocity_mps, 0.0F, true, 300.0F,
                    false, ""),
};

}  // namespace radavoid::tracking
