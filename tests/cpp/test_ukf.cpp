// The generic UKF-M (filter/ukf.hpp) on two models of our own: a linear model, on which the UKF must equal
// the Kalman filter, and an attitude random walk on SO(3) measured by a star tracker, which must stay
// consistent while the attitude turns through pi (and diverges with a subtracted residual: negative control).
#include <gtest/gtest.h>

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <random>

#include "test_alloc_counter.hpp"
#include "tse3gnc/filter/cholesky.hpp"
#include "tse3gnc/filter/consistency.hpp"
#include "tse3gnc/filter/ukf.hpp"
#include "tse3gnc/lie/so3.hpp"

using namespace tse3gnc;
using filter::Ukf;

namespace {

// x = [p (2); v (2)], x+ = F x + B u + G w, z = H x + zeta. Mildly coupled so that nothing is diagonal.
struct LinearModel {
  using Scalar = double;
  static constexpr int N = 4, Q = 2, M = 2;
  using State = Eigen::Matrix<double, 4, 1>;
  using Input = Eigen::Matrix<double, 2, 1>;
  Eigen::Matrix<double, 4, 4> F(double dt) const {
    Eigen::Matrix<double, 4, 4> A = Eigen::Matrix<double, 4, 4>::Identity();
    A.topRightCorner<2, 2>() = dt * Eigen::Matrix2d::Identity();
    A(2, 3) = 0.1 * dt;
    A(3, 2) = -0.2 * dt;
    return A;
  }
  Eigen::Matrix<double, 4, 2> G(double dt) const {
    Eigen::Matrix<double, 4, 2> g;
    g << 0.5 * dt * dt, 0, 0, 0.5 * dt * dt, dt, 0.1 * dt, 0, dt;
    return g;
  }
  Eigen::Matrix<double, 2, 4> H() const {
    Eigen::Matrix<double, 2, 4> h;
    h << 1, 0.3, 0, 0, 0, 1, 0.2, 0;
    return h;
  }
  State retract(const State& x, const State& xi) const noexcept { return x + xi; }
  State lift(const State& xh, const State& x) const noexcept { return x - xh; }
  State propagate(const State& x, const Input& u, const Input& w, double, double dt,
                  Status& s) const noexcept {
    s = Status::ok;
    return F(dt) * x + G(dt) * (u + w);
  }
  Eigen::Vector2d predict_measurement(const State& x) const noexcept { return H() * x; }
  Eigen::Vector2d residual(const Eigen::Vector2d& zm, const Eigen::Vector2d& zp) const noexcept {
    return zm - zp;
  }
};

// Attitude R (S to N) driven by a known body rate held over the step and a right random walk:
// R+ = R exp(omega dt) exp(w), w ~ N(0, Q). A star tracker measures R_m = R exp(zeta), reported as the
// rotation vector of R_m (which wraps at pi).
struct So3Model {
  using Scalar = double;
  static constexpr int N = 3, Q = 3, M = 3;
  using State = Eigen::Matrix3d;
  using Input = Eigen::Vector3d;
  bool subtract_residual = false;  // negative control: z_meas - z_pred on the wrapped rotation vectors
  State retract(const State& R, const Eigen::Vector3d& xi) const noexcept { return R * so3::exp<double>(xi); }
  Eigen::Vector3d lift(const State& Rh, const State& R) const noexcept {
    return so3::log<double>(Rh.transpose() * R);
  }
  State propagate(const State& R, const Input& w_body, const Eigen::Vector3d& w, double, double dt,
                  Status& s) const noexcept {
    s = Status::ok;
    return R * so3::exp<double>(Eigen::Vector3d(w_body * dt)) * so3::exp<double>(w);
  }
  Eigen::Vector3d predict_measurement(const State& R) const noexcept { return so3::log<double>(R); }
  Eigen::Vector3d residual(const Eigen::Vector3d& zm, const Eigen::Vector3d& zp) const noexcept {
    if (subtract_residual) return zm - zp;
    return so3::log<double>(Eigen::Matrix3d(so3::exp<double>(zp).transpose() * so3::exp<double>(zm)));
  }
};

template <int K>
Eigen::Matrix<double, K, K> random_spd(std::mt19937_64& rng, double scale) {
  std::normal_distribution<double> n01;
  Eigen::Matrix<double, K, K> A;
  for (int i = 0; i < K; ++i)
    for (int j = 0; j < K; ++j) A(i, j) = n01(rng);
  return scale * (A * A.transpose() / K + 0.1 * Eigen::Matrix<double, K, K>::Identity());
}

template <int K>
Eigen::Matrix<double, K, 1> gaussian(std::mt19937_64& rng, const Eigen::Matrix<double, K, K>& C) {
  std::normal_distribution<double> n01;
  Eigen::Matrix<double, K, 1> e;
  for (int i = 0; i < K; ++i) e(i) = n01(rng);
  return Eigen::LLT<Eigen::Matrix<double, K, K>>(C).matrixL() * e;
}

}  // namespace

