#include "tracking/motion.hpp"

#include <Eigen/Cholesky>
#include <cmath>

#include "common/portable_math.hpp"

namespace radavoid::tracking {
namespace {

constexpr float kPi = 3.14159265358979F;
constexpr float kMinPolarRange_m = 0.01F;

}  // namespace

template <int N>
void predict_state(StateVector<N>& x, StateMatrix<N>& P, float dt_s, const EgoMotion& ego,
                   const PredictionNoise& noise) noexcept {
  static_assert(N == 4 || N == 6);
  const float dt = dt_s;
  const float dt2 = dt * dt;
  const float dt3 = dt2 * dt;
  // Kinematics over dt in the old body axes, then rotation of every
  // 2-vector into the new body axes (the body turned by omega dt):
  // F = Rot * F_kin. F is sparse, so F P F^T is applied as row and column
  // operations (a fraction of the dense 6x6 products).
  const float angle = -ego.yaw_rate_rps * dt;
  const bool turning = angle != 0.0F;
  float c = 1.0F;
  float s = 0.0F;
  if (turning) repeatable::sincosf(angle, s, c);
  const float half_dt2 = 0.5F * dt2;
  // State: x <- Rot (F_kin x - v_ego dt).
  StateVector<N> xk = x;
  for (int a = 0; a < 2; ++a) {
    if constexpr (N == 6) {
      xk(a) += dt * x(a + 2) + half_dt2 * x(a + 4);
      xk(a + 2) += dt * x(a + 4);
    } else {
      xk(a) += dt * x(a + 2);
    }
  }
  xk(0) -= ego.vx_mps * dt;
  xk(1) -= ego.vy_mps * dt;
  for (int k = 0; k < N; k += 2) {
    x(k) = c * xk(k) - s * xk(k + 1);
    x(k + 1) = s * xk(k) + c * xk(k + 1);
  }
  // Covariance: P <- F_kin P (rows), then (.) F_kin^T (columns).
  StateMatrix<N> P_new = P;
  for (int col = 0; col < N; ++col) {
    for (int a = 0; a < 2; ++a) {
      if constexpr (N == 6) {
        P_new(a, col) += dt * P_new(a + 2, col) + half_dt2 * P_new(a + 4, col);
        P_new(a + 2, col) += dt * P_new(a + 4, col);
      } else {
        P_new(a, col) += dt * P_new(a + 2, col);
      }
    }
  }
  for (int row = 0; row < N; ++row) {
    for (int a = 0; a < 2; ++a) {
      if constexpr (N == 6) {
        P_new(row, a) += dt * P_new(row, a + 2) + half_dt2 * P_new(row, a + 4);
        P_new(row, a + 2) += dt * P_new(row, a + 4);
      } else {
        P_new(row, a) += dt * P_new(row, a + 2);
      }
    }
  }
  if (turning) {  // Rot (.) Rot^T on each pair of rows, then of columns
    for (int k = 0; k < N; k += 2) {
      for (int col = 0; col < N; ++col) {
        const float a = P_new(k, col);
        const float b = P_new(k + 1, col);
        P_new(k, col) = c * a - s * b;
        P_new(k + 1, col) = s * a + c * b;
      }
    }
    for (int k = 0; k < N; k += 2) {
      for (int row = 0; row < N; ++row) {
        const float a = P_new(row, k);
        const float b = P_new(row, k + 1);
        P_new(row, k) = c * a - s * b;
        P_new(row, k + 1) = s * a + c * b;
      }
    }
  }
  // Process noise, identical on both axes (so rotation-invariant).
  const float q = noise.process_psd;
  if constexpr (N == 4) {
    const float qpp = q * dt3 / 3.0F;
    const float qpv = q * dt2 / 2.0F;
    const float qvv = q * dt;
    for (int a = 0; a < 2; ++a) {
      P_new(a, a) += qpp;
      P_new(a, a + 2) += qpv;
      P_new(a + 2, a) += qpv;
      P_new(a + 2, a + 2) += qvv;
    }
  } else {
    const float dt4 = dt2 * dt2;
    const float dt5 = dt4 * dt;
    const float qm[3][3] = {
        {dt5 / 20.0F, dt4 / 8.0F, dt3 / 6.0F}, {dt4 / 8.0F, dt3 / 3.0F, dt2 / 2.0F}, {dt3 / 6.0F, dt2 / 2.0F, dt}};
    for (int a = 0; a < 2; ++a)
      for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 3; ++k) P_new(a + 2 * r, a + 2 * k) += q * qm[r][k];
  }
  const float ego_pos_var = noise.ego_velocity_variance_m2ps2 * dt2;
  P_new(0, 0) += ego_pos_var;
  P_new(1, 1) += ego_pos_var;
  P = 0.5F * (P_new + P_new.transpose());
}

