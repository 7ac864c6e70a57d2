// The UKF on TSE(3) (filter/tse3_model.hpp, measurement.hpp) on a Bennu-like case: propagation equal to the
// dynamics, covariance against finite-difference linearizations, Monte Carlo consistency (NEES, NIS), the
// tumble through theta = pi with both measurement models (and the subtracted residual as a negative
// control), dropped measurements, gated outliers, bias, long-run SPD covariance, no heap allocation.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "test_alloc_counter.hpp"
#include "test_scale.hpp"
#include "tse3gnc/dynamics/gravity/degree2.hpp"
#include "tse3gnc/dynamics/gravity/model.hpp"
#include "tse3gnc/filter/consistency.hpp"
#include "tse3gnc/filter/tse3_model.hpp"
#include "tse3gnc/filter/ukf.hpp"

using namespace tse3gnc;
using filter::Mat12;
using filter::Measurement;
using filter::Vec12;
using tse3gnc_test::scaled;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180;

using Field = gravity::Degree2<double>;
using Model = filter::Tse3Model<double, Field>;
using Filter = filter::Ukf<Model>;

Model bennu_model(Measurement meas = Measurement::pose) {
  Model m;
  m.body.mass = 60;
  m.body.J = Vec3<double>(4.97, 6.16, 8.37).asDiagonal();
  m.field = Field(5.2, -0.0279809, 0.0051688, 282.5);
  m.spin_rate = 2 * kPi / (4.296 * 3600);
  m.measurement = meas;
  return m;
}

/// The paper's Table 2 initial state (SI; Theta a rotation vector, v0 inertial converted to S).
State<double> bennu_x0() {
  State<double> x;
  x.R = so3::exp<double>(Vec3<double>(-30, -25, 18) * kDeg);
  x.r = Vec3<double>(1600, -1300, -1000);
  const Vec3<double> vN = std::sqrt(5.2 / x.r.norm()) * Vec3<double>(0.3, 1, 0.1);
  x.v = x.R.transpose() * vN;
  x.omega = Vec3<double>(115, 60, 96) * kDeg;
  return x;
}

Mat12<double> diag_var(const Vec3<double>& s_th, double s_r, double s_w, double s_v) {
  Vec12<double> d;
  d << s_th, Vec3<double>::Constant(s_r), Vec3<double>::Constant(s_w), Vec3<double>::Constant(s_v);
  return d.cwiseAbs2().asDiagonal();
}
Mat12<double> diag_var(double s_th, double s_r, double s_w, double s_v) {
  return diag_var(Vec3<double>::Constant(s_th), s_r, s_w, s_v);
}

Vec12<double> sample(std::mt19937_64& rng, const Mat12<double>& C) {
  std::normal_distribution<double> n01;
  Vec12<double> e;
  for (int i = 0; i < 12; ++i) e(i) = n01(rng);
  return Eigen::LLT<Mat12<double>>(C).matrixL() * e;
}

/// Normalized difference max |D^-1 (A - B) D^-1| with D = sqrt(diag(B)).
double normalized_diff(const Mat12<double>& A, const Mat12<double>& B) {
  const Vec12<double> d = B.diagonal().cwiseSqrt().cwiseInverse();
  return (d.asDiagonal() * (A - B) * d.asDiagonal()).cwiseAbs().maxCoeff();
}

}  // namespace