TEST(UkfWeights, MatchDesignSection6) {
  const double alpha = 1e-3;
  const int n = 12;
  const auto w = filter::SigmaWeights<double>::make(n, alpha);
  const double lambda = (alpha * alpha - 1) * n;
  EXPECT_DOUBLE_EQ(w.lambda, lambda);
  EXPECT_DOUBLE_EQ(w.wj, 1 / (2 * (n + lambda)));
  EXPECT_DOUBLE_EQ(w.wm0, lambda / (lambda + n));
  EXPECT_DOUBLE_EQ(w.wc0, lambda / (lambda + n) + 3 - alpha * alpha);
  // Mean weights sum to 1 (Eq. 47 with W_c would give w_c0 + 2n w_j = 4 - alpha^2).
  EXPECT_NEAR(w.wm0 + 2 * n * w.wj, 1.0, 1e-9);
  // The expanded centre coefficient equals beta + 1 - alpha^2 with beta = 2 (scaled unscented transform).
  EXPECT_NEAR(w.mean_term(n), 2 - alpha * alpha, 1e-6);
}

TEST(UkfCholesky, FixedSizeFactorIsTheLlt) {
  // filter::Cholesky (the filters' fixed-size factorization) against Eigen's LLT: the same factor to
  // round-off on SPD matrices with condition numbers up to 1e12, L L^T = A, the upper triangle of A not
  // read, and failure on an indefinite, a singular and a NaN matrix.
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0, 1);
  using Mat12 = Eigen::Matrix<double, 12, 12>;
  double worst = 0, worst_rec = 0;
  for (int trial = 0; trial < 50; ++trial) {
    Mat12 B;
    for (int i = 0; i < 144; ++i) B.data()[i] = g(rng);
    const Eigen::HouseholderQR<Mat12> qr(B);
    const Mat12 U = qr.householderQ();
    Eigen::Matrix<double, 12, 1> ev;
    for (int i = 0; i < 12; ++i) ev(i) = std::pow(10.0, -12.0 * (trial % 5) / 4.0 * i / 11.0) * (1 + i);
    Mat12 A = U * ev.asDiagonal() * U.transpose();
    A = (0.5 * (A + A.transpose())).eval();
    Mat12 Au = A;
    Au.triangularView<Eigen::StrictlyUpper>().setConstant(7.0);  // not read
    const filter::Cholesky<double, 12> c(Au);
    ASSERT_TRUE(c.ok());
    ASSERT_EQ(c.info(), Eigen::Success);
    const Mat12 Le = Eigen::LLT<Mat12>(A).matrixL();
    EXPECT_TRUE(c.lower().triangularView<Eigen::StrictlyUpper>().toDenseMatrix().isZero(0));
    // Relative to the condition number, about 10^(3 (trial % 5)): both are backward stable.
    worst = std::max(worst, (c.lower() - Le).cwiseAbs().maxCoeff() / Le.cwiseAbs().maxCoeff() /
                                std::pow(10.0, 3.0 * (trial % 5)));
    worst_rec = std::max(
        worst_rec, (c.lower() * c.lower().transpose() - A).cwiseAbs().maxCoeff() / A.cwiseAbs().maxCoeff());
  }
  EXPECT_LE(worst, 1e-14);
  EXPECT_LE(worst_rec, 1e-14);
  Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  I(1, 1) = -1;
  EXPECT_FALSE((filter::Cholesky<double, 3>(I).ok()));
  I(1, 1) = 0;
  EXPECT_FALSE((filter::Cholesky<double, 3>(I).ok()));
  I(1, 1) = std::nan("");
  EXPECT_FALSE((filter::Cholesky<double, 3>(I).ok()));
  EXPECT_EQ((filter::Cholesky<double, 3>(I).info()), Eigen::NumericalIssue);
  const Eigen::Matrix2f F = (Eigen::Matrix2f() << 4, 2, 2, 5).finished();
  const filter::Cholesky<float, 2> cf(F);  // the scalar type is a parameter
  ASSERT_TRUE(cf.ok());
  EXPECT_EQ(cf.lower()(0, 0), 2.0f);
  EXPECT_EQ(cf.lower()(1, 0), 1.0f);
  EXPECT_EQ(cf.lower()(1, 1), 2.0f);
}

