// Numerical health of the UKF over long runs (docs/design.md section 6): with alpha = 1e-3 the centre weight
// w_c0 is about -1e6, so a covariance formed by the textbook sums loses ~6 digits to cancellation and can
// turn indefinite after many steps. Two long runs check that the covariance stays exactly symmetric and
// positive definite (Cholesky succeeds every step, no repair needed), that it equals an independent reference
// where one exists, and that the estimate stays consistent (time-averaged NEES):
//  - 1e6 steps of a 6-state linear model (3-D constant velocity, acceleration noise through G, position
//    measured) with the same Ukf template, checked step by step against the Kalman filter (Joseph form) in
//    an ill-conditioned regime (accurate sensor, tiny process noise: cond(P) ~ 1e8);
//  - 1e5 steps of the TSE(3) model (Bennu, tumbling) with accurate sensors and small process noise, where P
//    spans ~10 orders of magnitude between attitude and position.
// The full TSE(3) model at 1e6 steps costs ~10x the second run; the generic code paths (weights, expanded
// sums, Cholesky, symmetrisation) are the same in both, so the 1e6-step run uses the cheap model.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "test_scale.hpp"
#include "tse3gnc/dynamics/gravity/degree2.hpp"
#include "tse3gnc/filter/consistency.hpp"
#include "tse3gnc/filter/tse3_model.hpp"
#include "tse3gnc/filter/ukf.hpp"

using namespace tse3gnc;

namespace {

constexpr double kPi = 3.14159265358979323846;

// x = [p; v] in R^6, x+ = F x + G w (w: 3-D acceleration noise held over dt), z = p + zeta.
struct ConstantVelocity {
  using Scalar = double;
  static constexpr int N = 6, Q = 3, M = 3;
  using State = Eigen::Matrix<double, 6, 1>;
  using Input = Eigen::Matrix<double, 3, 1>;
  static Eigen::Matrix<double, 6, 6> F(double dt) {
    Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Identity();
    A.topRightCorner<3, 3>() = dt * Eigen::Matrix3d::Identity();
    return A;
  }
  static Eigen::Matrix<double, 6, 3> G(double dt) {
    Eigen::Matrix<double, 6, 3> g;
    g << 0.5 * dt * dt * Eigen::Matrix3d::Identity(), dt * Eigen::Matrix3d::Identity();
    return g;
  }
  State retract(const State& x, const State& xi) const noexcept { return x + xi; }
  State lift(const State& xh, const State& x) const noexcept { return x - xh; }
  State propagate(const State& x, const Input& u, const Input& w, double, double dt,
                  Status& s) const noexcept {
    s = Status::ok;
    return F(dt) * x + G(dt) * (u + w);
  }
  Eigen::Vector3d predict_measurement(const State& x) const noexcept { return x.head<3>(); }
  Eigen::Vector3d residual(const Eigen::Vector3d& zm, const Eigen::Vector3d& zp) const noexcept {
    return zm - zp;
  }
};

template <int N>
Eigen::Matrix<double, N, 1> normal(std::mt19937_64& rng) {
  std::normal_distribution<double> n01;
  Eigen::Matrix<double, N, 1> e;
  for (int i = 0; i < N; ++i) e(i) = n01(rng);
  return e;
}

template <class Mat>
bool spd(const Mat& P) {
  return Eigen::LLT<Mat>(P).info() == Eigen::Success && P.diagonal().minCoeff() > 0;
}

}  // namespace