TEST(Tse3Model, RetractionLiftAndMeasurementResidualsAreInverses) {
  std::mt19937_64 rng(11);
  const State<double> x = bennu_x0();
  double worst = 0, worst_meas = 0;
  for (int k = 0; k < 200; ++k) {
    const Vec12<double> xi = sample(rng, diag_var(0.8, 50, 0.5, 1));
    worst = std::max(worst, (filter::tse3_lift(x, filter::tse3_retract(x, xi)) - xi).norm() / xi.norm());
    for (Measurement kind : {Measurement::pose, Measurement::se3_log}) {
      // Around a rotation of angle close to pi, where the rotation vector wraps.
      State<double> y = x;
      y.R = so3::exp<double>(Vec3<double>(0, 0, kPi - 0.01 * (k % 3)));
      const Vec12<double> z = filter::measure(kind, y);
      const Vec12<double> d = sample(rng, diag_var(0.05, 5, 0.1, 0.1));
      const Vec12<double> zm = filter::compose(kind, z, d);
      worst_meas = std::max(worst_meas, (filter::residual(kind, zm, z) - d).norm() / d.norm());
    }
  }
  std::printf("lift(retract(xi)) - xi: %.2e rel; residual(compose(z, d), z) - d: %.2e rel\n", worst,
              worst_meas);
  EXPECT_LT(worst, 1e-12);
  EXPECT_LT(worst_meas, 1e-11);
}

TEST(Tse3Model, PropagationIsTheDynamicsWithRightNoise) {
  for (auto method : {dynamics::Method::rkmk4, dynamics::Method::lgvi}) {
    for (int sub : {1, 5}) {
      Model m = bennu_model();
      m.method = method;
      m.substeps = sub;
      const State<double> x = bennu_x0();
      const Vec6<double> u = (Vec6<double>() << 0.01, -0.02, 0.03, 0.5, -0.2, 0.1).finished();
      Status s;
      const State<double> y = m.propagate(x, u, Vec12<double>::Zero(), 3.0, 0.1, s);
      ASSERT_EQ(s, Status::ok);
      State<double> ref = x;
      ASSERT_EQ(dynamics::propagate<double>(method, m.body, m.field, m.spin_rate, 3.0, u, 0.1, sub, ref),
                Status::ok);
      EXPECT_EQ(y.R, ref.R);
      EXPECT_EQ(y.r, ref.r);
      EXPECT_EQ(y.omega, ref.omega);
      EXPECT_EQ(y.v, ref.v);
      Vec12<double> w;
      w << 1e-3, -2e-3, 3e-3, 0.5, -1, 2, 0.01, 0.02, -0.03, 1, 2, 3;
      const State<double> yw = m.propagate(x, u, w, 3.0, 0.1, s);
      EXPECT_LT((filter::tse3_lift(y, yw) - w).norm(), 1e-12 * w.norm());
    }
  }
}

