// The filter: the prediction keeps static objects static in the world while
// the vehicle moves and turns, the measurement Jacobian matches numerical
// differentiation, the Joseph update keeps P symmetric positive definite, and
// the normalised estimation error squared (NEES) is chi-square consistent for
// both motion models on simulated trajectories.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <random>

#include "tracking/motion.hpp"

namespace radavoid::tracking {
namespace {

// Chi-square quantile by the Wilson-Hilferty approximation (accurate to a
// fraction of a percent for k >= 50).
double chi2_quantile(double k, double z) {
  const double a = 2.0 / (9.0 * k);
  const double t = 1.0 - a + z * std::sqrt(a);
  return k * t * t * t;
}

TEST(Motion, StaticObjectStaysStaticInTheWorldWhileTheVehicleTurns) {
  // Vehicle: constant body velocity (1.2, 0.3) m/s and yaw rate 0.6 rad/s for
  // 2 s; the world path is a circular arc. Object at world (6, 1.5).
  const EgoMotion ego{1.2F, 0.3F, 0.6F, true};
  StateVector<4> x;
  x << 6.0F, 1.5F, 0.0F, 0.0F;
  StateMatrix<4> P = StateMatrix<4>::Identity() * 0.01F;
  const float dt = 0.01F;
  for (int k = 0; k < 200; ++k) predict_state<4>(x, P, dt, ego, {0.0F, 0.0F});
  // Exact: heading psi = omega T, position = integral of R(psi(t)) v dt.
  const double w = 0.6, T = 2.0, vx = 1.2, vy = 0.3, psi = w * T;
  const double px = (vx * std::sin(psi) + vy * (std::cos(psi) - 1.0)) / w;
  const double py = (vx * (1.0 - std::cos(psi)) + vy * std::sin(psi)) / w;
  const double dx = 6.0 - px, dy = 1.5 - py;
  const double bx = std::cos(psi) * dx + std::sin(psi) * dy;  // world -> body: R(-psi)
  const double by = -std::sin(psi) * dx + std::cos(psi) * dy;
  // First-order discretisation (move, then turn): error O(v omega dt T).
  EXPECT_NEAR(x(0), bx, 0.02);
  EXPECT_NEAR(x(1), by, 0.02);
  EXPECT_NEAR(x(2), 0.0F, 1e-6F);
  EXPECT_NEAR(x(3), 0.0F, 1e-6F);
}

TEST(Motion, PredictionIsTheKinematicModelWithoutEgoMotion) {
  StateVector<6> x;
  x << 2.0F, -1.0F, 0.5F, 0.25F, 0.2F, -0.4F;
  StateMatrix<6> P = StateMatrix<6>::Identity();
  predict_state<6>(x, P, 0.5F, EgoMotion{}, {0.0F, 0.0F});
  EXPECT_NEAR(x(0), 2.0F + 0.5F * 0.5F + 0.5F * 0.2F * 0.25F, 1e-6F);
  EXPECT_NEAR(x(1), -1.0F + 0.25F * 0.5F - 0.5F * 0.4F * 0.25F, 1e-6F);
  EXPECT_NEAR(x(2), 0.5F + 0.2F * 0.5F, 1e-6F);
  EXPECT_NEAR(x(5), -0.4F, 1e-6F);
  // P = F F^T: P(0,0) = 1 + dt^2 + dt^4/4.
  EXPECT_NEAR(P(0, 0), 1.0F + 0.25F + 0.015625F, 1e-5F);
}

template <int N>
void prediction_matches_dense_reference() {
  // x' = F x + u and P' = F P F^T with F = Rot(-omega dt) F_kin, built
  // densely here in double, on random states and covariances.
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    const double dt = 0.02 + 0.1 * (u(rng) + 1.0), w = 2.0 * u(rng), evx = u(rng), evy = u(rng);
    Eigen::Matrix<double, N, N> A;
    for (int r = 0; r < N; ++r)
      for (int c = 0; c < N; ++c) A(r, c) = u(rng);
    const Eigen::Matrix<double, N, N> P0 = A * A.transpose() + Eigen::Matrix<double, N, N>::Identity();
    Eigen::Matrix<double, N, 1> x0;
    for (int k = 0; k < N; ++k) x0(k) = 3.0 * u(rng);
    Eigen::Matrix<double, N, N> Fk = Eigen::Matrix<double, N, N>::Identity();
    Fk(0, 2) = Fk(1, 3) = dt;
    if (N == 6) {
      Fk(0, 4) = Fk(1, 5) = dt * dt / 2;
      Fk(2, 4) = Fk(3, 5) = dt;
    }
    Eigen::Matrix<double, N, N> Rot = Eigen::Matrix<double, N, N>::Zero();
    for (int k = 0; k < N; k += 2) {
      Rot(k, k) = Rot(k + 1, k + 1) = std::cos(-w * dt);
      Rot(k, k + 1) = -std::sin(-w * dt);
      Rot(k + 1, k) = std::sin(-w * dt);
    }
    Eigen::Matrix<double, N, 1> xk = Fk * x0;
    xk(0) -= evx * dt;
    xk(1) -= evy * dt;
    const Eigen::Matrix<double, N, 1> x_want = Rot * xk;
    const Eigen::Matrix<double, N, N> F = Rot * Fk;
    const Eigen::Matrix<double, N, N> P_want = F * P0 * F.transpose();
    StateVector<N> x = x0.template cast<float>();
    StateMatrix<N> P = P0.template cast<float>();
    predict_state<N>(x, P, static_cast<float>(dt),
                     EgoMotion{static_cast<float>(evx), static_cast<float>(evy), static_cast<float>(w), true},
                     {0.0F, 0.0F});
    for (int r = 0; r < N; ++r) {
      EXPECT_NEAR(x(r), x_want(r), 1e-5);
      for (int c = 0; c < N; ++c) EXPECT_NEAR(P(r, c), P_want(r, c), 1e-4 * (1.0 + std::fabs(P_want(r, c))));
    }
  }
}

TEST(Motion, PredictionMatchesADenseReferenceForConstantVelocity) {
  prediction_matches_dense_reference<4>();
}
TEST(Motion, PredictionMatchesADenseReferenceForConstantAcceleration) {
  prediction_matches_dense_reference<6>();
}

double h_ref(int row, const double s[4], double evx, double evy) {
  const double r = std::hypot(s[0], s[1]);
  if (row == 0) return r;
  if (row == 1) return std::atan2(s[1], s[0]);
  return (s[0] * (s[2] - evx) + s[1] * (s[3] - evy)) / r;
}

TEST(Motion, MeasurementJacobianMatchesNumericalDerivatives) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    double s[4] = {4.0 + 3.0 * u(rng), 3.0 * u(rng), 2.0 * u(rng), 2.0 * u(rng)};
    const double evx = u(rng), evy = u(rng);
    StateVector<4> x;
    for (int k = 0; k < 4; ++k) x(k) = static_cast<float>(s[k]);
    const EgoMotion ego{static_cast<float>(evx), static_cast<float>(evy), 0.3F, true};
    MeasurementVector z;
    MeasurementJacobian<4> H;
    ASSERT_TRUE(predict_measurement<4>(x, ego, z, H));
    for (int row = 0; row < 3; ++row) {
      EXPECT_NEAR(z(row), h_ref(row, s, evx, evy), 1e-5);
      for (int col = 0; col < 4; ++col) {
        double sp[4], sm[4];
        for (int k = 0; k < 4; ++k) sp[k] = sm[k] = s[k];
        sp[col] += 1e-6;
        sm[col] -= 1e-6;
        const double d = (h_ref(row, sp, evx, evy) - h_ref(row, sm, evx, evy)) / 2e-6;
        EXPECT_NEAR(H(row, col), d, 1e-4 * (1.0 + std::fabs(d))) << row << "," << col;
      }
    }
  }
}

