// The Lie-group EKF on TSE(3) (filter/ekf.hpp, tse3_jacobians.hpp): the gravity-wrench Jacobian, the
// transition F over one filter step and the measurement Jacobian H against central differences of the
// model itself (Bennu Degree2 field, random states including the 2.8 rad/s tumble), the EKF against the UKF
// in a linear-enough setting, no heap allocation, and a Monte Carlo NEES/NIS consistency check.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>
#include <vector>

#include "test_alloc_counter.hpp"
#include "tse3gnc/dynamics/gravity/degree2.hpp"
#include "tse3gnc/dynamics/gravity/exact_ellipsoid.hpp"
#include "tse3gnc/filter/consistency.hpp"
#include "tse3gnc/filter/ekf.hpp"
#include "tse3gnc/filter/tse3_jacobians.hpp"
#include "tse3gnc/filter/tse3_model.hpp"
#include "tse3gnc/filter/ukf.hpp"

using namespace tse3gnc;
using filter::Mat12;
using filter::Measurement;
using filter::Vec12;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180;

using Field = gravity::Degree2<double>;
using Model = filter::Tse3Model<double, Field>;
using Ekf = filter::Ekf<Model>;
using Ukf = filter::Ukf<Model>;

Model bennu_model(Measurement meas = Measurement::pose) {
  Model m;
  m.body.mass = 60;
  m.body.J = Vec3<double>(4.97, 6.16, 8.37).asDiagonal();
  m.field = Field(5.2, -0.0279809, 0.0051688, 282.5);
  m.spin_rate = 2 * kPi / (4.296 * 3600);
  m.measurement = meas;
  return m;
}

/// The paper's Table 2 initial state: the 2.8 rad/s tumble at ~2.3 km.
State<double> bennu_x0() {
  State<double> x;
  x.R = so3::exp<double>(Vec3<double>(-30, -25, 18) * kDeg);
  x.r = Vec3<double>(1600, -1300, -1000);
  const Vec3<double> vN = std::sqrt(5.2 / x.r.norm()) * Vec3<double>(0.3, 1, 0.1);
  x.v = x.R.transpose() * vN;
  x.omega = Vec3<double>(115, 60, 96) * kDeg;
  return x;
}

State<double> random_state(std::mt19937_64& rng, double rate, double radius) {
  std::normal_distribution<double> n01;
  auto v3 = [&] { return Vec3<double>(n01(rng), n01(rng), n01(rng)); };
  State<double> x;
  x.R = so3::exp<double>(Vec3<double>(v3().normalized() * (3.0 * std::uniform_real_distribution<>()(rng))));
  x.r = radius * v3().normalized();
  x.omega = rate * v3().normalized();
  x.v = 0.05 * v3();
  return x;
}

Mat12<double> diag_var(double s_th, double s_r, double s_w, double s_v) {
  Vec12<double> d;
  d << Vec3<double>::Constant(s_th), Vec3<double>::Constant(s_r), Vec3<double>::Constant(s_w),
      Vec3<double>::Constant(s_v);
  return d.cwiseAbs2().asDiagonal();
}

Vec12<double> sample(std::mt19937_64& rng, const Mat12<double>& C) {
  std::normal_distribution<double> n01;
  Vec12<double> e;
  for (int i = 0; i < 12; ++i) e(i) = n01(rng);
  return Eigen::LLT<Mat12<double>>(C).matrixL() * e;
}

/// max over 3x3 blocks of |A - B|_block / max(|B|_block, floor): every block on its own scale, so a small
/// block (the gravity torque's dependence on position) is checked as strictly as the identity.
template <int R, int C>
double block_rel(const Eigen::Matrix<double, R, C>& A, const Eigen::Matrix<double, R, C>& B, double floor) {
  double worst = 0;
  for (int i = 0; i < R; i += 3)
    for (int j = 0; j < C; j += 3) {
      const double ref = std::max(B.template block<3, 3>(i, j).cwiseAbs().maxCoeff(), floor);
      const double err = (A.template block<3, 3>(i, j) - B.template block<3, 3>(i, j)).cwiseAbs().maxCoeff();
      worst = std::max(worst, err / ref);
    }
  return worst;
}