TEST(Tse3Filter, PredictionMatchesFiniteDifferenceLinearization) {
  // Small P and Q: the unscented propagation must equal F P F^T + G Q G^T, with F and G central
  // differences of x -> lift(f(x_hat), f(phi(x_hat, e))) and w -> lift(f(x_hat), f(x_hat, w)).
  for (auto method : {dynamics::Method::rkmk4, dynamics::Method::lgvi}) {
    Model m = bennu_model();
    m.method = method;
    const State<double> x = bennu_x0();
    std::mt19937_64 rng(12);
    Mat12<double> A;
    for (int i = 0; i < 12; ++i)
      for (int j = 0; j < 12; ++j) A(i, j) = std::normal_distribution<double>()(rng);
    const Mat12<double> Dp = diag_var(1e-4, 1e-2, 1e-4, 1e-4).cwiseSqrt();
    const Mat12<double> P = Dp * (A * A.transpose() / 12 + 0.5 * Mat12<double>::Identity()) * Dp;
    const Mat12<double> Qn = diag_var(2e-5, 3e-3, 1e-4, 1e-4);
    const Vec6<double> u = (Vec6<double>() << 0.02, 0.01, -0.01, 0.3, 0.1, -0.2).finished();
    const double dt = 0.1, t0 = 12.0;
    Filter f(m, x, P, Qn, diag_var(0.1, 1, 0.1, 0.1), {}, t0);
    ASSERT_EQ(f.predict(u, dt), Status::ok);
    Status s;
    const State<double> x1 = m.propagate(x, u, Vec12<double>::Zero(), t0, dt, s);
    Mat12<double> F, G;
    for (int j = 0; j < 12; ++j) {
      const double h = 1e-5;
      Vec12<double> e = Vec12<double>::Zero();
      e(j) = h;
      const Vec12<double> fp = m.lift(x1, m.propagate(m.retract(x, e), u, Vec12<double>::Zero(), t0, dt, s));
      const Vec12<double> fm = m.lift(x1, m.propagate(m.retract(x, -e), u, Vec12<double>::Zero(), t0, dt, s));
      F.col(j) = (fp - fm) / (2 * h);
      const Vec12<double> gp = m.lift(x1, m.propagate(x, u, e, t0, dt, s));
      const Vec12<double> gm = m.lift(x1, m.propagate(x, u, -e, t0, dt, s));
      G.col(j) = (gp - gm) / (2 * h);
    }
    const Mat12<double> Plin = F * P * F.transpose() + G * Qn * G.transpose();
    const double d = normalized_diff(f.covariance(), Plin);
    const double rel = (f.covariance() - Plin).norm() / Plin.norm();
    std::printf("%s: predicted P vs F P F^T + G Q G^T: max normalized diff %.2e, Frobenius rel %.2e\n",
                method == dynamics::Method::rkmk4 ? "rkmk4" : "lgvi", d, rel);
    EXPECT_LT(d, 1e-4);
    EXPECT_LT(rel, 1e-4);
    EXPECT_LT(m.lift(x1, f.state()).norm(), 1e-14 * x1.r.norm());
    EXPECT_DOUBLE_EQ(f.time(), t0 + dt);
  }
}

// The same model without the noise_is_retraction shortcut: the noise sigma points are propagated.
struct GenericNoiseModel : Model {
  static constexpr bool noise_is_retraction = false;
};
static_assert(filter::noise_is_retraction<Model>::value &&
              !filter::noise_is_retraction<GenericNoiseModel>::value);

TEST(Tse3Filter, NoiseShortcutEqualsPropagatedNoiseSigmaPoints) {
  GenericNoiseModel gm;
  static_cast<Model&>(gm) = bennu_model();
  const Mat12<double> P0 = diag_var(0.05, 20, 0.02, 0.1), Qn = diag_var(1e-3, 1, 0.01, 10);
  const Mat12<double> Rn = diag_var(0.02, 5, 0.01, 0.05);
  Filter fast(bennu_model(), bennu_x0(), P0, Qn, Rn);
  filter::Ukf<GenericNoiseModel> slow(gm, bennu_x0(), P0, Qn, Rn);
  double worst = 0;
  State<double> x = bennu_x0();
  Status s;
  for (int i = 0; i < 50; ++i) {
    x = fast.model().propagate(x, Vec6<double>::Zero(), Vec12<double>::Zero(), 0.1 * i, 0.1, s);
    ASSERT_EQ(fast.predict(Vec6<double>::Zero(), 0.1), Status::ok);
    ASSERT_EQ(slow.predict(Vec6<double>::Zero(), 0.1), Status::ok);
    worst = std::max(worst, normalized_diff(slow.covariance(), fast.covariance()));
    fast.update(filter::measure(Measurement::pose, x));
    slow.update(filter::measure(Measurement::pose, x));
  }
  std::printf("noise shortcut vs propagated noise sigma points: max normalized P diff %.2e\n", worst);
  EXPECT_LT(worst, 1e-6);
}