TEST(Motion, MeasurementRefusedAtTheRadar) {
  StateVector<4> x = StateVector<4>::Zero();
  MeasurementVector z;
  MeasurementJacobian<4> H;
  EXPECT_FALSE(predict_measurement<4>(x, EgoMotion{}, z, H));
}

TEST(Motion, BearingInnovationIsWrapped) {
  const MeasurementVector z(1.0F, 3.1F, 0.0F);
  const MeasurementVector zh(1.0F, -3.1F, 0.0F);
  EXPECT_NEAR(innovation(z, zh)(1), 6.2F - 2.0F * 3.14159265F, 1e-5F);
  EXPECT_NEAR(innovation(zh, z)(1), -(6.2F - 2.0F * 3.14159265F), 1e-5F);
}

TEST(Motion, UpdateKeepsCovarianceExactlySymmetricAndPositiveDefiniteOverManyUpdates) {
  // Many updates of a vague prior with a precise sensor (1 cm, 1 mrad,
  // 1 cm/s); the covariance spans 5 orders of magnitude.
  StateVector<6> x;
  x << 5.0F, 1.0F, 0.0F, 0.0F, 0.0F, 0.0F;
  StateMatrix<6> P = StateMatrix<6>::Identity() * 10.0F;
  MeasurementMatrix R = MeasurementMatrix::Zero();
  R.diagonal() << 1e-4F, 1e-6F, 1e-4F;
  for (int k = 0; k < 500; ++k) {
    predict_state<6>(x, P, 0.05F, EgoMotion{}, {1e-3F, 0.0F});
    MeasurementVector zh;
    MeasurementJacobian<6> H;
    ASSERT_TRUE(predict_measurement<6>(x, EgoMotion{}, zh, H));
    const MeasurementVector z(std::hypot(5.0F, 1.0F), std::atan2(1.0F, 5.0F), 0.0F);
    ASSERT_TRUE(update_state<6>(x, P, innovation(z, zh), H, R));
    ASSERT_EQ((P - P.transpose()).cwiseAbs().maxCoeff(), 0.0F);
    const Eigen::LLT<StateMatrix<6>> llt(P);
    ASSERT_EQ(llt.info(), Eigen::Success) << k;
  }
  EXPECT_NEAR(x(0), 5.0F, 1e-3F);
  EXPECT_NEAR(x(1), 1.0F, 1e-3F);
}

