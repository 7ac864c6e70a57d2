// The invariant EKF (filter/iekf.hpp): the SE_2(3) retraction against the matrix exponential of the 5x5
// algebra (an independent method), lift/retract round trips near 0 and near pi, the coordinate change T and
// the transition F, noise map G and measurement Jacobian H against central differences of the model itself,
// the invariance properties (F independent of the velocity estimate without gravity; H constant on the pose
// rows), first-order agreement with the EKF, no heap allocation, and Monte Carlo NEES/NIS consistency.
#include <gtest/gtest.h>

#include <unsupported/Eigen/MatrixFunctions>

#include <cstdio>
#include <random>
#include <vector>

#include "filter_fixture.hpp"
#include "tse3gnc/dynamics/gravity/point_mass.hpp"
#include "tse3gnc/filter/ekf.hpp"
#include "tse3gnc/filter/iekf.hpp"

namespace {

using InvModel = filter::Tse3InvariantModel<double, Field>;
using Iekf = filter::Iekf<Model>;
using Ekf = filter::Ekf<Model>;
using Mat5 = Eigen::Matrix<double, 5, 5>;

/// The transition hook as the filter core calls it: with the mean propagated first.
template <class M>
Status transition_at(const M& m, const State<double>& x, const Vec6<double>& u, double t, double dt,
                     Mat12<double>& F, Mat12<double>& G) {
  Status ps = Status::ok;
  const State<double> xp = m.propagate(x, u, Vec12<double>::Zero(), t, dt, ps);
  if (ps != Status::ok) return ps;
  return filter::ekf_transition(m, x, xp, u, t, dt, F, G);
}

/// The extended pose X = [[R, r, u], [0, 1, 0], [0, 0, 1]] with u = R v.
Mat5 extended_pose(const State<double>& x) {
  Mat5 X = Mat5::Identity();
  X.topLeftCorner<3, 3>() = x.R;
  X.block<3, 1>(0, 3) = x.r;
  X.block<3, 1>(0, 4) = x.R * x.v;
  return X;
}

Vec12<double> random_xi(std::mt19937_64& rng, double angle) {
  std::normal_distribution<double> n01;
  Vec12<double> xi;
  for (int i = 0; i < 12; ++i) xi(i) = n01(rng);
  xi.head<3>() = angle * xi.head<3>().normalized();
  xi.segment<3>(3) *= 30;
  return xi;
}

}  // namespace

TEST(Iekf, RetractIsTheSE23ExponentialOnTheRight) {
  std::mt19937_64 rng(1);
  double worst = 0;
  for (double angle : {1e-9, 1e-4, 0.3, 2.0, 3.1, 3.14159}) {
    for (int k = 0; k < 10; ++k) {
      const State<double> x = random_state(rng, 1.0, 1500);
      const Vec12<double> xi = random_xi(rng, angle);
      Mat5 A = Mat5::Zero();  // [[Theta^, rho, nu], 0, 0]
      A.topLeftCorner<3, 3>() = so3::hat<double>(Vec3<double>(xi.head<3>()));
      A.block<3, 1>(0, 3) = xi.segment<3>(3);
      A.block<3, 1>(0, 4) = xi.segment<3>(9);
      const Mat5 ref = extended_pose(x) * A.exp();
      const State<double> y = filter::se23_retract<double>(x, xi);
      worst = std::max(worst, (extended_pose(y) - ref).cwiseAbs().maxCoeff() / ref.cwiseAbs().maxCoeff());
      EXPECT_NEAR((y.omega - x.omega - xi.segment<3>(6)).norm(), 0.0, 1e-15);
    }
  }
  std::printf("se23_retract vs X expm(xi^): worst relative %.2e\n", worst);
  EXPECT_LT(worst, 1e-13);
}

TEST(Iekf, LiftInvertsRetractNearZeroAndNearPi) {
  std::mt19937_64 rng(2);
  double worst_xi = 0, worst_x = 0;
  for (double angle : {0.0, 1e-12, 1e-6, 0.5, 2.5, 3.14159265 - 1e-6}) {
    for (int k = 0; k < 20; ++k) {
      const State<double> x = random_state(rng, 2.8, 2000);
      const Vec12<double> xi = random_xi(rng, angle);
      const State<double> y = filter::se23_retract<double>(x, xi);
      const Vec12<double> back = filter::se23_lift<double>(x, y);
      worst_xi =
          std::max(worst_xi, (back - xi).cwiseAbs().maxCoeff() / std::max(1.0, xi.cwiseAbs().maxCoeff()));
      const State<double> z = filter::se23_retract<double>(x, filter::se23_lift<double>(x, y));
      worst_x = std::max({worst_x, (z.R - y.R).cwiseAbs().maxCoeff(), (z.r - y.r).norm() / y.r.norm(),
                          (z.v - y.v).norm() / std::max(1.0, y.v.norm())});
    }
  }
  std::printf("se23 lift(retract(xi)) - xi: %.2e; retract(lift(y)) - y: %.2e\n", worst_xi, worst_x);
  EXPECT_LT(worst_xi, 1e-9);  // J_l^-1 grows as 1/(2 pi - theta) sin: near pi, ~1e-9 of a 30 m rho
  EXPECT_LT(worst_x, 1e-12);
}