TEST(Tse3Filter, UpdateMatchesLinearKalmanUpdate) {
  for (Measurement kind : {Measurement::pose, Measurement::se3_log}) {
    Model m = bennu_model(kind);
    State<double> x = bennu_x0();
    x.R = so3::exp<double>(Vec3<double>(0.3, -2.0, 2.2));  // angle 3.0 rad: near the wrap
    std::mt19937_64 rng(13);
    Mat12<double> A;
    for (int i = 0; i < 12; ++i)
      for (int j = 0; j < 12; ++j) A(i, j) = std::normal_distribution<double>()(rng);
    // Small P: the unscented update adds the curvature mean shift ybar = O(P) of the predicted measurement,
    // which the linear update lacks; it is second order and must vanish as P shrinks.
    const Mat12<double> Dp = diag_var(1e-4, 1e-2, 1e-4, 1e-4).cwiseSqrt();
    const Mat12<double> P = Dp * (A * A.transpose() / 12 + 0.5 * Mat12<double>::Identity()) * Dp;
    const Mat12<double> Rn = diag_var(2e-4, 0.02, 2e-4, 2e-4);
    Filter f(m, x, P, Mat12<double>::Identity() * 1e-6, Rn);
    // A measurement one sigma or so away, across the wrap for the attitude part.
    const State<double> xt = m.retract(x, sample(rng, P));
    const Vec12<double> z = filter::measure_noisy(kind, xt, sample(rng, Rn));
    const Vec12<double> z0 = m.predict_measurement(x);
    Eigen::Matrix<double, 12, 12> H;
    for (int j = 0; j < 12; ++j) {
      const double h = 1e-6;
      Vec12<double> e = Vec12<double>::Zero();
      e(j) = h;
      H.col(j) = (m.residual(m.predict_measurement(m.retract(x, e)), z0) -
                  m.residual(m.predict_measurement(m.retract(x, -e)), z0)) /
                 (2 * h);
    }
    const Vec12<double> r = m.residual(z, z0);
    const Mat12<double> Sk = H * P * H.transpose() + Rn;
    const Mat12<double> K = P * H.transpose() * Sk.inverse();
    const State<double> x_kf = m.retract(x, K * r);
    const Mat12<double> P_kf = P - K * Sk * K.transpose();
    const auto res = f.update(z);
    ASSERT_EQ(res.status, Status::ok);
    const double nis_kf = r.dot(Sk.inverse() * r);
    const Vec12<double> dx = m.lift(x_kf, f.state()).cwiseQuotient(P_kf.diagonal().cwiseSqrt());
    const double dP = normalized_diff(f.covariance(), P_kf);
    std::printf(
        "%s: update vs linear KF: state diff %.2e sigma, P diff %.2e (normalized), NIS %.6f vs %.6f\n",
        filter::to_string(kind), dx.cwiseAbs().maxCoeff(), dP, res.nis, nis_kf);
    EXPECT_LT(dx.cwiseAbs().maxCoeff(), 1e-4);
    EXPECT_LT(dP, 1e-4);
    EXPECT_NEAR(res.nis, nis_kf, 1e-4 * nis_kf);
  }
}