/// max |D^-1 (A - B) D| / max |D^-1 B D|: the relative difference of the Jacobians in coordinates scaled by
/// typical errors D (so that no block is dwarfed by units). Blocks near zero sit below the differences'
/// resolution here; the small physical terms are checked on their own by the wrench-Jacobian test.
const Vec12<double> kScale = (Vec12<double>() << Vec3<double>::Constant(0.05), Vec3<double>::Constant(20),
                              Vec3<double>::Constant(0.02), Vec3<double>::Constant(0.1))
                                 .finished();
double scaled_rel(const Mat12<double>& A, const Mat12<double>& B) {
  const Mat12<double> Di = kScale.cwiseInverse().asDiagonal(), D = kScale.asDiagonal();
  return (Di * (A - B) * D).cwiseAbs().maxCoeff() / (Di * B * D).cwiseAbs().maxCoeff();
}

/// Normalized difference max |D^-1 (A - B) D^-1| with D = sqrt(diag(B)).
double normalized_diff(const Mat12<double>& A, const Mat12<double>& B) {
  const Vec12<double> d = B.diagonal().cwiseSqrt().cwiseInverse();
  return (d.asDiagonal() * (A - B) * d.asDiagonal()).cwiseAbs().maxCoeff();
}

/// Central differences of the model's noise-free propagation in retraction coordinates, with steps eps_i
/// per coordinate: F_fd(:, i) = [phi^-1(x+, f(phi(x, +eps e_i))) - phi^-1(x+, f(phi(x, -eps e_i)))] / 2 eps.
Mat12<double> fd_transition(const Model& m, const State<double>& x, const Vec6<double>& u, double t,
                            double dt, const Vec12<double>& eps) {
  Status s;
  const State<double> xp = m.propagate(x, u, Vec12<double>::Zero(), t, dt, s);
  Mat12<double> F;
  for (int i = 0; i < 12; ++i) {
    const Vec12<double> d = eps(i) * Vec12<double>::Unit(i);
    const State<double> a = m.propagate(m.retract(x, d), u, Vec12<double>::Zero(), t, dt, s);
    const State<double> b = m.propagate(m.retract(x, Vec12<double>(-d)), u, Vec12<double>::Zero(), t, dt, s);
    F.col(i) = (m.lift(xp, a) - m.lift(xp, b)) / (2 * eps(i));
  }
  return F;
}

// Coordinate steps: 1e-5 rad, 1e-2 m at ~km, 1e-6 rad/s, 1e-5 m/s (truncation ~eps^2 |f''|, round-off
// ~1e-16 |x| / eps; both ~1e-9 relative here).
const Vec12<double> kEps = (Vec12<double>() << Vec3<double>::Constant(1e-5), Vec3<double>::Constant(1e-2),
                            Vec3<double>::Constant(1e-6), Vec3<double>::Constant(1e-5))
                               .finished();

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