TEST(UkfLinear, EqualsKalmanFilter) {
  std::mt19937_64 rng(1);
  LinearModel m;
  const auto P0 = random_spd<4>(rng, 0.5);
  const auto Qn = random_spd<2>(rng, 0.1);
  const auto Rn = random_spd<2>(rng, 0.2);
  LinearModel::State x0(1.0, -2.0, 0.5, 0.3);
  for (double alpha : {1e-3, 0.1, 1.0}) {
    filter::UkfOptions<double> opt;
    opt.alpha_state = opt.alpha_noise = opt.alpha_measurement = alpha;
    Ukf<LinearModel> ukf(m, x0, P0, Qn, Rn, opt);
    Eigen::Vector4d x = x0;
    Eigen::Matrix4d P = P0;
    double worst_x = 0, worst_P = 0, worst_nis = 0;
    for (int k = 0; k < 50; ++k) {
      const double dt = 0.1 + 0.01 * k;
      const Eigen::Vector2d u(std::sin(0.3 * k), std::cos(0.2 * k));
      ASSERT_EQ(ukf.predict(u, dt), Status::ok);
      const auto F = m.F(dt);
      const auto G = m.G(dt);
      x = F * x + G * u;
      P = F * P * F.transpose() + G * Qn * G.transpose();
      worst_x = std::max(worst_x, (ukf.state() - x).norm() / x.norm());
      worst_P = std::max(worst_P, (ukf.covariance() - P).norm() / P.norm());
      const Eigen::Vector2d z = m.H() * x + gaussian<2>(rng, Rn);
      const auto res = ukf.update(z);
      ASSERT_EQ(res.status, Status::ok);
      const auto H = m.H();
      const Eigen::Matrix2d Sk = H * P * H.transpose() + Rn;
      const Eigen::Matrix<double, 4, 2> K = P * H.transpose() * Sk.inverse();
      const Eigen::Vector2d r = z - H * x;
      x += K * r;
      P -= K * Sk * K.transpose();
      worst_x = std::max(worst_x, (ukf.state() - x).norm() / x.norm());
      worst_P = std::max(worst_P, (ukf.covariance() - P).norm() / P.norm());
      worst_nis =
          std::max(worst_nis, std::abs(res.nis - r.dot(Sk.inverse() * r)) / (1 + r.dot(Sk.inverse() * r)));
      ASSERT_LT((res.residual - r).norm(), 1e-9 * (1 + r.norm()));
    }
    std::printf("alpha %.0e: max rel. diff vs Kalman filter: x %.2e  P %.2e  NIS %.2e\n", alpha, worst_x,
                worst_P, worst_nis);
    // Exact in exact arithmetic; in floating point the sigma deviations (size alpha sigma) are differences of
    // states of size |x|, so rounding grows like eps |x| / (alpha sigma).
    const double tol = 1e-11 / alpha;
    EXPECT_LT(worst_x, tol);
    EXPECT_LT(worst_P, tol);
    EXPECT_LT(worst_nis, tol);
    EXPECT_DOUBLE_EQ(ukf.time(), [] {
      double t = 0;
      for (int k = 0; k < 50; ++k) t += 0.1 + 0.01 * k;
      return t;
    }());
  }
}