namespace {

struct McConfig {
  Measurement kind = Measurement::pose;
  int runs = 200;
  double duration = 60, dt = 0.1;
  Mat12<double> Q, R, P0;
  bool subtract_residual = false;  // negative control
  double drop_probability = 0;     // measurements dropped at random (predict only)
  double outlier_probability = 0;  // 20-sigma outliers
  double gate = 0;
  Vec12<double> true_bias = Vec12<double>::Zero();
  bool model_bias = false;
  std::uint64_t seed = 1;
};

struct McResult {
  double mean_nees = 0, mean_nis = 0, max_nees = 0;
  double frac_steps_inside = 0;  // fraction of time steps whose run-averaged NEES lies in the interval
  long updates = 0, gated = 0, outliers = 0, outliers_gated = 0, repaired = 0, rejected = 0;
  double lo = 0, hi = 0, lo_nis = 0, hi_nis = 0;
  double min_angle_to_pi = 10;  // how close the true rotation came to pi
};

// A filter model whose residual is plain subtraction (the negative control of the wrap at pi).
struct SubtractModel : Model {
  Vec12<double> residual(const Vec12<double>& zm, const Vec12<double>& zp) const noexcept { return zm - zp; }
};

template <class M>
McResult run_mc(const McConfig& c, const M& model) {
  // Truth: the same dynamics with 4 RK4 substeps per filter step (not the filter's own integrator), then the
  // process noise g exp(eta^), V + eta_V with eta ~ N(0, Q).
  Model truth_model = bennu_model(c.kind);
  truth_model.substeps = 4;
  const int steps = static_cast<int>(std::lround(c.duration / c.dt));
  std::vector<double> nees_sum(steps, 0.0);
  McResult out;
  std::mt19937_64 rng(c.seed);
  std::uniform_real_distribution<double> uni;
  long nis_count = 0;
  double nis_sum = 0;
  const Mat12<double> Rc = c.R;
  const Eigen::LLT<Mat12<double>> Rllt(Rc);
  for (int k = 0; k < c.runs; ++k) {
    const State<double> x_hat0 = bennu_x0();
    State<double> xt = truth_model.retract(x_hat0, sample(rng, c.P0));
    M fm = model;
    if (c.model_bias) fm.bias = c.true_bias;
    filter::UkfOptions<double> opt;
    opt.gate = c.gate;
    filter::Ukf<M> f(fm, x_hat0, c.P0, c.Q, c.R, opt);
    double t = 0;
    for (int i = 0; i < steps; ++i) {
      Status s;
      xt = truth_model.propagate(xt, Vec6<double>::Zero(), sample(rng, c.Q), t, c.dt, s);
      t += c.dt;
      out.min_angle_to_pi = std::min(out.min_angle_to_pi, kPi - so3::log<double>(xt.R).norm());
      const Status ps = f.predict(Vec6<double>::Zero(), c.dt);
      if (ps == Status::repaired) ++out.repaired;
      if (ps == Status::rejected) ++out.rejected;
      if (!(uni(rng) < c.drop_probability)) {
        Vec12<double> zeta = sample(rng, c.R);
        const bool outlier = uni(rng) < c.outlier_probability;
        if (outlier) {
          // 20 sigma along a random direction of the whitened measurement noise.
          Vec12<double> dir = sample(rng, Mat12<double>::Identity());
          zeta = Rllt.matrixL() * (20 * dir.normalized());
          ++out.outliers;
        }
        const Vec12<double> z = filter::measure_noisy(c.kind, xt, zeta, c.true_bias);
        const auto res = f.update(z);
        ++out.updates;
        if (res.status == Status::gated) {
          ++out.gated;
          if (outlier) ++out.outliers_gated;
        } else if (!outlier) {
          nis_sum += res.nis;
          ++nis_count;
        }
        if (res.status == Status::repaired) ++out.repaired;
        if (res.status == Status::rejected) ++out.rejected;
      }
      const double e = filter::nees(f.model(), xt, f.state(), f.covariance());
      nees_sum[i] += std::isfinite(e) ? e : 1e300;
      out.max_nees = std::max(out.max_nees, std::isfinite(e) ? e : 1e300);
    }
  }
  filter::chi2_interval(12, c.runs, 0.95, out.lo, out.hi);
  filter::chi2_interval(12, c.runs, 0.95, out.lo_nis, out.hi_nis);
  long inside = 0;
  for (int i = 0; i < steps; ++i) {
    const double a = nees_sum[i] / c.runs;
    out.mean_nees += a / steps;
    if (a >= out.lo && a <= out.hi) ++inside;
  }
  out.frac_steps_inside = static_cast<double>(inside) / steps;
  out.mean_nis = nis_count ? nis_sum / nis_count : 0;
  return out;
}

void print(const char* name, const McResult& r, int runs) {
  std::printf(
      "%s (%d runs): time-avg NEES %.3f [95%% %.3f, %.3f], NIS %.3f, max NEES %.3g, steps inside %.1f%%, "
      "updates %ld gated %ld (outliers %ld, gated %ld), repaired %ld rejected %ld, closest to pi %.2e rad\n",
      name, runs, r.mean_nees, r.lo, r.hi, r.mean_nis, r.max_nees, 100 * r.frac_steps_inside, r.updates,
      r.gated, r.outliers, r.outliers_gated, r.repaired, r.rejected, r.min_angle_to_pi);
}

// Statistical-test noise (gentler than the paper's Table 2, stated in the report): process per 0.1 s step
// [1e-3 rad, 0.1 m, 1e-3 rad/s, 1e-2 m/s], measurement [0.02 rad, 5 m, 0.01 rad/s, 0.05 m/s],
// initial [0.05 rad, 20 m, 0.02 rad/s, 0.1 m/s]; the Table 2 initial state (2.8 rad/s tumble).
McConfig gentle(Measurement kind) {
  McConfig c;
  c.kind = kind;
  c.Q = diag_var(1e-3, 0.1, 1e-3, 1e-2);
  c.R = diag_var(0.02, 5, 0.01, 0.05);
  c.P0 = diag_var(0.05, 20, 0.02, 0.1);
  return c;
}

}  // namespace