TEST(Ekf, MatchesUkfWhenLinear) {
  // Small P: both filters see the same linearization (UKF sigma points at alpha sqrt(n) sigma).
  for (Measurement kind : {Measurement::pose, Measurement::se3_log}) {
    const Model m = bennu_model(kind);
    const Mat12<double> P0 = diag_var(1e-4, 0.05, 1e-5, 1e-4);
    const Mat12<double> Qn = diag_var(1e-5, 0.01, 1e-5, 1e-4);
    const Mat12<double> Rn = diag_var(2e-4, 0.05, 2e-5, 2e-4);
    std::mt19937_64 rng(11);
    Mat12<double> C = P0;
    C(0, 9) = C(9, 0) = 0.5 * std::sqrt(P0(0, 0) * P0(9, 9));  // a cross term
    Ekf e(m, bennu_x0(), C, Qn, Rn);
    Ukf uk(m, bennu_x0(), C, Qn, Rn);
    State<double> xt = m.retract(bennu_x0(), sample(rng, P0));
    double worst_P = 0, worst_x = 0, worst_nis = 0;
    for (int i = 0; i < 20; ++i) {
      ASSERT_EQ(e.predict(Vec6<double>::Zero(), 0.1), Status::ok);
      ASSERT_EQ(uk.predict(Vec6<double>::Zero(), 0.1), Status::ok);
      worst_P = std::max(worst_P, normalized_diff(e.covariance(), uk.covariance()));
      Status s;
      xt = m.propagate(xt, Vec6<double>::Zero(), sample(rng, Qn), e.time() - 0.1, 0.1, s);
      const Vec12<double> z = filter::measure_noisy(kind, xt, sample(rng, Rn));
      const auto re = e.update(z);
      const auto ru = uk.update(z);
      worst_nis = std::max(worst_nis, std::abs(re.nis - ru.nis) / ru.nis);
      worst_P = std::max(worst_P, normalized_diff(e.covariance(), uk.covariance()));
      // State difference in units of the posterior sigma.
      const Vec12<double> d = m.lift(uk.state(), e.state());
      worst_x =
          std::max(worst_x, d.cwiseQuotient(uk.covariance().diagonal().cwiseSqrt()).cwiseAbs().maxCoeff());
    }
    std::printf("%s: EKF vs UKF over 20 steps: P %.2e (normalized), x %.2e sigma, NIS %.2e relative\n",
                filter::to_string(kind), worst_P, worst_x, worst_nis);
    EXPECT_LT(worst_P, 1e-4);
    EXPECT_LT(worst_x, 1e-4);
    EXPECT_LT(worst_nis, 1e-4);
  }
}

TEST(Ekf, StatusesGateAndReset) {
  const Model m = bennu_model();
  Ekf e(m, bennu_x0(), diag_var(0.05, 20, 0.02, 0.1), diag_var(1e-3, 0.1, 1e-3, 1e-2),
        diag_var(0.02, 5, 0.01, 0.05));
  const State<double> x0 = e.state();
  EXPECT_EQ(e.predict(Vec6<double>::Zero(), 0.0), Status::invalid_argument);
  EXPECT_EQ(e.predict(Vec6<double>::Constant(NAN), 0.1), Status::non_finite_input);
  EXPECT_EQ(e.time(), 0.0);
  EXPECT_EQ(e.update(Vec12<double>::Constant(NAN)).status, Status::non_finite_input);
  // A 50-sigma position outlier is gated; the state is unchanged and the NIS is reported.
  e.set_gate(filter::chi2_quantile(1 - 1e-4, 12));
  Vec12<double> z = m.predict_measurement(x0);
  z(3) += 50 * std::sqrt(e.covariance()(3, 3) + 25);
  const auto r = e.update(z);
  EXPECT_EQ(r.status, Status::gated);
  EXPECT_GT(r.nis, 2000);
  EXPECT_EQ((e.state().r - x0.r).norm(), 0.0);
  // Into the body: rejected, nothing changes.
  State<double> inside = x0;
  inside.r = Vec3<double>(10, 0, 0);
  e.reset(inside, e.covariance(), 5.0);
  EXPECT_EQ(e.predict(Vec6<double>::Zero(), 0.1), Status::rejected);
  EXPECT_EQ(e.time(), 5.0);
  // A non-SPD P is repaired at reset.
  Mat12<double> bad = Mat12<double>::Identity();
  bad(0, 0) = -1;
  e.reset(x0, bad, 0.0);
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Mat12<double>>(e.covariance()).eigenvalues().minCoeff(), 0.0);
}

TEST(Ekf, NoHeapAllocationInPredictAndUpdate) {
  const Model m = bennu_model(Measurement::se3_log);
  Ekf e(m, bennu_x0(), diag_var(0.05, 20, 0.02, 0.1), diag_var(1e-3, 0.1, 1e-3, 1e-2),
        diag_var(0.02, 5, 0.01, 0.05));
  const Vec12<double> z = m.predict_measurement(bennu_x0());
  const long before = tse3gnc_test::allocations();
  for (int i = 0; i < 10; ++i) {
    e.predict(Vec6<double>::Zero(), 0.1);
    e.update(z);
  }
  EXPECT_EQ(tse3gnc_test::allocations() - before, 0);
}