TEST(Motion, UpdateRefusesAnIndefiniteInnovationCovariance) {
  StateVector<4> x;
  x << 5.0F, 0.0F, 0.0F, 0.0F;
  StateMatrix<4> P = StateMatrix<4>::Identity();
  const StateVector<4> x0 = x;
  MeasurementMatrix R = MeasurementMatrix::Identity() * -5.0F;
  MeasurementVector zh;
  MeasurementJacobian<4> H;
  ASSERT_TRUE(predict_measurement<4>(x, EgoMotion{}, zh, H));
  EXPECT_FALSE(update_state<4>(x, P, MeasurementVector(0.1F, 0.0F, 0.0F), H, R));
  EXPECT_EQ(x, x0);
}

// Monte Carlo NEES: the truth follows the model's own discretised process
// noise (drawn through the Cholesky factor of Q, computed here in double from
// the continuous white-noise model), the vehicle moves and turns, the
// measurements carry Gaussian noise of covariance R.
template <int N>
void nees_consistency(float psd, unsigned seed) {
  constexpr int kRuns = 50;
  constexpr int kSteps = 40;
  const float dt = 0.05F;
  const EgoMotion ego{0.8F, -0.2F, 0.15F, true};
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  // Discrete Q per axis (position, velocity[, acceleration]) in double.
  const double T = dt, q = psd;
  Eigen::Matrix<double, N, N> Q = Eigen::Matrix<double, N, N>::Zero();
  for (int a = 0; a < 2; ++a) {
    if (N == 4) {
      const double m[2][2] = {{T * T * T / 3, T * T / 2}, {T * T / 2, T}};
      for (int r = 0; r < 2; ++r)
        for (int c = 0; c < 2; ++c) Q(a + 2 * r, a + 2 * c) = q * m[r][c];
    } else {
      const double m[3][3] = {{std::pow(T, 5) / 20, std::pow(T, 4) / 8, std::pow(T, 3) / 6},
                              {std::pow(T, 4) / 8, std::pow(T, 3) / 3, T * T / 2},
                              {std::pow(T, 3) / 6, T * T / 2, T}};
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) Q(a + 2 * r, a + 2 * c) = q * m[r][c];
    }
  }
  const Eigen::Matrix<double, N, N> Lq = Eigen::LLT<Eigen::Matrix<double, N, N>>(Q).matrixL();
  const double sr = 0.15, sb = 0.03, sv = 0.2;
  MeasurementMatrix R = MeasurementMatrix::Zero();
  R.diagonal() << static_cast<float>(sr * sr), static_cast<float>(sb * sb), static_cast<float>(sv * sv);

  std::vector<double> nees_sum(kSteps, 0.0);
  for (int run = 0; run < kRuns; ++run) {
    Eigen::Matrix<double, N, 1> truth = Eigen::Matrix<double, N, 1>::Zero();
    truth(0) = 6.0;
    truth(1) = 1.0;
    truth(2) = 0.5;
    truth(3) = -0.3;
    StateMatrix<N> P = StateMatrix<N>::Identity() * 0.05F;
    StateVector<N> x;
    for (int k = 0; k < N; ++k) x(k) = static_cast<float>(truth(k) + std::sqrt(0.05) * g(rng));
    for (int step = 0; step < kSteps; ++step) {
      // Truth: rotate/translate like the model (written here in double).
      Eigen::Matrix<double, N, N> F = Eigen::Matrix<double, N, N>::Identity();
      F(0, 2) = F(1, 3) = T;
      if (N == 6) {
        F(0, 4) = F(1, 5) = T * T / 2;
        F(2, 4) = F(3, 5) = T;
      }
      Eigen::Matrix<double, N, 1> w;
      for (int k = 0; k < N; ++k) w(k) = g(rng);
      Eigen::Matrix<double, N, 1> t = F * truth + Lq * w;
      t(0) -= static_cast<double>(ego.vx_mps) * T;
      t(1) -= static_cast<double>(ego.vy_mps) * T;
      const double ang = -static_cast<double>(ego.yaw_rate_rps) * T;
      for (int k = 0; k < N; k += 2) {
        const double a = t(k), b = t(k + 1);
        truth(k) = std::cos(ang) * a - std::sin(ang) * b;
        truth(k + 1) = std::sin(ang) * a + std::cos(ang) * b;
      }
      predict_state<N>(x, P, dt, ego, {psd, 0.0F});
      const double r = std::hypot(truth(0), truth(1));
      const double vr = (truth(0) * (truth(2) - static_cast<double>(ego.vx_mps)) +
                         truth(1) * (truth(3) - static_cast<double>(ego.vy_mps))) /
                        r;
      const MeasurementVector z(static_cast<float>(r + sr * g(rng)),
                                static_cast<float>(std::atan2(truth(1), truth(0)) + sb * g(rng)),
                                static_cast<float>(vr + sv * g(rng)));
      MeasurementVector zh;
      MeasurementJacobian<N> H;
      ASSERT_TRUE(predict_measurement<N>(x, ego, zh, H));
      ASSERT_TRUE(update_state<N>(x, P, innovation(z, zh), H, R));
      Eigen::Matrix<double, N, 1> e;
      for (int k = 0; k < N; ++k) e(k) = static_cast<double>(x(k)) - truth(k);
      const Eigen::Matrix<double, N, N> Pd = P.template cast<double>();
      nees_sum[static_cast<std::size_t>(step)] += e.dot(Pd.ldlt().solve(e));
    }
  }
  // Per time step, kRuns * mean NEES ~ chi-square(kRuns * N): two-sided 99 %.
  const double lo = chi2_quantile(kRuns * N, -2.576) / kRuns;
  const double hi = chi2_quantile(kRuns * N, 2.576) / kRuns;
  int outside = 0;
  double total = 0.0;
  for (double s : nees_sum) {
    const double m = s / kRuns;
    total += m;
    outside += (m < lo || m > hi) ? 1 : 0;
  }
  // 1 % expected outside; allow 5 % of the steps.
  EXPECT_LE(outside, kSteps / 20) << "bounds [" << lo << ", " << hi << "]";
  // The average over all steps and runs: within the 99 % band of the mean.
  const double mean = total / kSteps;
  EXPECT_GT(mean, lo);
  EXPECT_LT(mean, hi);
}

TEST(Motion, NeesIsChiSquareConsistentForConstantVelocity) {
  nees_consistency<4>(0.5F, 11U);
}
TEST(Motion, NeesIsChiSquareConsistentForConstantAcceleration) {
  nees_consistency<6>(2.0F, 12U);
}

}  // namespace
}  // namespace radavoid::tracking