TEST(Tse3Filter, MonteCarloConsistency) {
  McConfig c = gentle(Measurement::pose);
  c.runs = static_cast<int>(scaled("Monte Carlo runs", c.runs, 20));
  const McResult r = run_mc(c, bennu_model(c.kind));
  print("MC pose", r, c.runs);
  EXPECT_GT(r.mean_nees, r.lo);
  EXPECT_LT(r.mean_nees, r.hi);
  EXPECT_GT(r.mean_nis, r.lo_nis);
  EXPECT_LT(r.mean_nis, r.hi_nis);
  EXPECT_EQ(r.rejected, 0);
}

TEST(Tse3Filter, TumbleThroughPiBothModelsAndSubtractionDiverges) {
  for (Measurement kind : {Measurement::pose, Measurement::se3_log}) {
    McConfig c = gentle(kind);
    c.runs = static_cast<int>(scaled("tumble runs", 20, 5));
    c.duration = 30;
    c.seed = 2 + static_cast<int>(kind);
    const McResult good = run_mc(c, bennu_model(kind));
    print(kind == Measurement::pose ? "tumble pose, group residual" : "tumble se3_log, group residual", good,
          c.runs);
    // The truth rotation passes through pi (the 2.8 rad/s tumble wraps the rotation vector every ~2 s).
    EXPECT_LT(good.min_angle_to_pi, 1e-2);
    EXPECT_GT(good.mean_nees, good.lo);
    EXPECT_LT(good.mean_nees, good.hi);
    // Bounded: no single NEES beyond the 1 - 1e-7 quantile of chi-square(12) over 6000 samples.
    EXPECT_LT(good.max_nees, filter::chi2_quantile(1 - 1e-7, 12));

    c.runs = 5;
    SubtractModel sm;
    static_cast<Model&>(sm) = bennu_model(kind);
    const McResult bad = run_mc(c, sm);
    print(kind == Measurement::pose ? "tumble pose, subtracted residual"
                                    : "tumble se3_log, subtracted residual",
          bad, c.runs);
    EXPECT_GT(bad.max_nees, 1e3);
    EXPECT_GT(bad.mean_nees, 10 * good.hi);
  }
}

