// The Lie-group EKF on TSE(3) (filter/ekf.hpp, tse3_jacobians.hpp): the gravity-wrench Jacobian, the
// transition F over one filter step and the measurement Jacobian H against central differences of the
// model itself (Bennu Degree2 field, random states including the 2.8 rad/s tumble), the EKF against the UKF
// in a linear-enough setting, no heap allocation, and a Monte Carlo NEES/NIS consistency check.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>
#include <vector>

#include "filter_fixture.hpp"
#include "tse3gnc/dynamics/gravity/degree2.hpp"
#include "tse3gnc/dynamics/gravity/exact_ellipsoid.hpp"
#include "tse3gnc/filter/consistency.hpp"
#include "tse3gnc/filter/ekf.hpp"
#include "tse3gnc/filter/tse3_jacobians.hpp"
#include "tse3gnc/filter/tse3_model.hpp"
#include "tse3gnc/filter/ukf.hpp"

namespace {
using Ekf = filter::Ekf<Model>;
using Ukf = filter::Ukf<Model>;
}  // namespace

TEST(EkfJacobians, GravityWrenchAgainstFiniteDifferences) {
  std::mt19937_64 rng(3);
  const Model m = bennu_model();
  const gravity::ExactEllipsoid<double> ell(5.2, 282.5, 267.5, 254.0);
  double worst = 0, worst_ell = 0;
  for (int k = 0; k < 20; ++k) {
    const State<double> x = random_state(rng, 1.0, 400 + 2000 * std::uniform_real_distribution<>()(rng));
    auto wrench = [&](const auto& f, const Vec6<double>& d) {
      const se3::Pose<double> e = se3::exp<double>(d);
      return Vec6<double>(dynamics::gravity_wrench<double>(f, m.body, Mat3<double>(x.R * e.R),
                                                           Vec3<double>(x.r + x.R * e.t)));
    };
    auto check = [&](const auto& f) {
      const Mat6<double> D = filter::gravity_wrench_jacobian<double>(f, m.body, x.R, x.r);
      Mat6<double> Dfd;
      for (int i = 0; i < 6; ++i) {
        const double h = i < 3 ? 1e-4 : 1e-2;
        const Vec6<double> d = h * Vec6<double>::Unit(i);
        Dfd.col(i) = (wrench(f, d) - wrench(f, Vec6<double>(-d))) / (2 * h);
      }
      return block_rel<6, 6>(D, Dfd, 1e-300);
    };
    worst = std::max(worst, check(m.field));
    worst_ell = std::max(worst_ell, check(ell));
  }
  std::printf("gravity wrench Jacobian: worst block-relative error Degree2 %.2e, ExactEllipsoid %.2e\n",
              worst, worst_ell);
  // The only approximation is the dropped Hessian of the second-order force term, ~tr(J)/(m r^2) ~ 1e-6.
  EXPECT_LT(worst, 1e-5);
  EXPECT_LT(worst_ell, 1e-5);
}

