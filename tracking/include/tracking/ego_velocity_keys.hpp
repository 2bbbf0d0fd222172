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
    keys::bool_key("ego.prior_fusion", &EgoVelocityConfig::prior_fusion,
                   "static returns one by one against the predicted own velocity (FC, command model), fused with it"),
    keys::float_key("ego.prior_gate_sigma", &EgoVelocityConfig::prior_gate_sigma, 0.0F, true, 10.0F, false,
                    "a static return's gate against the prediction, sigmas"),
    keys::float_key("ego.min_range_m", &EgoVelocityConfig::min_range_m, 0.0F, false, 10.0F, false,
                    "nearest return the fusion uses, m (the leakage, the near-range remainder)"),
    keys::bool_key("ego.fuse_with_model", &EgoVelocityConfig::fuse_with_model,
                   "static returns fused with the command model's prediction too (not only the FC's or none)"),
    keys::bool_key("ego.static_tracks_only", &EgoVelocityConfig::static_tracks_only,
                   "only returns at an obstacle the world model decided static are fused"),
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
