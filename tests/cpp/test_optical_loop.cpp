// The closed loop on optical navigation (sim/optical_closed_loop.hpp): a hover 1 km above the Bennu v20
// surface with the v20 polyhedron's gravity (5,000 faces) and a cannonball SRP on the truth, 0.5 N / 0.05 N m
// actuator limits, the filter on the nominal degree-2 field, guidance and control on the estimate. Checked
// for each filter: the run completes, the camera sees landmarks and the altimeter returns, the estimate is
// sub-metre and consistent in the time average, and the hover on the estimate is as close as the hover on
// the truth plus the navigation error (the nav = truth run is the reference).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <variant>

#include "optical_fixture.hpp"
#include "test_scale.hpp"
#include "tse3gnc/dynamics/gravity/model.hpp"
#include "tse3gnc/filter/ekf.hpp"
#include "tse3gnc/filter/iekf.hpp"
#include "tse3gnc/sim/optical_closed_loop.hpp"

namespace {

using GField = gravity::Model<double>;

struct LoopCase {
  Suite s;
  sim::ClosedLoopConfig<GField> c;
  sim::OpticalConfig o;
  explicit LoopCase(double duration) {
    const double mu = 4.892;  // OSIRIS-REx radio science (scenarios/bennu_polyhedron.toml)
    c.body.mass = 60;
    c.body.J = Vec3<double>(4.97, 6.16, 8.37).asDiagonal();
    c.truth_body = c.body;
    c.field = gravity::Degree2<double>(mu, -0.0279809, 0.0051688, 282.5);
    // The truth's field: the polyhedron of the 5,000-face v20 mesh, except under the sanitizers
    // (TSE3GNC_TEST_SCALE < 1), where its 5,000 faces per step are 90 % of the test's time (~140 s of the
    // ~150 s per filter, Eigen's assertions on); there the truth flies the filter's degree-2 field (the
    // polyhedron's own code is checked under the sanitizers in test_polyhedron), and `make cpp-test` runs
    // the polyhedron truth.
    if (tse3gnc_test::test_scale() < 1) {
      c.truth_field = c.field;
    } else {
      c.truth_field = gravity::Polyhedron<double>::from_mu(s.shape->mesh(), mu);
    }
    c.spin_rate = s.spin_rate;
    const State<double> h = hover_state(s, Vec3<double>(1, 0.4, 0.3));
    c.x0 = h;
    c.x0.v = h.R.transpose() * Vec3<double>(0, 0, c.spin_rate).cross(h.r);  // at rest in B
    c.duration = duration;
    c.truth_dt = 0.1;  // LGVI at the filter step: the hover's rates are far below 1/dt
    c.filter_dt = 0.1;
    guidance::Hover<double> g;
    g.point = h.r;  // B = N at t = 0
    g.spin_rate = c.spin_rate;
    g.attitude = h.R;
    c.guidance = g;
    c.control.gravity_compensation = true;
    c.control.feedforward = true;
    c.control.max_force = 0.5;
    c.control.max_torque = 0.05;
    c.gains.k12 = 0.05;
    c.gains.kappa = 0.0005;  // bennu_realistic's gains
    c.P0_sigma << Vec3<double>::Constant(1e-3), Vec3<double>::Constant(10), Vec3<double>::Constant(1e-5),
        Vec3<double>::Constant(1e-2);
    c.Q_sigma << Vec3<double>::Constant(1e-6), Vec3<double>::Constant(1e-4), Vec3<double>::Constant(1e-6),
        Vec3<double>::Constant(1e-5);
    c.srp = srp::Cannonball<double>(1.5, 1.3);
    c.sun_direction_N = sun_behind(h);
    c.sun_distance = 1.1 * srp::kAU;
    c.seed = 11;
    o.suite.shape = s.shape;
    o.suite.map = &s.map;
    o.suite.truth_map = &s.map;
    o.suite.camera = s.camera;
    o.suite.altimeter = s.altimeter;
    o.suite.tracker = s.tracker;
    o.suite.gyro = s.gyro;
    o.suite.spin_rate = s.spin_rate;
    o.suite.tracker_every = 5;
  }
};

struct Stats {
  double rms_r = 0, rms_v = 0, track = 0, nees = 0, seen = 0, used = 0;
  int images = 0, due_alt = 0, returns = 0;
};

/// Second-half statistics of a run's record.
template <class Rec>
Stats second_half(const Rec& r, int K) {
  Stats s;
  int n = 0;
  for (int i = K / 2; i < K; ++i, ++n) {
    s.rms_r += r.r_err_N[i].squaredNorm() / 3;
    s.rms_v += r.v_err_N[i].squaredNorm() / 3;
    s.track += r.track_dist[i] * r.track_dist[i];
    s.nees += r.nees[i];
  }
  s.rms_r = std::sqrt(s.rms_r / n), s.rms_v = std::sqrt(s.rms_v / n), s.track = std::sqrt(s.track / n);
  s.nees /= n;
  for (int i = 0; i < K; ++i) {
    if (!std::isnan(r.landmarks_seen[i]))
      s.seen += r.landmarks_seen[i], s.used += r.landmarks_used[i], ++s.images;
    if (i > 0 && (i - 1) % 10 == 0) ++s.due_alt, s.returns += std::isnan(r.altimeter_range[i]) ? 0 : 1;
  }
  s.seen /= s.images, s.used /= s.images;
  return s;
}

template <class F>
class OpticalLoop : public ::testing::Test {};
template <class M>
using UkfT = filter::Ukf<M>;
template <class M>
using EkfT = filter::Ekf<M>;
template <class M>
using IekfT = filter::Iekf<M>;
template <template <class> class F>
struct Tag {
  template <class M>
  using type = F<M>;
};
using Filters = ::testing::Types<Tag<EkfT>, Tag<IekfT>, Tag<UkfT>>;
TYPED_TEST_SUITE(OpticalLoop, Filters, ::testing::internal::DefaultNameGenerator);

TYPED_TEST(OpticalLoop, HoversOnTheEstimateOverThePolyhedronWithSrp) {
  using Loop = sim::OpticalClosedLoop<GField, TypeParam::template type, kMaxLandmarks>;
  // Not scaled below 120 s: the second half must be past the transient of the 10 m initial estimate (at
  // 30 s the hover on the estimate is still 9 cm off, 3 times its navigation error).
  const double T = tse3gnc_test::scaled_duration("optical closed loop", 120, 120);
  LoopCase est(T), tru(T);
  if (tse3gnc_test::test_scale() < 1)
    std::printf("SCALED (TSE3GNC_TEST_SCALE=%g): the truth's field degree 2, not the polyhedron\n",
                tse3gnc_test::test_scale());
  tru.c.nav = sim::Nav::truth;
  ASSERT_EQ(sim::first_invalid(est.o), nullptr);
  Loop a(est.c, est.o), b(tru.c, tru.o);
  a.advance(a.steps_total());
  b.advance(b.steps_total());
  ASSERT_EQ(a.termination(), sim::Termination::completed);
  ASSERT_EQ(b.termination(), sim::Termination::completed);
  const int K = a.samples();
  const Stats s = second_half(a.record(), K), t = second_half(b.record(), K);
  std::printf(
      "optical closed loop %.0f s (%.3f s wall): second half position RMS %.3f m, velocity %.2e m/s, NEES "
      "%.1f (15 dof); hover on the estimate %.3f m RMS, on the truth %.3f m; %.1f landmarks seen, %.1f used "
      "per image (%d images); altimeter %d returns of %d\n",
      T, a.wall_seconds(), s.rms_r, s.rms_v, s.nees, s.track, t.track, s.seen, s.used, s.images, s.returns,
      s.due_alt);
  EXPECT_GT(s.used, 10);
  EXPECT_EQ(s.returns, s.due_alt);
  EXPECT_LT(s.rms_r, 0.5);   // sub-metre at 1 km
  EXPECT_LT(s.rms_v, 1e-2);  // sub-cm/s
  EXPECT_GT(s.nees, 0.5 * 15);
  EXPECT_LT(s.nees, 2.0 * 15);
  EXPECT_LT(s.track, t.track + 3 * s.rms_r);
  // A bad optical configuration is reported, not run.
  sim::OpticalConfig bad = est.o;
  bad.suite.map = nullptr;
  EXPECT_NE(sim::first_invalid(bad), nullptr);
  Loop c(est.c, bad);
  EXPECT_EQ(c.termination(), sim::Termination::bad_config);
}

// The descent guidance (guidance/descent.hpp) in the optical loop: from the 1 km hover down its radial line
// to 250 m above the surface, the attitude turning with the body so the camera keeps its target. A
// degree-2 truth (the polyhedron's cost is not what is tested here), no actuator limits, EKF. Checked: the
// run completes, the truth follows the reference (the navigation error plus the controller's lag), it ends
// at the end point, and along the descent the altimeter range falls from ~1000 m to ~250 m while the
// landmarks seen fall (the footprint shrinks 4 times in side: ~16 times fewer landmarks of the map in view).
TEST(OpticalDescent, FollowsTheDescentAndTheViewShrinks) {
  const double T = tse3gnc_test::scaled_duration("optical descent", 600, 150);
  LoopCase est(T);
  est.c.truth_field = est.c.field;
  est.c.srp = std::monostate{};
  est.c.control.max_force = std::numeric_limits<double>::infinity();
  est.c.control.max_torque = std::numeric_limits<double>::infinity();
  est.c.gains.k12 = 0.2;
  est.c.gains.kappa = 0.01;
  const auto& hov = std::get<guidance::Hover<double>>(est.c.guidance);
  guidance::Descent<double> d;
  d.point = hov.point;
  d.distance = 750;
  d.start_time = 0.1 * T;
  d.duration = 0.7 * T;
  d.spin_rate = hov.spin_rate;
  d.attitude = hov.attitude;
  est.c.guidance = d;
  // At rest in B at the start, turning with it (the descent's reference).
  est.c.x0.omega = hov.attitude.transpose() * Vec3<double>(0, 0, est.c.spin_rate);
  ASSERT_FALSE(sim::first_invalid(est.c));
  using Loop = sim::OpticalClosedLoop<GField, filter::Ekf, kMaxLandmarks>;
  Loop a(est.c, est.o);
  a.advance(a.steps_total());
  ASSERT_EQ(a.termination(), sim::Termination::completed);
  const auto& r = a.record();
  const int K = a.samples();
  // Mean landmarks seen and altimeter range over a window of the run [t0, t1).
  auto mean_in = [&](const std::vector<double>& v, double t0, double t1) {
    double sum = 0;
    int n = 0;
    for (int i = 0; i < K; ++i)
      if (r.t[i] >= t0 && r.t[i] < t1 && !std::isnan(v[i])) sum += v[i], ++n;
    return n ? sum / n : std::nan("");
  };
  const double seen0 = mean_in(r.landmarks_seen, 0, 0.1 * T), seen1 = mean_in(r.landmarks_seen, 0.85 * T, T);
  const double mid = mean_in(r.landmarks_seen, 0.4 * T, 0.5 * T);
  const double alt0 = mean_in(r.altimeter_range, 0, 0.1 * T), alt1 = mean_in(r.altimeter_range, 0.85 * T, T);
  double track = 0, nav = 0;
  for (int i = 0; i < K; ++i)
    track = std::max(track, r.track_dist[i]), nav = std::max(nav, r.r_err_N[i].norm());
  const Vec3<double> rB =
      dynamics::rotation_NB<double>(est.c.spin_rate, r.t[K - 1]).transpose() * a.truth().r;
  const double end_err = (rB - d.end_point()).norm();
  std::printf(
      "optical descent %.0f s (%.3f s wall, peak rate %.2f m/s): landmarks seen %.1f -> %.1f -> %.1f, "
      "altimeter %.1f -> %.1f m; max tracking distance %.3f m, max navigation error %.3f m, end point %.3f "
      "m\n",
      T, a.wall_seconds(), d.peak_rate(), seen0, mid, seen1, alt0, alt1, track, nav, end_err);
  EXPECT_NEAR(alt0, 1000, 15);
  EXPECT_NEAR(alt1, 250, 15);
  EXPECT_GT(seen0, 4 * seen1);
  EXPECT_GT(seen0, mid);
  EXPECT_GT(mid, seen1);
  EXPECT_GE(seen1, 2);  // still navigating on landmarks at the bottom
  EXPECT_LT(track, 1.0);
  EXPECT_LT(end_err, 0.5);
  for (int i = 0; i < K; ++i) ASSERT_NE(r.status[i], Status::rejected) << r.t[i];
}

}  // namespace
