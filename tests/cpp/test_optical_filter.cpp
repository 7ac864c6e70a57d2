// Optical navigation in the filter core (docs/design.md, "Optical navigation"): the camera, altimeter,
// star-tracker and gyro measurements and the gyro-bias model. Jacobians against central differences in
// each model's own error coordinates (the TSE(3), the invariant and both with the bias); the bias model's
// transition against differences of its propagation; per-landmark gating against the update without the
// bad landmark; no heap allocation; a Monte Carlo of the hover (NEES inside its 95 % band, NIS per sensor,
// the bias converging) for each filter; the Sun setting on the landmarks for 60 s.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "optical_fixture.hpp"
#include "test_scale.hpp"
#include "tse3gnc/filter/ekf.hpp"
#include "tse3gnc/filter/iekf.hpp"
#include "tse3gnc/filter/ukf.hpp"
#include "tse3gnc/sim/optical_monte_carlo.hpp"

using tse3gnc_test::scaled;
using tse3gnc_test::scaled_duration;

namespace {

using InvModel = filter::Tse3InvariantModel<double, Field>;
using BInvModel = filter::GyroBiasModel<InvModel>;

/// A state of the model's type: x, with the bias b if the model has one.
template <class Mo>
typename Mo::State as_state(const State<double>& x, const Vec3<double>& b) {
  if constexpr (filter::has_gyro_bias<Mo>::value)
    return BState(x, b);
  else
    return x;
}

/// Typical error scales of the model's coordinates [rad, m, rad/s, m/s, rad/s]: the difference steps are
/// 1e-5 of them, and the Jacobians are compared in these units.
template <class Mo>
Eigen::Matrix<double, Mo::N, 1> error_scale() {
  Eigen::Matrix<double, Mo::N, 1> d;
  d.template head<12>() << Vec3<double>::Constant(1e-3), Vec3<double>::Constant(10),
      Vec3<double>::Constant(1e-4), Vec3<double>::Constant(1e-2);
  if constexpr (Mo::N == 15) d.template tail<3>().setConstant(5e-6);
  return d;
}

/// max |(H - H_fd) D| / max |H_fd D| for the measurement's group g at x, H_fd by central differences of
/// residual(predict(phi(x, e)), predict(x)) in the model's coordinates.
template <class Mo, class Meas>
double jacobian_error(const Mo& m, const typename Mo::State& x, const Meas& meas, int g) {
  constexpr int G = Meas::group;
  const Eigen::Matrix<double, Mo::N, 1> D = error_scale<Mo>();
  const Eigen::Matrix<double, G, 1> z0 = meas.predict(m, x, g);
  Eigen::Matrix<double, G, Mo::N> Hfd;
  for (int j = 0; j < Mo::N; ++j) {
    Eigen::Matrix<double, Mo::N, 1> e = Eigen::Matrix<double, Mo::N, 1>::Zero();
    e(j) = 1e-5 * D(j);
    Hfd.col(j) =
        (meas.residual(m, meas.predict(m, m.retract(x, e), g), z0, g) -
         meas.residual(m, meas.predict(m, m.retract(x, Eigen::Matrix<double, Mo::N, 1>(-e)), g), z0, g)) /
        (2 * e(j));
  }
  const Eigen::Matrix<double, G, Mo::N> H = meas.jacobian(m, x, g);
  return ((H - Hfd) * D.asDiagonal()).cwiseAbs().maxCoeff() / (Hfd * D.asDiagonal()).cwiseAbs().maxCoeff();
}

template <class Mo>
Mo make_model() {
  if constexpr (filter::has_gyro_bias<Mo>::value)
    return Mo(typename Mo::BaseModel(bennu_model()));
  else
    return Mo(bennu_model());
}

template <class Mo>
class SensorJacobians : public ::testing::Test {};
using Models = ::testing::Types<Model, InvModel, BModel, BInvModel>;
TYPED_TEST_SUITE(SensorJacobians, Models, ::testing::internal::DefaultNameGenerator);

TYPED_TEST(SensorJacobians, MatchCentralDifferencesInTheModelsCoordinates) {
  using Mo = TypeParam;
  const Mo m = make_model<Mo>();
  const Suite s;
  std::mt19937_64 rng(5);
  double worst_cam = 0, worst_alt = 0, worst_st = 0, worst_gyro = 0;
  int landmarks = 0;
  for (int k = 0; k < 4; ++k) {
    State<double> x0 = hover_state(s, normal_draws<3>(rng));
    // A moving, rotating spacecraft (the invariant map depends on v), slightly off the look-at attitude.
    x0.R = x0.R * so3::exp<double>(Vec3<double>(0.02 * normal_draws<3>(rng)));
    x0.v = 0.05 * normal_draws<3>(rng);
    x0.omega = 1e-3 * normal_draws<3>(rng);
    const auto x = as_state<Mo>(x0, Vec3<double>(5e-6 * normal_draws<3>(rng)));
    const double t = 100.0 * k;
    const Mat3<double> R_NB = dynamics::rotation_NB(s.spin_rate, t);
    Image img;
    const Status cs =
        sensors::camera_image<double, kMaxLandmarks>(s.camera, *s.shape, s.map, x, R_NB, sun_behind(x),
                                                     Eigen::Matrix<double, 2, kMaxLandmarks>::Zero(), img);
    ASSERT_EQ(cs, Status::ok);
    ASSERT_GT(img.count, 5);
    landmarks += img.count;
    filter::CameraMeasurement<double, kMaxLandmarks> cam{&s.camera, &s.map, &img, R_NB};
    for (int g = 0; g < img.count; ++g) worst_cam = std::max(worst_cam, jacobian_error(m, x, cam, g));
    const auto ret = sensors::altimeter_predict(s.altimeter, *s.shape, x, R_NB);
    ASSERT_TRUE(ret.valid);
    const auto alt = filter::AltimeterMeasurement<double>::make(s.altimeter, *s.shape, R_NB, x, ret);
    ASSERT_TRUE(alt.active(0));
    worst_alt = std::max(worst_alt, jacobian_error(m, x, alt, 0));
    sensors::StarTracker<double> tr = s.tracker;
    tr.R_ST = so3::exp<double>(Vec3<double>(0.3 * normal_draws<3>(rng)));  // a tilted mounting
    worst_st = std::max(worst_st, jacobian_error(m, x, filter::StarTrackerMeasurement<double>{&tr}, 0));
    worst_gyro = std::max(worst_gyro, jacobian_error(m, x, filter::GyroMeasurement<double>{&s.gyro, 0.1}, 0));
  }
  std::printf(
      "Jacobian vs central differences (scaled, %d landmarks): camera %.2e, altimeter %.2e, "
      "star tracker %.2e, gyro %.2e\n",
      landmarks, worst_cam, worst_alt, worst_st, worst_gyro);
  EXPECT_LT(worst_cam, 1e-6);
  EXPECT_LT(worst_alt, 1e-6);
  EXPECT_LT(worst_st, 1e-6);
  EXPECT_LT(worst_gyro, 1e-6);
}

template <class Mo>
class BiasModel : public ::testing::Test {};
using BiasModels = ::testing::Types<BModel, BInvModel>;
TYPED_TEST_SUITE(BiasModel, BiasModels, ::testing::internal::DefaultNameGenerator);

TYPED_TEST(BiasModel, RetractLiftPropagateAndTransitionMatchCentralDifferences) {
  using Mo = TypeParam;
  const Mo m = make_model<Mo>();
  const Suite s;
  std::mt19937_64 rng(6);
  State<double> x0 = hover_state(s, Vec3<double>(1, 0.3, -0.2));
  x0.v = Vec3<double>(0.03, -0.02, 0.01);
  x0.omega = Vec3<double>(1e-3, -2e-3, 5e-4);
  const BState x(x0, Vec3<double>(4e-6, -3e-6, 2e-6));
  const Eigen::Matrix<double, 15, 1> D = error_scale<Mo>();
  // lift(retract(xi)) = xi.
  const Vec15<double> xi = D.cwiseProduct(normal_draws<15>(rng));
  EXPECT_LT((m.lift(x, m.retract(x, xi)) - xi).cwiseQuotient(D).norm(), 1e-9);
  // Propagation: the base model's, the bias a random walk.
  const Vec6<double> u = (Vec6<double>() << 1e-4, -2e-4, 1e-4, 0.01, -0.02, 0.01).finished();
  const double t = 50, dt = 0.1;
  Status st;
  const BState x1 = m.propagate(x, u, Vec15<double>::Zero(), t, dt, st);
  ASSERT_EQ(st, Status::ok);
  const State<double> ref = m.base().propagate(x, u, Vec12<double>::Zero(), t, dt, st);
  EXPECT_EQ(x1.r, ref.r);
  EXPECT_EQ(x1.b, x.b);
  Mat15<double> F, G, Ffd, Gfd;
  ASSERT_EQ(ekf_transition(m, x, x1, u, t, dt, F, G), Status::ok);
  for (int j = 0; j < 15; ++j) {
    Vec15<double> e = Vec15<double>::Zero();
    e(j) = 1e-5 * D(j);
    Ffd.col(j) =
        (m.lift(x1, m.propagate(m.retract(x, e), u, Vec15<double>::Zero(), t, dt, st)) -
         m.lift(x1, m.propagate(m.retract(x, Vec15<double>(-e)), u, Vec15<double>::Zero(), t, dt, st))) /
        (2 * e(j));
    Gfd.col(j) = (m.lift(x1, m.propagate(x, u, e, t, dt, st)) -
                  m.lift(x1, m.propagate(x, u, Vec15<double>(-e), t, dt, st))) /
                 (2 * e(j));
  }
  const auto Di = D.cwiseInverse().asDiagonal();
  const double eF = (Di * (F - Ffd) * D.asDiagonal()).cwiseAbs().maxCoeff();
  const double eG = (Di * (G - Gfd) * D.asDiagonal()).cwiseAbs().maxCoeff();
  std::printf("bias model: F vs differences %.2e, G %.2e (scaled, max |F| %.2f)\n", eF, eG,
              (Di * F * D.asDiagonal()).cwiseAbs().maxCoeff());
  EXPECT_LT(eF, 1e-6);
  EXPECT_LT(eG, 1e-6);
  // The bias rows and columns: identity.
  EXPECT_TRUE((F.bottomRightCorner<3, 3>().isIdentity(0.0)));
  EXPECT_TRUE((F.block<12, 3>(0, 12).isZero(0.0)));
}

}  // namespace