TEST(Tse3Filter, DroppedMeasurementsAndGatedOutliers) {
  McConfig c = gentle(Measurement::pose);
  c.runs = static_cast<int>(scaled("runs with the gate", 50, 10));
  c.drop_probability = 0.3;
  c.outlier_probability = 0.05;
  c.gate = filter::chi2_quantile(1 - 1e-4, 12);
  const McResult r = run_mc(c, bennu_model(c.kind));
  print("drops 30% + 5% 20-sigma outliers, gate p = 1e-4", r, c.runs);
  EXPECT_EQ(r.outliers_gated, r.outliers);
  EXPECT_GT(r.outliers, 100);
  // Good measurements wrongly gated: expected 1e-4 of ~2e4, i.e. about 2.
  EXPECT_LE(r.gated - r.outliers_gated, 10);  // Poisson(2): P(X > 10) ~ 1e-5
  EXPECT_GT(r.mean_nees, r.lo);
  EXPECT_LT(r.mean_nees, r.hi);
  EXPECT_GT(r.mean_nis, r.lo_nis);
  EXPECT_LT(r.mean_nis, r.hi_nis);

  // Without the gate, the same outliers make the filter inconsistent (so the test above can fail).
  c.gate = 0;
  c.runs = static_cast<int>(scaled("runs without the gate", 20, 5));
  const McResult u = run_mc(c, bennu_model(c.kind));
  print("same, no gate", u, c.runs);
  EXPECT_GT(u.mean_nees, u.hi);
}

TEST(Tse3Filter, MeasurementBiasModelled) {
  for (Measurement kind : {Measurement::pose, Measurement::se3_log}) {
    McConfig c = gentle(kind);
    c.runs = static_cast<int>(scaled("bias runs", 20, 5));
    c.duration = 30;
    c.true_bias << 0.03, -0.02, 0.01, 8, -6, 4, 0.01, 0, -0.01, 0.05, 0.05, -0.05;
    c.model_bias = true;
    const McResult with = run_mc(c, bennu_model(kind));
    print(kind == Measurement::pose ? "bias modelled (pose)" : "bias modelled (se3_log)", with, c.runs);
    EXPECT_GT(with.mean_nees, with.lo);
    EXPECT_LT(with.mean_nees, with.hi);
    c.model_bias = false;
    const McResult without = run_mc(c, bennu_model(kind));
    print(kind == Measurement::pose ? "bias ignored (pose)" : "bias ignored (se3_log)", without, c.runs);
    EXPECT_GT(without.mean_nees, 2 * with.hi);
  }
}

TEST(Tse3Filter, NoHeapAllocationInPredictOrUpdate) {
  // With the runtime-selected field (gravity::Model, a std::variant) as the Python bindings use it.
  using VModel = filter::Tse3Model<double, gravity::Model<double>>;
  VModel vm;
  const Model base = bennu_model();
  vm.body = base.body;
  vm.field = gravity::Model<double>(base.field);
  vm.spin_rate = base.spin_rate;
  Filter f(base, bennu_x0(), diag_var(0.05, 20, 0.02, 0.1), diag_var(1e-3, 0.1, 1e-3, 1e-2),
           diag_var(0.02, 5, 0.01, 0.05));
  VModel vse = vm;
  vse.measurement = Measurement::se3_log;
  vse.substeps = 5;
  vse.method = dynamics::Method::lgvi;
  vse.bias(4) = 1.0;
  filter::UkfOptions<double> opt;
  opt.gate = 30;
  filter::Ukf<VModel> g(vse, bennu_x0(), diag_var(0.05, 20, 0.02, 0.1), diag_var(1e-3, 0.1, 1e-3, 1e-2),
                        diag_var(0.02, 5, 0.01, 0.05), opt);
  std::vector<Vec12<double>> zs(1000), zg(1000);
  State<double> x = bennu_x0();
  Status s;
  for (int i = 0; i < 1000; ++i) {
    x = base.propagate(x, Vec6<double>::Zero(), Vec12<double>::Zero(), 0.1 * i, 0.1, s);
    zs[i] = filter::measure(Measurement::pose, x);
    zg[i] = filter::measure(Measurement::se3_log, x);
  }
  const long before = tse3gnc_test::allocations();
  for (int i = 0; i < 1000; ++i) {
    f.predict(Vec6<double>::Zero(), 0.1);
    f.update(zs[i]);
    g.predict(Vec6<double>::Zero(), 0.1);
    g.update(zg[i]);
  }
  EXPECT_EQ(tse3gnc_test::allocations() - before, 0);
}