namespace {
struct Mc {
  double mean_nees = 0, mean_nis = 0, lo = 0, hi = 0, frac_inside = 0;
  long not_ok = 0;
};

/// Truth: the model's dynamics with 4 RK4 substeps per filter step plus process noise ~ N(0, Q) on the right
/// (the filter's noise model); the 2.8 rad/s tumble; 10 Hz pose measurements with noise ~ N(0, R).
template <class Filter>
Mc run_mc(int runs, double duration, const Mat12<double>& P0, const Mat12<double>& Qn,
          const Mat12<double>& Rn, std::uint64_t seed) {
  const double dt = 0.1;
  const int steps = static_cast<int>(std::lround(duration / dt));
  Model truth = bennu_model();
  truth.substeps = 4;
  std::mt19937_64 rng(seed);
  std::vector<double> nees_sum(steps, 0.0);
  double nis_sum = 0;
  long nis_n = 0;
  Mc out;
  for (int k = 0; k < runs; ++k) {
    State<double> xt = truth.retract(bennu_x0(), sample(rng, P0));
    Filter f(bennu_model(), bennu_x0(), P0, Qn, Rn);
    for (int i = 0; i < steps; ++i) {
      Status s;
      xt = truth.propagate(xt, Vec6<double>::Zero(), sample(rng, Qn), f.time(), dt, s);
      if (f.predict(Vec6<double>::Zero(), dt) != Status::ok) ++out.not_ok;
      const auto r = f.update(filter::measure_noisy(Measurement::pose, xt, sample(rng, Rn)));
      if (r.status != Status::ok) ++out.not_ok;
      nis_sum += r.nis;
      ++nis_n;
      nees_sum[i] += filter::nees(f.model(), xt, f.state(), f.covariance());
    }
  }
  filter::chi2_interval(12, runs, 0.95, out.lo, out.hi);
  long inside = 0;
  for (int i = 0; i < steps; ++i) {
    const double a = nees_sum[i] / runs;
    out.mean_nees += a / steps;
    inside += (a >= out.lo && a <= out.hi) ? 1 : 0;
  }
  out.frac_inside = static_cast<double>(inside) / steps;
  out.mean_nis = nis_sum / nis_n;
  return out;
}
}  // namespace

TEST(Ekf, MonteCarloConsistency) {
  // The gentle noise of test_tse3_filter.cpp (per 0.1 s step): process [1e-3 rad, 0.1 m, 1e-3 rad/s,
  // 1e-2 m/s], measurement [0.02 rad, 5 m, 0.01 rad/s, 0.05 m/s], initial [0.05 rad, 20 m, 0.02 rad/s, 0.1
  // m/s].
  const Mat12<double> Qn = diag_var(1e-3, 0.1, 1e-3, 1e-2), Rn = diag_var(0.02, 5, 0.01, 0.05),
                      P0 = diag_var(0.05, 20, 0.02, 0.1);
  const Mc r = run_mc<Ekf>(100, 30, P0, Qn, Rn, 21);
  std::printf(
      "EKF MC (100 runs, 30 s): time-avg NEES %.3f, NIS %.3f, [95%% %.3f, %.3f], steps inside %.1f%%\n",
      r.mean_nees, r.mean_nis, r.lo, r.hi, 100 * r.frac_inside);
  EXPECT_GT(r.mean_nees, r.lo);
  EXPECT_LT(r.mean_nees, r.hi);
  EXPECT_GT(r.mean_nis, r.lo);
  EXPECT_LT(r.mean_nis, r.hi);
  EXPECT_GT(r.frac_inside, 0.8);
  EXPECT_EQ(r.not_ok, 0);
}