namespace {

/// The hover case of the Monte Carlo (per 0.1 s step): process noise [1e-6 rad, 1e-4 m, 1e-6 rad/s,
/// 1e-5 m/s] (unmodelled torques and forces of a hovering spacecraft, well above SRP's 1e-9 m/s^2 in
/// the position rows) and the gyro's bias random walk K^2 dt; initial sigmas [1e-3 rad, 10 m, 1e-5 rad/s,
/// 1 cm/s, the gyro's 1 deg/h turn-on bias]. Sensors (optical_fixture.hpp) at their rates: gyro 10 Hz,
/// star tracker 2 Hz, altimeter 1 Hz, camera 1 Hz, at most 40 landmarks per image; no map error.
struct Hover {
  Suite s;
  sim::OpticalSuite<double> suite;
  sim::OpticalMcConfig<double> c;
  Hover() {
    suite.shape = s.shape;
    suite.map = &s.map;
    suite.truth_map = &s.map;
    suite.camera = s.camera;
    suite.altimeter = s.altimeter;
    suite.tracker = s.tracker;
    suite.gyro = s.gyro;
    suite.spin_rate = s.spin_rate;
    suite.gyro_every = 1;
    suite.tracker_every = 5;
    suite.altimeter_every = 10;
    suite.camera_every = 10;
    c.x0 = hover_state(s, Vec3<double>(1, 0.4, 0.3));
    c.sun_N = sun_behind(c.x0);
    c.Q = diag15(1e-6, 1e-4, 1e-6, 1e-5, s.gyro.rrw * std::sqrt(c.dt));
    c.P0 = diag15(1e-3, 10, 1e-5, 1e-2, s.gyro.initial_bias_sigma);
  }
};

template <class F>
struct MakeFilter {
  F operator()(const BModel& m, const BState& x, const Mat15<double>& P0, const Mat15<double>& Q) const {
    return F(m, x, P0, Q, Mat12<double>::Identity());
  }
};

template <class F>
const char* filter_name();
template <>
const char* filter_name<filter::Ekf<BModel>>() {
  return "EKF";
}
template <>
const char* filter_name<filter::Iekf<BModel>>() {
  return "IEKF";
}
template <>
const char* filter_name<filter::Ukf<BModel>>() {
  return "UKF";
}

void print(const char* name, const sim::OpticalMcResult<double>& r, int runs) {
  std::printf(
      "%s optical MC (%d runs): time-avg NEES %.2f, second half %.2f [95%% %.2f, %.2f] (15 dof), steps "
      "inside "
      "%.0f%% (second half %.0f%%), max %.1f; "
      "NIS/dof gyro %.3f, star tracker %.3f, altimeter %.3f, camera %.3f [band camera %.3f, %.3f]; "
      "%.1f landmarks/image, %ld gated of %ld images; end RMS r %.3f m (sigma %.3f), v %.2e m/s (%.2e), "
      "theta %.2e rad (%.2e), bias %.2e rad/s (%.2e; initial %.2e); not ok %ld\n",
      name, runs, r.mean_nees, r.mean_nees_late, r.lo, r.hi, 100 * r.frac_inside, 100 * r.frac_inside_late,
      r.max_avg_nees, r.gyro.per_dof(), r.tracker.per_dof(), r.altimeter.per_dof(), r.camera.per_dof(),
      r.camera.lo, r.camera.hi, r.mean_landmarks, r.gated_landmarks, r.images, r.rms_r, r.sig_r, r.rms_v,
      r.sig_v, r.rms_theta, r.sig_theta, r.rms_b, r.sig_b, r.sig_b0, r.not_ok);
}

/// Consistency once the initial transient (a 10 m prior linearized on a rough surface) has passed: the
/// second half's time-averaged NEES inside its 95 % band and most of its epochs inside; the NIS of every
/// sensor per dof inside the band of its run average.
void expect_consistent(const sim::OpticalMcResult<double>& r) {
  EXPECT_GT(r.mean_nees_late, r.lo);
  EXPECT_LT(r.mean_nees_late, r.hi);
  EXPECT_GT(r.frac_inside_late, 0.7);
  for (const auto* s : {&r.gyro, &r.tracker, &r.altimeter, &r.camera}) {
    EXPECT_GT(s->updates, 0);
    EXPECT_GT(s->per_dof(), s->lo);
    EXPECT_LT(s->per_dof(), s->hi);
  }
  EXPECT_EQ(r.not_ok, 0);
}

template <class F>
class OpticalFilter : public ::testing::Test {};
using Filters = ::testing::Types<filter::Ekf<BModel>, filter::Iekf<BModel>, filter::Ukf<BModel>>;
TYPED_TEST_SUITE(OpticalFilter, Filters, ::testing::internal::DefaultNameGenerator);

TYPED_TEST(OpticalFilter, HoverMonteCarloIsConsistentAndTheBiasConverges) {
  Hover h;
  h.c.runs = static_cast<int>(scaled("optical MC runs", 100, 10));
  h.c.duration = scaled_duration("optical MC duration", 120, 40);
  const BModel m(bennu_model());
  const auto r = sim::optical_monte_carlo<kMaxLandmarks, TypeParam>(h.c, m, h.suite, MakeFilter<TypeParam>{});
  print(filter_name<TypeParam>(), r, h.c.runs);
  expect_consistent(r);
  EXPECT_GT(r.mean_landmarks, 20);
  // The bias converges: its sigma well below the turn-on bias, and the errors consistent with it.
  EXPECT_LT(r.sig_b, 0.3 * r.sig_b0);
  EXPECT_LT(r.rms_b, 2 * r.sig_b);
  EXPECT_LT(r.rms_r, 1.0);  // sub-metre at 1 km
}

TYPED_TEST(OpticalFilter, SunSetGrowsTheCovarianceStaysConsistentAndRecovers) {
  Hover h;
  h.c.runs = static_cast<int>(scaled("Sun-set runs", 50, 6));
  const double lit = scaled_duration("Sun-set lit periods", 90, 20);
  h.c.sunset_start = lit;
  h.c.sunset_end = lit + 60;
  h.c.duration = lit + 60 + lit;
  const BModel m(bennu_model());
  const auto r = sim::optical_monte_carlo<kMaxLandmarks, TypeParam>(h.c, m, h.suite, MakeFilter<TypeParam>{});
  print(filter_name<TypeParam>(), r, h.c.runs);
  const auto at = [&](double t) { return r.sigma_r[static_cast<size_t>(std::lround(t / h.c.dt)) - 1]; };
  std::printf(
      "Sun set at %.0f s for 60 s: position sigma %.3f m before, %.3f m at the end of the dark, %.3f m "
      "at the end; run-avg NEES in the dark %.2f, after %.2f [95%% %.2f, %.2f]\n",
      lit, at(lit), at(lit + 60), at(h.c.duration), r.nees_sunset, r.nees_after, r.lo, r.hi);
  EXPECT_EQ(r.sunset_images_with_landmarks, 0) << "the Sun behind the body: no landmark lit";
  EXPECT_GT(at(lit + 60), 1.5 * at(lit));
  EXPECT_LT(at(h.c.duration), 1.3 * at(lit));
  EXPECT_GT(r.nees_sunset, r.lo);
  EXPECT_LT(r.nees_sunset, r.hi);
  EXPECT_GT(r.nees_after, r.lo);
  EXPECT_LT(r.nees_after, r.hi);
  EXPECT_EQ(r.not_ok, 0);
}

TYPED_TEST(OpticalFilter, OneBadLandmarkIsGatedAndTheOthersUsed) {
  Hover h;
  const BModel m(bennu_model());
  const BState x(h.c.x0, Vec3<double>(2e-6, -1e-6, 3e-6));
  const Mat15<double> P = diag15(1e-4, 2, 1e-6, 1e-3, 1e-6);
  const Mat3<double> R_NB = dynamics::rotation_NB(h.s.spin_rate, 10.0);
  std::mt19937_64 rng(8);
  const State<double> xt = m.retract(x, sample_n<15>(rng, P));
  Image img;
  Eigen::Matrix<double, 2, kMaxLandmarks> noise;
  for (int j = 0; j < kMaxLandmarks; ++j) noise.col(j) = normal_draws<2>(rng);
  const Status cs = sensors::camera_image<double, kMaxLandmarks>(h.s.camera, *h.s.shape, h.s.map, xt, R_NB,
                                                                 h.c.sun_N, noise, img);
  ASSERT_EQ(cs, Status::ok);
  ASSERT_GT(img.count, 10);
  const int bad = 3;
  img.pixel.col(bad) += Eigen::Vector2d(40, -30);  // a wrong match, 100 sigma off
  // The reference: the same image without the bad landmark.
  Image ref = img;
  for (int j = bad; j + 1 < img.count; ++j) {
    ref.index[static_cast<size_t>(j)] = img.index[static_cast<size_t>(j + 1)];
    ref.pixel.col(j) = img.pixel.col(j + 1);
  }
  --ref.count;
  TypeParam f(m, x, P, h.c.Q, Mat12<double>::Identity()), g = f;
  filter::CameraMeasurement<double, kMaxLandmarks> meas{&h.s.camera, &h.s.map, &img, R_NB};
  auto ref_meas = meas;
  ref_meas.image = &ref;
  const auto r = f.update(meas, meas.rows(img));
  const auto rr = g.update(ref_meas, ref_meas.rows(ref));
  ASSERT_TRUE(r.status == Status::ok || r.status == Status::repaired);
  EXPECT_EQ(r.gated_groups, 1);
  EXPECT_EQ(r.dof, 2 * (img.count - 1));
  EXPECT_EQ(rr.gated_groups, 0);
  // The bad landmark is the last one processed in the reference order only if it were last; the sequence
  // differs in order, so compare to the accuracy of sequential vs reordered processing (linear: equal).
  const Vec15<double> d = f.model().lift(g.state(), f.state());
  const double dn = d.cwiseQuotient(g.covariance().diagonal().cwiseSqrt()).cwiseAbs().maxCoeff();
  std::printf(
      "one bad landmark of %d: gated %d, NIS %.2f over %d dof (reference %.2f over %d); state vs "
      "reference %.2e sigma\n",
      img.count, r.gated_groups, r.nis, r.dof, rr.nis, rr.dof, dn);
  EXPECT_LT(dn, 1e-3);
  EXPECT_NEAR(r.nis, rr.nis, 1e-3 * rr.nis);
  // Without the gate the bad landmark is used and pulls the estimate off.
  meas.gate = 0;
  TypeParam u(m, x, P, h.c.Q, Mat12<double>::Identity());
  const auto ru = u.update(meas, meas.rows(img));
  EXPECT_EQ(ru.gated_groups, 0);
  const double du = f.model()
                        .lift(g.state(), u.state())
                        .cwiseQuotient(g.covariance().diagonal().cwiseSqrt())
                        .cwiseAbs()
                        .maxCoeff();
  EXPECT_GT(du, 1.0);
}

TYPED_TEST(OpticalFilter, EpochsDoNotAllocate) {
  Hover h;
  const BModel m(bennu_model());
  TypeParam f(m, BState(h.c.x0, Vec3<double>::Zero()), h.c.P0, h.c.Q, Mat12<double>::Identity());
  BModel truth = m;
  sim::Rng rng(3);
  BState xt(h.c.x0, Vec3<double>(1e-6, 2e-6, -1e-6));
  sim::OpticalEpoch<double> e;
  Status st;
  int used = 0, returns = 0;
  const long before = tse3gnc_test::allocations();
  for (long k = 0; k < 20; ++k) {
    xt = truth.propagate(xt, Vec6<double>::Zero(), Vec15<double>::Zero(), 0.1 * k, 0.1, st);
    f.predict(Vec6<double>::Zero(), 0.1);
    sim::optical_epoch<kMaxLandmarks>(f, h.suite, xt, xt.b, k, 0.1 * (k + 1), 0.1, h.c.sun_N, rng, e);
    used += e.landmarks_used;
    returns += e.altimeter_return ? 1 : 0;
  }
  const long n = tse3gnc_test::allocations() - before;
  EXPECT_EQ(n, 0) << "heap allocations in 20 epochs with every sensor";
  EXPECT_GT(used, 20);  // two images
  EXPECT_EQ(returns, 2);
}

}  // namespace