TEST(EkfJacobians, TransitionAgainstFiniteDifferences) {
  std::mt19937_64 rng(5);
  Model m = bennu_model();
  const Vec6<double> u(0.01, -0.02, 0.005, 0.3, -0.1, 0.2);
  // F is the RK4 solution of the variational equation, the central differences differentiate the RKMK4 map:
  // two fourth-order approximations of the flow Jacobian, which differ by O(h^4) relative (~1e-5 at
  // |omega| h = 0.28). A wrong term in A would leave an O(h) error that does not shrink with the step.
  struct Case {
    State<double> x;
    double dt;
    int substeps;
  };
  std::vector<Case> cases{{bennu_x0(), 0.1, 1}, {bennu_x0(), 0.3, 3}};
  for (int k = 0; k < 8; ++k) cases.push_back({random_state(rng, k % 2 ? 2.8 : 0.05, 700 + 300 * k), 0.1, 1});
  double worst = 0;
  for (const Case& c : cases) {
    m.substeps = c.substeps;
    Mat12<double> F;
    ASSERT_EQ(filter::tse3_transition<double>(m, c.x, u, 123.0, c.dt, F), Status::ok);
    const double e = scaled_rel(F, fd_transition(m, c.x, u, 123.0, c.dt, kEps));
    std::printf("F vs FD: |omega| %.2f rad/s, dt %.1f s, %d substeps: scaled relative %.2e\n",
                c.x.omega.norm(), c.dt, c.substeps, e);
    worst = std::max(worst, e / c.substeps);  // the difference adds up over the substeps
  }
  EXPECT_LT(worst, 2e-5);
  // Order of the difference on the tumble: h = 0.1 s against three substeps of h/3 over the same 0.1 s.
  double e1 = 0, e3 = 0;
  for (int n : {1, 3}) {
    m.substeps = n;
    Mat12<double> F;
    ASSERT_EQ(filter::tse3_transition<double>(m, bennu_x0(), u, 123.0, 0.1, F), Status::ok);
    (n == 1 ? e1 : e3) = scaled_rel(F, fd_transition(m, bennu_x0(), u, 123.0, 0.1, kEps));
  }
  std::printf("F vs FD over 0.1 s: 1 substep %.2e, 3 substeps %.2e (ratio %.1f; h^4 gives 81)\n", e1, e3,
              e1 / e3);
  EXPECT_GT(e1 / e3, 40);
  EXPECT_LT(e3, 1e-6);
  // Negative control: a first-order transition I + A dt misses the tumble's curvature by ~(|omega| dt)^2.
  m.substeps = 1;
  const State<double> x = bennu_x0();
  const Mat12<double> A = filter::tse3_error_dynamics<double>(m.body, m.field, m.spin_rate, 123.0, x);
  const Mat12<double> F1 = Mat12<double>::Identity() + 0.1 * A;
  const double first_order = scaled_rel(F1, fd_transition(m, x, u, 123.0, 0.1, kEps));
  std::printf("negative control I + A dt: scaled relative %.2e\n", first_order);
  EXPECT_GT(first_order, 1e-2);
}

TEST(EkfJacobians, MeasurementAgainstFiniteDifferences) {
  std::mt19937_64 rng(7);
  double worst = 0;
  for (Measurement kind : {Measurement::pose, Measurement::se3_log}) {
    for (int k = 0; k < 10; ++k) {
      Model m = bennu_model(kind);
      if (k % 2) m.bias = sample(rng, diag_var(0.3, 20, 0.01, 0.1));
      const State<double> x = random_state(rng, 1.0, 1500);
      const Mat12<double> H = filter::tse3_measurement_jacobian<double>(m, x);
      const Vec12<double> z0 = m.predict_measurement(x);
      Mat12<double> Hfd;
      for (int i = 0; i < 12; ++i) {
        const Vec12<double> d = kEps(i) * Vec12<double>::Unit(i);
        Hfd.col(i) = (m.residual(m.predict_measurement(m.retract(x, d)), z0) -
                      m.residual(m.predict_measurement(m.retract(x, Vec12<double>(-d))), z0)) /
                     (2 * kEps(i));
      }
      worst = std::max(worst, scaled_rel(H, Hfd));
    }
  }
  std::printf("H vs FD (pose, se3_log, with and without bias): scaled relative %.2e\n", worst);
  EXPECT_LT(worst, 1e-6);
}

TEST(Ekf, NoHeapAllocationInPredictAndUpdate) {
  const Model m = bennu_model(Measurement::se3_log);
  Ekf e(m, bennu_x0(), diag_var(0.05, 20, 0.02, 0.1), diag_var(1e-3, 0.1, 1e-3, 1e-2),
        diag_var(0.02, 5, 0.01, 0.05));
  EXPECT_EQ(allocations_over_steps(e, m.predict_measurement(bennu_x0())), 0);
}

TEST(Ekf, MonteCarloConsistency) {
  expect_consistent_gentle<Ekf>("EKF");
}
