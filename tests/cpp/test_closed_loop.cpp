// The closed loop: determinism, no allocation in advance(), consistency of the filter in the loop,
// convergence with perfect navigation, collision handling, faults.
#include <gtest/gtest.h>

#include <cmath>

#include "test_alloc_counter.hpp"
#include "tse3gnc/dynamics/gravity/model.hpp"
#include "tse3gnc/sim/closed_loop.hpp"

namespace {

using namespace tse3gnc;
using Field = gravity::Model<double>;
using Loop = sim::ClosedLoop<Field>;
using Vec12 = filter::Vec12<double>;
constexpr double kDeg = M_PI / 180.0;

Vec12 sig(double th, double r, double w, double v) {
  Vec12 s;
  s << Vec3<double>::Constant(th), Vec3<double>::Constant(r), Vec3<double>::Constant(w),
      Vec3<double>::Constant(v);
  return s;
}

/// Table 2 (Bennu), docs/design.md section 9 values; the hover point on the start's side (the paper's path
/// crosses the body).
sim::ClosedLoopConfig<Field> bennu(double duration, bool clear_path = true) {
  sim::ClosedLoopConfig<Field> c;
  c.body.mass = 60.0;
  c.body.J = Vec3<double>(4.97, 6.16, 8.37).asDiagonal();
  c.truth_body = c.body;
  c.field = gravity::Degree2<double>(5.2, -0.0279809, 0.0051688, 282.5);
  c.truth_field = c.field;
  c.spin_rate = 2 * M_PI / (4.296 * 3600);
  c.surface_semi_axes = Vec3<double>(282.5, 267.5, 254.0);
  c.x0.R = so3::exp<double>(Vec3<double>(-30, -25, 18) * kDeg);
  c.x0.r = Vec3<double>(1600, -1300, -1000);
  c.x0.v = c.x0.R.transpose() * (std::sqrt(5.2 / c.x0.r.norm()) * Vec3<double>(0.3, 1, 0.1));
  c.x0.omega = Vec3<double>(115, 60, 96) * kDeg;
  c.duration = duration;
  c.R_sigma = sig(28.65 * kDeg, 100, 11.5 * kDeg, 200);
  c.P0_sigma = c.R_sigma;
  c.Q_sigma = sig(0.0572 * kDeg, 1, 0.573 * kDeg, 10);
  guidance::Hover<double> h;
  h.point = clear_path ? Vec3<double>(1500, -1000, 500) : Vec3<double>(-1500, 1000, 500);
  h.spin_rate = c.spin_rate;
  h.attitude = so3::exp<double>(Vec3<double>(30, 20, 10) * kDeg);
  c.guidance = h;
  c.gains.kappa = 0.001;
  c.gains.k11 = 0.2;
  c.gains.k12 = 1.0;
  c.gains.k21 = 1.0;
  c.gains.k22 = 0.1;
  c.seed = 7;
  return c;
}

double pos_err(const Loop& l, int i) {
  const auto& r = l.record();
  double e = 0;
  for (int a = 0; a < 3; ++a) e += std::pow(r.true_state[18 * i + 9 + a] - r.ref[15 * i + 9 + a], 2);
  return std::sqrt(e);
}

TEST(ClosedLoop, DeterministicForASeedAndDifferentAcrossSeeds) {
  auto c = bennu(5.0);
  Loop a(c), b(c);
  a.advance(1000);
  b.advance(1000);
  ASSERT_EQ(a.samples(), 51);
  EXPECT_EQ(a.record().est_state, b.record().est_state);
  EXPECT_EQ(a.record().meas, b.record().meas);
  c.seed = 8;
  Loop d(c);
  d.advance(1000);
  EXPECT_NE(a.record().meas, d.record().meas);
  // Chunked advancing gives the same record as one call.
  Loop e(bennu(5.0));
  while (!e.done()) e.advance(7);
  EXPECT_EQ(a.record().est_state, e.record().est_state);
}

TEST(ClosedLoop, AdvanceDoesNotAllocate) {
  Loop l(bennu(20.0));
  l.advance(1);  // the first call records t = 0 too
  const long before = tse3gnc_test::allocations();
  l.advance(100);
  EXPECT_EQ(tse3gnc_test::allocations() - before, 0);
}

TEST(ClosedLoop, PerfectNavigationConvergesWithinPaperTimes) {
  auto c = bennu(150.0);
  c.nav = sim::Nav::truth;
  Loop l(c);
  l.advance(l.steps_total());
  ASSERT_EQ(l.termination(), sim::Termination::completed);
  EXPECT_FALSE(l.collided());
  const double e0 = pos_err(l, 0);
  // The last time the error is above 1 % of the initial distance.
  int last = -1;
  for (int i = 0; i < l.samples(); ++i)
    if (pos_err(l, i) > 0.01 * e0) last = i;
  ASSERT_LT(last, l.samples() - 1);
  EXPECT_LT(l.record().t[last + 1], 60.0);
  EXPECT_LT(pos_err(l, l.samples() - 1), 0.01);  // the paper's law leaves a ~3 mm offset (no compensation)
}

TEST(ClosedLoop, FilterInTheLoopIsConsistent) {
  Loop l(bennu(120.0));
  l.advance(l.steps_total());
  const auto& r = l.record();
  double nis = 0, inside = 0, n = 0, tot = 0;
  for (int i = 0; i < l.samples(); ++i) {
    if (std::isfinite(r.nis[i])) {
      nis += r.nis[i];
      ++n;
    }
    if (r.t[i] < 20) continue;
    for (int k = 0; k < 12; ++k) {
      inside += std::abs(r.err[12 * i + k]) <= 3 * r.sigma[12 * i + k];
      ++tot;
    }
  }
  // 1200 updates of a 12-dof NIS: the mean's standard deviation is sqrt(24/1200) = 0.14.
  EXPECT_NEAR(nis / n, 12.0, 1.0);
  EXPECT_GT(inside / tot, 0.98);
}

TEST(ClosedLoop, CollisionStopsOrIsFlagged) {
  auto c = bennu(60.0, /*clear_path=*/false);  // Table 2 as printed: the path crosses Bennu
  c.nav = sim::Nav::truth;
  c.stop_on_collision = true;
  Loop stop(c);
  stop.advance(stop.steps_total());
  EXPECT_EQ(stop.termination(), sim::Termination::collision);
  EXPECT_TRUE(stop.collided());
  EXPECT_LT(stop.record().t[stop.samples() - 1], 15.0);
  c.stop_on_collision = false;
  Loop flag(c);
  flag.advance(flag.steps_total());
  EXPECT_EQ(flag.termination(), sim::Termination::completed);
  EXPECT_TRUE(flag.collided());
  double min_level = 1e9;
  for (int i = 0; i < flag.samples(); ++i) min_level = std::min(min_level, flag.record().level[i]);
  EXPECT_LT(min_level, 1.0);
}

TEST(ClosedLoop, DropoutsAndGatedOutliersKeepTheFilterConsistent) {
  auto c = bennu(60.0);
  c.faults.dropout_probability = 0.1;
  c.faults.outlier_probability = 0.01;
  c.gate_probability = 0.9999;
  Loop l(c);
  l.advance(l.steps_total());
  const auto& r = l.record();
  int dropped = 0, gated = 0;
  double inside = 0, tot = 0;
  for (int i = 0; i < l.samples(); ++i) {
    dropped += r.meas_ok[i] == 0.0;
    gated += static_cast<Status>(static_cast<int>(r.status[i])) == Status::gated;
    if (r.t[i] < 20) continue;
    for (int k = 0; k < 12; ++k) {
      inside += std::abs(r.err[12 * i + k]) <= 3 * r.sigma[12 * i + k];
      ++tot;
    }
  }
  EXPECT_GT(dropped, 30);
  EXPECT_LT(dropped, 90);
  EXPECT_GE(gated, 1);
  EXPECT_GT(inside / tot, 0.97);
}

TEST(ClosedLoop, BadConfigEndsAtOnce) {
  auto c = bennu(10.0);
  c.truth_dt = 0.03;  // 0.1 / 0.03 is not whole
  Loop l(c);
  EXPECT_TRUE(l.done());
  EXPECT_EQ(l.termination(), sim::Termination::bad_config);
  EXPECT_EQ(l.advance(10), 0);
}

}  // namespace

namespace {

TEST(ClosedLoop, StuckSensorIsRejectedAndGateLockOutRecovers) {
  auto c = bennu(250.0);
  c.faults.stuck_start = 100.0;
  c.faults.stuck_duration = 20.0;
  c.gate_probability = 0.9999;
  Loop healthy(c);  // stale outputs are detected and not used
  healthy.advance(healthy.steps_total());
  EXPECT_EQ(healthy.stale_rejected(), 200);
  c.reject_stale = false;  // the stuck sensor is believed; the gate then locks the estimate out
  Loop locked(c);
  locked.advance(locked.steps_total());
  EXPECT_GE(locked.gate_recoveries(), 1);
  for (const Loop* l : {&healthy, &locked}) {
    const auto& r = l->record();
    double inside = 0, tot = 0;
    for (int i = l->samples() - 500; i < l->samples(); ++i)  // the last 50 s, well after the fault
      for (int k = 0; k < 12; ++k) {
        inside += std::abs(r.err[12 * i + k]) <= 3 * r.sigma[12 * i + k];
        ++tot;
      }
    EXPECT_GT(inside / tot, 0.97);
    EXPECT_LT(pos_err(*l, l->samples() - 1), 500.0);
  }
}

}  // namespace
