#pragma once
/// @file
/// Squared Mahalanobis distance of an innovation, the association cost's core
/// (docs/method.md section 3): d^2 = nu^T S^-1 nu, solved through a Cholesky
/// factorisation of S (never an explicit inverse).

#include <Eigen/Core>

namespace radavoid::tracking {

/// Polar measurement space: range (m), bearing (rad), radial velocity (m/s).
using MeasurementVector = Eigen::Matrix<float, 3, 1>;
using MeasurementMatrix = Eigen::Matrix<float, 3, 3>;

struct MahalanobisResult {
  float distance_squared = 0.0F;  ///< valid only when `valid`
  bool valid = false;             ///< false when S is not symmetric positive definite or values are not finite
};

[[nodiscard]] MahalanobisResult mahalanobis_squared(const MeasurementVector& innovation,
                                                    const MeasurementMatrix& innovation_covariance) noexcept;

}  // namespace radavoid::tracking