TEST(Iekf, CoordinateChangeAgainstFiniteDifferences) {
  // T = d/dxi_ekf se23_lift(x, tse3_retract(x, xi_ekf)) at 0.
  std::mt19937_64 rng(3);
  double worst = 0;
  for (int k = 0; k < 10; ++k) {
    State<double> x = random_state(rng, 1.0, 1500);
    x.v *= 20;  // make the v_hat^ block large
    Mat12<double> Tfd;
    for (int i = 0; i < 12; ++i) {
      const Vec12<double> d = kEps(i) * Vec12<double>::Unit(i);
      Tfd.col(i) = (filter::se23_lift<double>(x, filter::tse3_retract<double>(x, d)) -
                    filter::se23_lift<double>(x, filter::tse3_retract<double>(x, Vec12<double>(-d)))) /
                   (2 * kEps(i));
    }
    const Mat12<double> T = filter::ekf_to_invariant<double>(x);
    worst = std::max(worst, scaled_rel(T, Tfd));
    EXPECT_LT((T * filter::invariant_to_ekf<double>(x) - Mat12<double>::Identity()).norm(), 1e-15);
  }
  std::printf("T vs FD: scaled relative %.2e\n", worst);
  EXPECT_LT(worst, 1e-8);
}

TEST(Iekf, TransitionAndNoiseMapAgainstFiniteDifferences) {
  std::mt19937_64 rng(5);
  InvModel m(bennu_model());
  const Vec6<double> u(0.01, -0.02, 0.005, 0.3, -0.1, 0.2);
  std::vector<State<double>> xs{bennu_x0()};
  for (int k = 0; k < 8; ++k) {
    State<double> x = random_state(rng, k % 2 ? 2.8 : 0.05, 700 + 300 * k);
    x.v *= 10;
    xs.push_back(x);
  }
  double worst_F = 0, worst_G = 0;
  for (const State<double>& x : xs) {
    Mat12<double> F, G;
    ASSERT_EQ(transition_at(m, x, u, 123.0, 0.1, F, G), Status::ok);
    worst_F = std::max(worst_F, scaled_rel(F, fd_transition(m, x, u, 123.0, 0.1, kEps)));
    // G = d/dw phi_inv^-1(f(x), f(x, u, w)): the process noise enters through Tse3Model's retraction.
    Status s;
    const State<double> xp = m.propagate(x, u, Vec12<double>::Zero(), 123.0, 0.1, s);
    Mat12<double> Gfd;
    for (int i = 0; i < 12; ++i) {
      const Vec12<double> d = kEps(i) * Vec12<double>::Unit(i);
      Gfd.col(i) = (m.lift(xp, m.propagate(x, u, d, 123.0, 0.1, s)) -
                    m.lift(xp, m.propagate(x, u, Vec12<double>(-d), 123.0, 0.1, s))) /
                   (2 * kEps(i));
    }
    worst_G = std::max(worst_G, scaled_rel(G, Gfd));
  }
  std::printf("IEKF F vs FD: scaled relative %.2e; G vs FD %.2e\n", worst_F, worst_G);
  EXPECT_LT(worst_F, 2e-5);  // the same O(h^4) flow-Jacobian difference as the EKF's (test_ekf.cpp)
  EXPECT_LT(worst_G, 1e-8);
  // Negative control: the EKF's F used unmapped in the invariant coordinates is wrong by the v_hat^ blocks.
  Mat12<double> Fe;
  ASSERT_EQ(filter::tse3_transition<double>(m, xs[1], u, 123.0, 0.1, Fe), Status::ok);
  const double unmapped = scaled_rel(Fe, fd_transition(m, xs[1], u, 123.0, 0.1, kEps));
  std::printf("negative control (EKF F in invariant coordinates): %.2e\n", unmapped);
  EXPECT_GT(unmapped, 1e-3);
}