template <int N>
bool predict_measurement(const StateVector<N>& x, const EgoMotion& ego, MeasurementVector& z_hat,
                         MeasurementJacobian<N>& H) noexcept {
  const float px = x(0);
  const float py = x(1);
  const float r2 = px * px + py * py;
  const float r = std::sqrt(r2);
  if (!(r >= kMinPolarRange_m)) return false;
  // Relative velocity along the line of sight: the rotation term omega x p is
  // perpendicular to p and drops out.
  const float vrx = x(2) - ego.vx_mps;
  const float vry = x(3) - ego.vy_mps;
  const float inv_r = 1.0F / r;
  const float ux = px * inv_r;
  const float uy = py * inv_r;
  const float vr = ux * vrx + uy * vry;
  z_hat << r, repeatable::atan2f(py, px), vr;
  H.setZero();
  H(0, 0) = ux;
  H(0, 1) = uy;
  H(1, 0) = -py / r2;
  H(1, 1) = px / r2;
  H(2, 0) = (vrx - vr * ux) * inv_r;
  H(2, 1) = (vry - vr * uy) * inv_r;
  H(2, 2) = ux;
  H(2, 3) = uy;
  return z_hat.allFinite() && H.allFinite();
}

MeasurementVector innovation(const MeasurementVector& z, const MeasurementVector& z_hat) noexcept {
  MeasurementVector nu = z - z_hat;
  if (nu(1) > kPi) nu(1) -= 2.0F * kPi;
  if (nu(1) <= -kPi) nu(1) += 2.0F * kPi;
  return nu;
}

template <int N>
bool update_state(StateVector<N>& x, StateMatrix<N>& P, const MeasurementVector& nu, const MeasurementJacobian<N>& H,
                  const MeasurementMatrix& R) noexcept {
  const Eigen::Matrix<float, N, 3> PHt = P * H.transpose();
  const MeasurementMatrix S_raw = H * PHt + R;
  // Symmetrise into a new matrix (S = (S + S^T) / 2 in place would alias).
  const MeasurementMatrix S = 0.5F * (S_raw + S_raw.transpose());
  const Eigen::LLT<MeasurementMatrix> llt(S);
  if (llt.info() != Eigen::Success) return false;
  // K = P H^T S^-1 through the Cholesky factor, one row at a time
  // (S symmetric: row c of K is S^-1 times row c of P H^T). Vector solves
  // only: Eigen's matrix right-hand-side solver may allocate a workspace.
  Eigen::Matrix<float, N, 3> K;
  for (int c = 0; c < N; ++c) {
    const MeasurementVector rhs = PHt.row(c).transpose();
    K.row(c) = llt.solve(rhs).transpose();
  }
  const StateVector<N> x_new = x + K * nu;
  const StateMatrix<N> I_KH = StateMatrix<N>::Identity() - K * H;
  const StateMatrix<N> P_joseph = I_KH * P * I_KH.transpose() + K * R * K.transpose();
  const StateMatrix<N> P_new = 0.5F * (P_joseph + P_joseph.transpose());
  if (!x_new.allFinite() || !P_new.allFinite()) return false;
  x = x_new;
  P = P_new;
  return true;
}

template void predict_state<4>(StateVector<4>&, StateMatrix<4>&, float, const EgoMotion&,
                               const PredictionNoise&) noexcept;
template void predict_state<6>(StateVector<6>&, StateMatrix<6>&, float, const EgoMotion&,
                               const PredictionNoise&) noexcept;
template bool predict_measurement<4>(const StateVector<4>&, const EgoMotion&, MeasurementVector&,
                                     MeasurementJacobian<4>&) noexcept;
template bool predict_measurement<6>(const StateVector<6>&, const EgoMotion&, MeasurementVector&,
                                     MeasurementJacobian<6>&) noexcept;
template bool update_state<4>(StateVector<4>&, StateMatrix<4>&, const MeasurementVector&, const MeasurementJacobian<4>&,
                              const MeasurementMatrix&) noexcept;
template bool update_state<6>(StateVector<6>&, StateMatrix<6>&, const MeasurementVector&, const MeasurementJacobian<6>&,
                              const MeasurementMatrix&) noexcept;

}  // namespace radavoid::tracking
