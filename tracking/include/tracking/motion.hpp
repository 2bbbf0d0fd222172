#pragma once
/// @file
/// The tracker's filter: Cartesian state in the radar's body frame (x forward,
/// y left), polar measurements (range, bearing, radial velocity), an extended
/// Kalman filter with a Joseph-form update, and the vehicle's own motion in
/// the prediction (docs/method.md section 3).
///
/// State: position of the object relative to the radar, then the object's own
/// (absolute, over-ground) velocity and, for the constant-acceleration model,
/// acceleration, all expressed in the current body axes:
///   CV: [x_m, y_m, vx_abs_mps, vy_abs_mps]                      (N = 4)
///   CA: [x_m, y_m, vx_abs_mps, vy_abs_mps, ax_mps2, ay_mps2]    (N = 6)
/// With the vehicle moving at v_ego and turning at omega, a static object has
/// zero state velocity and stays exactly static under the prediction; its
/// velocity relative to the vehicle is v_abs - v_ego - omega x p.

#include <Eigen/Core>
#include <cstdint>

#include "tracking/mahalanobis.hpp"

namespace radavoid::tracking {

/// The vehicle's motion over one frame, body frame of the radar.
struct EgoMotion {
  float vx_mps = 0.0F;        ///< vehicle velocity over ground, body x (forward)
  float vy_mps = 0.0F;        ///< vehicle velocity over ground, body y (left)
  float yaw_rate_rps = 0.0F;  ///< positive turning left (counter-clockwise seen from above)
  bool valid = false;         ///< false: unknown (the tracker then assumes zero with a large variance)
  /// 1-sigma error of vx/vy (e.g. from the radar-only estimate), [0, 5] m/s;
  /// 0: the tracker's configured ego_velocity_sigma_mps.
  float velocity_sigma_mps = 0.0F;
};

enum class MotionModel : std::uint8_t {
  kConstantVelocity = 0,      ///< white-noise acceleration, N = 4
  kConstantAcceleration = 1,  ///< white-noise jerk, N = 6 (the paper's model)
};

template <int N>
using StateVector = Eigen::Matrix<float, N, 1>;
template <int N>
using StateMatrix = Eigen::Matrix<float, N, N>;
template <int N>
using MeasurementJacobian = Eigen::Matrix<float, 3, N>;

/// Process-noise and ego-motion inputs of one prediction.
struct PredictionNoise {
  float process_psd = 0.0F;                  ///< CV: acceleration PSD m^2/s^3; CA: jerk PSD m^2/s^5
  float ego_velocity_variance_m2ps2 = 0.0F;  ///< per axis, uncertainty of the ego velocity used
};

/// x <- F x + u, P <- F P F^T + Q over dt_s with the ego motion (assumed
/// finite; the tracker validates it). Exact for a static object.
template <int N>
void predict_state(StateVector<N>& x, StateMatrix<N>& P, float dt_s, const EgoMotion& ego,
                   const PredictionNoise& noise) noexcept;

/// Predicted polar measurement h(x) and its Jacobian. Returns false when the
/// object is too close to the radar for the polar model (range < 1 cm) or the
/// result is not finite.
template <int N>
[[nodiscard]] bool predict_measurement(const StateVector<N>& x, const EgoMotion& ego, MeasurementVector& z_hat,
                                       MeasurementJacobian<N>& H) noexcept;

/// Innovation z - z_hat with the bearing wrapped to (-pi, pi].
[[nodiscard]] MeasurementVector innovation(const MeasurementVector& z, const MeasurementVector& z_hat) noexcept;

/// Joseph-form update, P kept symmetric positive semi-definite. Returns false
/// (x and P untouched) when S = H P H^T + R is not positive definite or the
/// result is not finite.
template <int N>
[[nodiscard]] bool update_state(StateVector<N>& x, StateMatrix<N>& P, const MeasurementVector& nu,
                                const MeasurementJacobian<N>& H, const MeasurementMatrix& R) noexcept;

}  // namespace radavoid::tracking