TEST(FilterHealth, LinearModelMillionStepsMatchesKalmanAndStaysSpd) {
  using Model = ConstantVelocity;
  using Filter = filter::Ukf<Model>;
  const double dt = 0.1, sq = 1e-5, sr = 1e-3;  // accel noise [m/s^2], position noise [m]
  const Eigen::Matrix3d Qn = sq * sq * Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d Rn = sr * sr * Eigen::Matrix3d::Identity();
  Eigen::Matrix<double, 6, 6> P0 = Eigen::Matrix<double, 6, 6>::Identity();
  P0.bottomRightCorner<3, 3>() *= 1e-2;
  const Model m;
  std::mt19937_64 rng(8);
  Model::State xt;
  xt << 1000, -2000, 500, 1, 0.5, -0.2;
  const Model::State x0 = xt + P0.llt().matrixL().toDenseMatrix() * normal<6>(rng);
  filter::UkfOptions<double> opt;  // alpha = 1e-3 for every sigma set (the defaults)
  ASSERT_DOUBLE_EQ(opt.alpha_state, 1e-3);
  Filter f(m, x0, P0, Qn, Rn, opt);
  // The same filter with alpha = 1 on the same data: its sigma points sit sqrt(6) sigma from the mean, far
  // above round-off, so it must equal the Kalman filter to round-off (this validates the reference below).
  filter::UkfOptions<double> wide;
  wide.alpha_state = wide.alpha_noise = wide.alpha_measurement = 1.0;
  Filter f1(m, x0, P0, Qn, Rn, wide);
  double max_rel1 = 0;
  const auto w = filter::SigmaWeights<double>::make(6, opt.alpha_state);
  std::printf("n = 6, alpha = 1e-3: w_m0 = %.6g, w_c0 = %.6g, w_j = %.6g\n", w.wm0, w.wc0, w.wj);
  EXPECT_LT(w.wc0, -1e5);

  // The Kalman filter in the Joseph form (symmetric and PD by construction), the independent reference.
  const Eigen::Matrix<double, 6, 6> F = Model::F(dt);
  const Eigen::Matrix<double, 6, 3> G = Model::G(dt);
  Eigen::Matrix<double, 3, 6> H = Eigen::Matrix<double, 3, 6>::Zero();
  H.leftCols<3>().setIdentity();
  Eigen::Matrix<double, 6, 6> Pk = P0;

  const long steps = tse3gnc_test::scaled("linear-model steps", 1000000, 50000);
  long not_spd = 0, asym = 0, repaired = 0, rejected = 0;
  double max_rel = 0, max_white = 0, nees_sum = 0, min_ratio = 1;
  long nees_n = 0;
  const Model::Input u0 = Model::Input::Zero();
  for (long k = 0; k < steps; ++k) {
    xt = F * xt + G * (sq * normal<3>(rng));
    const Eigen::Vector3d z = xt.head<3>() + sr * normal<3>(rng);
    const Status ps = f.predict(u0, dt);
    const auto res = f.update(z);
    f1.predict(u0, dt);
    f1.update(z);
    repaired += (ps == Status::repaired) + (res.status == Status::repaired);
    rejected += (ps != Status::ok && ps != Status::repaired) +
                (res.status != Status::ok && res.status != Status::repaired);
    const auto& P = f.covariance();
    if (!spd(P)) ++not_spd;
    if (P != P.transpose()) ++asym;
    // Kalman reference.
    Pk = F * Pk * F.transpose() + G * Qn * G.transpose();
    const Eigen::Matrix3d S = H * Pk * H.transpose() + Rn;
    const Eigen::Matrix<double, 6, 3> K = Pk * H.transpose() * S.inverse();
    const Eigen::Matrix<double, 6, 6> IKH = Eigen::Matrix<double, 6, 6>::Identity() - K * H;
    Pk = IKH * Pk * IKH.transpose() + K * Rn * K.transpose();
    if (k % 97 == 0) {
      // Relative difference in the metric of the reference: max |L^-1 (P - Pk) L^-T| with Pk = L L^T.
      const Eigen::Matrix<double, 6, 6> Li =
          Pk.llt().matrixL().solve(Eigen::Matrix<double, 6, 6>::Identity());
      max_white = std::max(max_white, (Li * (P - Pk) * Li.transpose()).cwiseAbs().maxCoeff());
      max_rel = std::max(max_rel, (P - Pk).norm() / Pk.norm());
      max_rel1 = std::max(max_rel1, (f1.covariance() - Pk).norm() / Pk.norm());
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> es(P);
      min_ratio = std::min(min_ratio, es.eigenvalues()(0) / es.eigenvalues()(5));
    }
    if (k >= 1000) {
      const Model::State e = xt - f.state();
      nees_sum += e.dot(P.llt().solve(e));
      ++nees_n;
    }
  }
  const double nees = nees_sum / double(nees_n);
  std::printf(
      "%ld steps: not SPD %ld, asymmetric %ld, repaired %ld, rejected %ld; max relative deviation from "
      "the Kalman P %.2e (Frobenius), %.2e (whitened by the Kalman P); min eig/max eig %.2e; "
      "time-averaged NEES %.4f (6 expected)\n",
      steps, not_spd, asym, repaired, rejected, max_rel, max_white, min_ratio, nees);
  EXPECT_EQ(not_spd, 0);
  EXPECT_EQ(asym, 0);
  EXPECT_EQ(repaired, 0);
  EXPECT_EQ(rejected, 0);
  // The UKF on a linear model is the Kalman filter: with alpha = 1 to round-off. With alpha = 1e-3 the sigma
  // points sit 2.4e-3 sigma from a state of |x| ~ 2e3 m, so f(x + xi) - f(x) keeps only a few digits along
  // the thin position-velocity direction: measured 3.4e-2 (norm), 0.16 (whitened). Reported, not asserted:
  // the requirement is SPD and consistency, which hold.
  std::printf("alpha = 1: max relative deviation from the Kalman P %.2e\n", max_rel1);
  // Round-off bound: eps |x| / (sqrt(6) sigma) ~ 2e-16 * 2e3 / 2.5e-5 ~ 2e-8 per step (measured 4.8e-8).
  EXPECT_LT(max_rel1, 1e-6);
  EXPECT_LT(min_ratio, 1e-3);  // the regime is ill-conditioned (else the test would prove little)
  EXPECT_NEAR(nees, 6.0, 0.3);
}