TEST(Iekf, TransitionIsIndependentOfTheVelocityEstimateWithoutGravity) {
  // Group-affine kinematics: with no gravity the flow Jacobian in the left-invariant coordinates does not
  // depend on v_hat, while the EKF's does (through -ad_V and v^). The discrete F (RK4 of the variational
  // equation, mapped by T) keeps an O(h^4) trace of v_hat: it falls by ~3^4 with three substeps.
  using PmModel = filter::Tse3Model<double, gravity::PointMass<double>>;
  PmModel base;
  base.body = bennu_model().body;
  base.field = gravity::PointMass<double>(1e-30);
  State<double> a = bennu_x0(), b = bennu_x0();
  b.v = a.v + Vec3<double>(0.7, -0.4, 0.9);
  const Vec6<double> u(0.01, -0.02, 0.005, 0.3, -0.1, 0.2);
  double inv[2] = {0, 0}, ekf[2] = {0, 0};
  for (int n : {1, 3}) {
    base.substeps = n;
    const filter::Tse3InvariantModel<double, gravity::PointMass<double>> m(base);
    Mat12<double> Fa, Fb, Ga, Gb, Ea, Eb;
    ASSERT_EQ(transition_at(m, a, u, 0.0, 0.1, Fa, Ga), Status::ok);
    ASSERT_EQ(transition_at(m, b, u, 0.0, 0.1, Fb, Gb), Status::ok);
    ASSERT_EQ(filter::tse3_transition<double>(base, a, u, 0.0, 0.1, Ea), Status::ok);
    ASSERT_EQ(filter::tse3_transition<double>(base, b, u, 0.0, 0.1, Eb), Status::ok);
    inv[n / 3] = (Fa - Fb).cwiseAbs().maxCoeff();
    ekf[n / 3] = (Ea - Eb).cwiseAbs().maxCoeff();
  }
  std::printf(
      "transition change for dv_hat = 1.2 m/s over 0.1 s: invariant %.2e (1 substep), %.2e (3; ratio %.1f); "
      "EKF %.2e, %.2e\n",
      inv[0], inv[1], inv[0] / inv[1], ekf[0], ekf[1]);
  EXPECT_LT(inv[0], 1e-3 * ekf[0]);
  EXPECT_GT(inv[0] / inv[1], 40);
  EXPECT_GT(ekf[1], 0.5 * ekf[0]);  // the EKF's dependence is real, not a truncation error
}

TEST(Iekf, MeasurementJacobianAgainstFiniteDifferencesAndConstantOnThePose) {
  std::mt19937_64 rng(7);
  double worst = 0, pose_rows = 0;
  for (Measurement kind : {Measurement::pose, Measurement::se3_log}) {
    for (int k = 0; k < 10; ++k) {
      InvModel m(bennu_model(kind));
      if (k % 2) m.bias = sample(rng, diag_var(0.3, 20, 0.01, 0.1));
      State<double> x = random_state(rng, 1.0, 1500);
      x.v *= 10;
      const Mat12<double> H = filter::ekf_measurement_jacobian(m, x);
      const Vec12<double> z0 = m.predict_measurement(x);
      Mat12<double> Hfd;
      for (int i = 0; i < 12; ++i) {
        const Vec12<double> d = kEps(i) * Vec12<double>::Unit(i);
        Hfd.col(i) = (m.residual(m.predict_measurement(m.retract(x, d)), z0) -
                      m.residual(m.predict_measurement(m.retract(x, Vec12<double>(-d))), z0)) /
                     (2 * kEps(i));
      }
      worst = std::max(worst, scaled_rel(H, Hfd));
      if (!(k % 2)) {  // no bias: the pose rows are [I 0], whatever the state
        Eigen::Matrix<double, 6, 12> ref = Eigen::Matrix<double, 6, 12>::Zero();
        ref.leftCols<6>().setIdentity();
        pose_rows = std::max(pose_rows, (H.topRows<6>() - ref).cwiseAbs().maxCoeff());
      }
    }
  }
  std::printf("IEKF H vs FD: scaled relative %.2e; pose rows - [I 0]: %.2e\n", worst, pose_rows);
  EXPECT_LT(worst, 1e-6);
  EXPECT_LT(pose_rows, 1e-15);
}

TEST(Iekf, StatusesAndNoHeapAllocation) {
  const Model m = bennu_model();
  Iekf f(m, bennu_x0(), diag_var(0.05, 20, 0.02, 0.1), diag_var(1e-3, 0.1, 1e-3, 1e-2),
         diag_var(0.02, 5, 0.01, 0.05));
  EXPECT_EQ(f.predict(Vec6<double>::Zero(), -1.0), Status::invalid_argument);
  const auto bad = f.update(Vec12<double>::Constant(NAN));
  EXPECT_EQ(bad.status, Status::non_finite_input);
  EXPECT_TRUE(std::isnan(bad.nis));  // not evaluated: NaN, never a plausible 0
  f.set_gate(filter::chi2_quantile(1 - 1e-4, 12));
  Vec12<double> z = m.predict_measurement(bennu_x0());
  z(4) += 50 * std::sqrt(f.covariance()(4, 4) + 25);
  EXPECT_EQ(f.update(z).status, Status::gated);
  Vec12<double> absurd = z;  // finite but absurd (found by the hypothesis suite): gated, NIS never NaN
  absurd(4) = 1e308;  // position and velocity rows (an absurd rotation vector is rejected: NaN residual)
  absurd(10) = -1e308;
  const auto ra = f.update(absurd);
  EXPECT_EQ(ra.status, Status::gated);
  EXPECT_FALSE(std::isnan(ra.nis));
  f.set_gate(0);
  EXPECT_EQ(allocations_over_steps(f, m.predict_measurement(bennu_x0())), 0);
}

TEST(Iekf, MonteCarloConsistency) {
  // The NEES in the invariant coordinates that P describes (the truth drawn through the same retraction).
  expect_consistent_gentle<Iekf>("IEKF");
}