TEST(UkfStatus, RejectsBadInputAndKeepsState) {
  std::mt19937_64 rng(2);
  LinearModel m;
  const auto Rn = random_spd<2>(rng, 0.1), Qn = random_spd<2>(rng, 0.1);  // R first (see test_random.hpp)
  const auto P0 = random_spd<4>(rng, 1);
  Ukf<LinearModel> ukf(m, LinearModel::State(1, 2, 3, 4), P0, Qn, Rn);
  const auto x = ukf.state();
  const auto P = ukf.covariance();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(ukf.predict(Eigen::Vector2d(nan, 0), 0.1), Status::non_finite_input);
  EXPECT_EQ(ukf.predict(Eigen::Vector2d(0, 0), nan), Status::non_finite_input);
  EXPECT_EQ(ukf.predict(Eigen::Vector2d(0, 0), 0.0), Status::invalid_argument);
  EXPECT_EQ(ukf.predict(Eigen::Vector2d(0, 0), -1.0), Status::invalid_argument);
  EXPECT_EQ(ukf.update(Eigen::Vector2d(std::numeric_limits<double>::infinity(), 0)).status,
            Status::non_finite_input);
  EXPECT_EQ(ukf.state(), x);
  EXPECT_EQ(ukf.covariance(), P);
  EXPECT_EQ(ukf.time(), 0.0);

  // Gating: a 20-sigma outlier is reported as gated with its NIS, the state untouched; a normal one passes.
  ukf.set_gate(filter::chi2_quantile(0.9999, 2));
  const Eigen::Vector2d z_pred = m.H() * x;
  const Eigen::Matrix2d Sk = m.H() * P * m.H().transpose() + ukf.measurement_noise();
  const Eigen::Vector2d dir = Eigen::LLT<Eigen::Matrix2d>(Sk).matrixL() * Eigen::Vector2d(1, 0);
  auto res = ukf.update(z_pred + 20 * dir);
  EXPECT_EQ(res.status, Status::gated);
  EXPECT_NEAR(res.nis, 400.0, 1e-6);
  EXPECT_EQ(ukf.state(), x);
  res = ukf.update(z_pred + 1 * dir);
  EXPECT_EQ(res.status, Status::ok);
  EXPECT_NEAR(res.nis, 1.0, 1e-9);
}

TEST(UkfStatus, RepairsIndefiniteCovariance) {
  LinearModel m;
  Eigen::Matrix4d P0 = Eigen::Matrix4d::Identity();
  P0(0, 1) = P0(1, 0) = 1.5;  // eigenvalues -0.5, 2.5, 1, 1
  Ukf<LinearModel> ukf(m, LinearModel::State::Zero(), P0, Eigen::Matrix2d::Identity(),
                       Eigen::Matrix2d::Identity());
  const Eigen::Matrix4d P = ukf.covariance();
  EXPECT_EQ(Eigen::LLT<Eigen::Matrix4d>(P).info(), Eigen::Success);
  EXPECT_LT((P - P.transpose()).norm(), 1e-15);
  Eigen::Matrix4d Q = P0;
  EXPECT_TRUE(ukf.repair(Q));
  Eigen::Matrix4d Pc = ukf.covariance();
  EXPECT_FALSE(ukf.repair(Pc));
  // A nearly singular update (R ~ 0 on a large P) stays SPD.
  Ukf<LinearModel> hard(m, LinearModel::State::Zero(), 1e6 * Eigen::Matrix4d::Identity(),
                        Eigen::Matrix2d::Zero(), 1e-20 * Eigen::Matrix2d::Identity());
  for (int k = 0; k < 100; ++k) {
    const auto r = hard.update(Eigen::Vector2d(1, 2));
    ASSERT_TRUE(r.status == Status::ok || r.status == Status::repaired || r.status == Status::rejected);
    ASSERT_EQ(Eigen::LLT<Eigen::Matrix4d>(hard.covariance()).info(), Eigen::Success) << k;
    ASSERT_TRUE(hard.state().allFinite());
    hard.predict(Eigen::Vector2d::Zero(), 0.1);
  }
}