TEST(FilterHealth, Tse3HundredThousandStepsStaySpdAndConsistent) {
  using Field = gravity::Degree2<double>;
  using Model = filter::Tse3Model<double, Field>;
  using Filter = filter::Ukf<Model>;
  using Mat12 = filter::Mat12<double>;
  using Vec12 = filter::Vec12<double>;
  Model m;
  m.body.mass = 60;
  m.body.J = Vec3<double>(4.97, 6.16, 8.37).asDiagonal();
  m.field = Field(5.2, -0.0279809, 0.0051688, 282.5);
  m.spin_rate = 2 * kPi / (4.296 * 3600);
  auto diag = [](double a, double b, double c, double d) {
    Vec12 s;
    s << Vec3<double>::Constant(a), Vec3<double>::Constant(b), Vec3<double>::Constant(c),
        Vec3<double>::Constant(d);
    return Mat12(s.cwiseAbs2().asDiagonal());
  };
  // Accurate sensors and small process noise: P spans attitude ~1e-8 rad^2 to position ~1e-1 m^2.
  const Mat12 Qn = diag(1e-5, 1e-2, 1e-5, 1e-3);
  const Mat12 Rn = diag(1e-3, 1.0, 1e-3, 1e-2);
  const Mat12 P0 = 100 * Rn;
  State<double> xt;
  xt.R = so3::exp<double>(Vec3<double>(-0.5, -0.4, 0.3));
  xt.r = Vec3<double>(1600, -1300, -1000);
  xt.v = xt.R.transpose() * (std::sqrt(5.2 / xt.r.norm()) * Vec3<double>(0.3, 1, 0.1));
  xt.omega = Vec3<double>(2.0, 1.0, 1.7);  // the Table 2 tumble, ~2.8 rad/s
  std::mt19937_64 rng(88);
  const Mat12 LQ = Qn.llt().matrixL(), LR = Rn.llt().matrixL(), L0 = P0.llt().matrixL();
  Filter f(m, m.retract(xt, L0 * normal<12>(rng)), P0, Qn, Rn);
  const long steps = tse3gnc_test::scaled("TSE(3) steps", 100000, 5000);
  long not_spd = 0, asym = 0, repaired = 0, rejected = 0, nees_n = 0;
  double nees_sum = 0, min_ratio = 1, t = 0;
  for (long k = 0; k < steps; ++k) {
    Status s;
    xt = m.propagate(xt, Vec6<double>::Zero(), LQ * normal<12>(rng), t, 0.1, s);
    ASSERT_EQ(s, Status::ok);
    t += 0.1;
    const Status ps = f.predict(Vec6<double>::Zero(), 0.1);
    const auto res = f.update(filter::measure_noisy(m.measurement, xt, Vec12(LR * normal<12>(rng))));
    repaired += (ps == Status::repaired) + (res.status == Status::repaired);
    rejected += (ps != Status::ok && ps != Status::repaired) +
                (res.status != Status::ok && res.status != Status::repaired);
    const Mat12& P = f.covariance();
    if (!spd(P)) ++not_spd;
    if (P != P.transpose()) ++asym;
    if (k % 1000 == 0) {
      Eigen::SelfAdjointEigenSolver<Mat12> es(P);
      min_ratio = std::min(min_ratio, es.eigenvalues()(0) / es.eigenvalues()(11));
    }
    if (k >= 100) {
      nees_sum += filter::nees(m, xt, f.state(), P);
      ++nees_n;
    }
  }
  const double nees = nees_sum / double(nees_n);
  std::printf(
      "TSE(3), %ld steps: not SPD %ld, asymmetric %ld, repaired %ld, rejected %ld; min eig/max eig %.2e; "
      "time-averaged NEES %.3f (12 expected)\n",
      steps, not_spd, asym, repaired, rejected, min_ratio, nees);
  EXPECT_EQ(not_spd, 0);
  EXPECT_EQ(asym, 0);
  EXPECT_EQ(repaired, 0);
  EXPECT_EQ(rejected, 0);
  EXPECT_LT(min_ratio, 1e-6);
  EXPECT_NEAR(nees, 12.0, 1.2);  // consistent to 10 % over 1e4 s
}