namespace {
struct So3Run {
  double mean_nees = 0, max_nees = 0, mean_nis = 0;
};

So3Run run_so3(bool subtract, int runs, std::uint64_t seed, double* interval_lo = nullptr,
               double* interval_hi = nullptr) {
  // Body rate 0.7 rad/s about a tilted axis for 20 s: the true rotation passes pi several times.
  So3Model m;
  m.subtract_residual = subtract;
  const Eigen::Vector3d w_body = 0.7 * Eigen::Vector3d(1, 2, 2).normalized();
  const Eigen::Matrix3d Qn = 1e-4 * Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d Rn = 4e-4 * Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d P0 = 1e-2 * Eigen::Matrix3d::Identity();
  const double dt = 0.1;
  const int steps = 200;
  std::mt19937_64 rng(seed);
  double sum_nees = 0, sum_nis = 0, max_nees = 0;
  for (int k = 0; k < runs; ++k) {
    Eigen::Matrix3d R = so3::exp<double>(Eigen::Vector3d(2.5, 0.5, -1.0));
    const Eigen::Matrix3d R0 = R * so3::exp<double>(gaussian<3>(rng, P0));
    Ukf<So3Model> ukf(m, R0, P0, Qn, Rn);
    for (int i = 0; i < steps; ++i) {
      Status s;
      R = m.propagate(R, w_body, gaussian<3>(rng, Qn), 0, dt, s);
      ukf.predict(w_body, dt);
      const Eigen::Matrix3d Rm = R * so3::exp<double>(gaussian<3>(rng, Rn));
      const auto res = ukf.update(so3::log<double>(Rm));
      const double e = filter::nees(m, R, ukf.state(), ukf.covariance());
      sum_nees += e;
      sum_nis += res.nis;
      max_nees = std::max(max_nees, e);
    }
  }
  if (interval_lo) filter::chi2_interval(3, runs, 0.95, *interval_lo, *interval_hi);
  return {sum_nees / (runs * steps), max_nees, sum_nis / (runs * steps)};
}
}  // namespace

TEST(UkfSo3, ConsistentThroughPiAndSubtractionDiverges) {
  double lo, hi;
  const So3Run good = run_so3(false, 100, 3, &lo, &hi);
  std::printf(
      "SO(3), group residual: time-avg NEES %.3f NIS %.3f (95%% interval for 100 runs [%.3f, %.3f]), max "
      "NEES %.1f\n",
      good.mean_nees, good.mean_nis, lo, hi, good.max_nees);
  // The interval is for a 100-run average at one time; the time average of such averages is at least as
  // tight.
  EXPECT_GT(good.mean_nees, lo);
  EXPECT_LT(good.mean_nees, hi);
  EXPECT_GT(good.mean_nis, lo);
  EXPECT_LT(good.mean_nis, hi);
  const So3Run bad = run_so3(true, 10, 4);
  std::printf("SO(3), subtracted residual (negative control): time-avg NEES %.1f, max NEES %.3g\n",
              bad.mean_nees, bad.max_nees);
  EXPECT_GT(bad.max_nees, 100.0);
  EXPECT_GT(bad.mean_nees, 3 * hi);
}

TEST(UkfAlloc, NoHeapAllocationInPredictOrUpdate) {
  std::mt19937_64 rng(5);
  LinearModel lm;
  const auto Rn = random_spd<2>(rng, 0.1), Qn = random_spd<2>(rng, 0.1);  // R first (see test_random.hpp)
  const auto P0 = random_spd<4>(rng, 1);
  Ukf<LinearModel> lin(lm, LinearModel::State(1, 2, 3, 4), P0, Qn, Rn);
  So3Model sm;
  Ukf<So3Model> att(sm, Eigen::Matrix3d::Identity(), 1e-2 * Eigen::Matrix3d::Identity(),
                    1e-4 * Eigen::Matrix3d::Identity(), 1e-3 * Eigen::Matrix3d::Identity());
  const long before = tse3gnc_test::allocations();
  for (int k = 0; k < 1000; ++k) {
    lin.predict(Eigen::Vector2d(0.1, 0.2), 0.1);
    lin.update(Eigen::Vector2d(0.01 * k, 0.02 * k));
    att.predict(Eigen::Vector3d(0.3, 0.2, 0.1), 0.1);
    att.update(Eigen::Vector3d(0.001 * k, 0.2, 0.3));
  }
  const long after = tse3gnc_test::allocations();
  EXPECT_EQ(after - before, 0);
  // The counter itself works (so that the zero above can fail).
  auto* p = new std::vector<double>(100);
  EXPECT_GT(tse3gnc_test::allocations(), after);
  delete p;
}
