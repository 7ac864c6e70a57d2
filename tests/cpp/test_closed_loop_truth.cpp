// Closed-loop tests with perfect knowledge of the state: truth by the LGVI at 0.01 s in the degree-2 field of
// the spinning body, guidance and control at 10 Hz with the wrench held between control instants
// (docs/design.md sections 4, 7, 9; the paper's Tables 1 and 2 corrected to SI). Measured figures are printed
// as "MEASURED ..." lines.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <vector>

#include "test_random.hpp"
#include "test_scale.hpp"
#include "tse3gnc/control/tracking.hpp"
#include "tse3gnc/dynamics/gravity/degree2.hpp"
#include "tse3gnc/dynamics/lgvi.hpp"
#include "tse3gnc/dynamics/wrench.hpp"
#include "tse3gnc/guidance/attitude.hpp"
#include "tse3gnc/guidance/hover.hpp"
#include "tse3gnc/guidance/orbit.hpp"
#include "tse3gnc/lie/so3.hpp"

using namespace tse3gnc;
using control::TrackingController;
using control::TrackingGains;
using control::TrackingOptions;
using control::TranslationFrame;
using V3 = Vec3<double>;
using M3 = Mat3<double>;

namespace {

constexpr double kDeg = M_PI / 180;

RigidBody<double> spacecraft() {
  RigidBody<double> b;
  b.mass = 60.0;
  b.J = V3(4.97, 6.16, 8.37).asDiagonal();
  return b;
}

TrackingGains<double> gains(double kappa, double k11, double k12, double k21, double k22) {
  TrackingGains<double> g;
  g.kappa = kappa;
  g.k11 = k11;
  g.k12 = k12;
  g.k21 = k21;
  g.k22 = k22;
  g.a1 = 1.2;
  g.a2 = 1.1;
  g.a3 = 1.0;
  return g;
}

// The degree-2 series continued inside its Brillouin sphere (valid only outside it): Table 2's straight-line
// approach from r0 to the body-fixed target passes within ~200 m of Bennu's centre, inside the sphere (and
// inside the ellipsoid itself: the spacecraft would hit the surface). The paper's loop and the independent
// model fly through; to measure the same loop we do too, and record how deep the path goes (Result::min_r,
// Result::in_ellipsoid).
struct Degree2Through : gravity::Degree2<double> {
  using gravity::Degree2<double>::Degree2;
  bool inside(const V3& x_B) const noexcept { return x_B.squaredNorm() < 1.0; }
};

// ---- Bennu (Table 2, docs/design.md section 9) ----
struct Bennu {
  Degree2Through field{5.2, -0.0279809, 0.0051688, 282.5};
  double spin = 2 * M_PI / (4.296 * 3600);
  TrackingGains<double> g = gains(0.001, 0.2, 1.0, 1.0, 0.1);
  guidance::Hover<double> hover{V3(-1500, 1000, 500), guidance::PointFrame::body, spin,
                                guidance::rotation_from_rotvec<double>(V3(30, 20, 10) * kDeg)};
  State<double> x0() const {
    State<double> x;
    x.r = V3(1600, -1300, -1000);
    x.R = guidance::rotation_from_rotvec<double>(V3(-30, -25, 18) * kDeg);
    const V3 vN = std::sqrt(field.mu() / x.r.norm()) * V3(0.3, 1, 0.1);  // inertial, converted to S
    x.v = x.R.transpose() * vN;
    x.omega = V3(115, 60, 96) * kDeg;
    return x;
  }
};

// ---- Pan (Table 1) ----
struct Pan {
  gravity::Degree2<double> field{3.793e5, -0.110198, 0.0083407, 17.2e3};
  double spin = 1.2643e-4;
  TrackingGains<double> g = gains(0.002, 0.2, 0.1, 1.0, 0.01);
  guidance::KeplerElements<double> el{70.7e3, 1e-3, 25 * kDeg, 0.0, 0.0, 0.0};
  M3 R_ref = guidance::rotation_from_rotvec<double>(V3(12, 5, 9) * kDeg);
  State<double> x0() const {
    State<double> x;
    x.r = V3(65e3, 10e3, 15e3);
    x.R = guidance::rotation_from_rotvec<double>(V3(90, 90, -90) * kDeg);
    const V3 vN = std::sqrt(field.mu() / x.r.norm()) * V3(0.4, 1, 0);
    x.v = x.R.transpose() * vN;
    x.omega = V3(15, 3, 9) * kDeg;
    return x;
  }
};

struct Result {
  bool ok = true;                             // every truth step returned Status::ok
  double t_pos_first = -1, t_att_first = -1;  // first time the error is below the threshold
  double t_pos = -1, t_att = -1;  // time after which it stays below (last crossing), -1 if it ends above
  double peak_F = 0, peak_M = 0;
  double max_pos_after = 0, max_att_after = 0;  // after t_check
  double pos_end = 0, att_end = 0;
  std::vector<double> V;    // Lyapunov function at the control instants
  double min_r = 1e300;     // closest approach to the body's centre, m
  double in_ellipsoid = 0;  // time spent inside Bennu's ellipsoid (282.5, 267.5, 254 m), s
};

bool inside_bennu(const V3& r_B) {
  return std::pow(r_B(0) / 282.5, 2) + std::pow(r_B(1) / 267.5, 2) + std::pow(r_B(2) / 254.0, 2) < 1;
}

// One closed loop. pos_err(t, x, ref) gives the position error; truth_dt(t) the truth step.
template <class Guidance, class Field, class PosErr>
Result run(
    const TrackingController<double>& ctl, const Guidance& guid, const Field& field, double spin,
    State<double> x, double t_end, double pos_thr, double att_thr, double t_check, const PosErr& pos_err,
    const std::function<double(double)>& truth_dt = [](double) { return 0.01; }, double control_period = 0.1,
    bool keep_V = false) {
  Result res;
  double t = 0;
  bool pos_below = false, att_below = false;
  while (t < t_end - 1e-9) {
    const Reference<double> ref = guid.reference(t, x);
    const Vec6<double> gw = dynamics::gravity_wrench_at<double>(field, ctl.body(), spin, t, x);
    const Vec6<double> u = ctl.wrench(x, ref, gw);
    const auto er = ctl.errors(x, ref);
    const double pe = pos_err(t, x, ref), ae = er.attitude_error;
    if (keep_V) res.V.push_back(ctl.lyapunov(er));
    if (pe <= pos_thr && !pos_below) {
      pos_below = true;
      res.t_pos = t;
      if (res.t_pos_first < 0) res.t_pos_first = t;
    } else if (pe > pos_thr) {
      pos_below = false;
    }
    if (ae <= att_thr && !att_below) {
      att_below = true;
      res.t_att = t;
      if (res.t_att_first < 0) res.t_att_first = t;
    } else if (ae > att_thr) {
      att_below = false;
    }
    if (t >= t_check) {
      res.max_pos_after = std::max(res.max_pos_after, pe);
      res.max_att_after = std::max(res.max_att_after, ae);
    }
    res.peak_F = std::max(res.peak_F, u.tail<3>().norm());
    res.peak_M = std::max(res.peak_M, u.head<3>().norm());
    res.pos_end = pe;
    res.att_end = ae;
    const double t_next = t + control_period;
    while (t < t_next - 1e-9) {
      const double h = std::min(truth_dt(t), t_next - t);
      const Status st = dynamics::lgvi_step<double>(ctl.body(), field, spin, t, u, h, x);
      if (st != Status::ok) {
        std::printf("truth step failed at t = %.3f: %s\n", t, to_string(st));
        res.ok = false;
        return res;
      }
      t += h;
      res.min_r = std::min(res.min_r, x.r.norm());
      if (inside_bennu(dynamics::rotation_NB(spin, t).transpose() * x.r)) res.in_ellipsoid += h;
    }
  }
  if (!pos_below) res.t_pos = -1;
  if (!att_below) res.t_att = -1;
  return res;
}

double hover_err(double, const State<double>& x, const Reference<double>& ref) {
  return (x.r - ref.r).norm();
}

}  // namespace

// ---------------------------------------------------------------------------------------------------------
// Bennu hover, Table 2 (perfect state knowledge): 1 % of the initial 4.1 km and 1 deg, and staying there.
TEST(ClosedLoopTruth, BennuHoverConvergesAndStays) {
  Bennu bn;
  const State<double> x0 = bn.x0();
  const double d0 = (x0.r - bn.hover.reference(0.0, x0).r).norm();
  std::printf("MEASURED bennu initial distance %.1f m, |omega0| %.3f rad/s\n", d0, x0.omega.norm());
  EXPECT_NEAR(d0, 4141, 5);
  const double thr = 0.01 * d0, athr = 1 * kDeg;
  for (TranslationFrame frame :
       {TranslationFrame::inertial, TranslationFrame::literal, TranslationFrame::body}) {
    TrackingOptions<double> opt;
    opt.frame = frame;
    TrackingController<double> ctl(spacecraft(), bn.g, opt);
    const Result r = run(ctl, bn.hover, bn.field, bn.spin, x0, 1200.0, thr, athr, 300.0, hover_err);
    const char* name[] = {"inertial", "literal", "body"};
    std::printf(
        "MEASURED bennu hover %-8s: 1%% reached %.1f s (settled %.1f s), 1 deg reached %.1f s (settled %.1f "
        "s), "
        "peak |F| %.4g N, peak |M| %.4g N m, max error after 300 s %.3g m / %.3g deg, at 1200 s %.3g m / "
        "%.3g "
        "deg; closest approach %.1f m, %.2f s inside the ellipsoid\n",
        name[int(frame)], r.t_pos_first, r.t_pos, r.t_att_first, r.t_att, r.peak_F, r.peak_M, r.max_pos_after,
        r.max_att_after / kDeg, r.pos_end, r.att_end / kDeg, r.min_r, r.in_ellipsoid);
    ASSERT_TRUE(r.ok);
    EXPECT_GT(r.t_pos, 0.0) << name[int(frame)];
    EXPECT_GT(r.t_att, 0.0) << name[int(frame)];
    EXPECT_LT(r.t_pos, 300.0) << name[int(frame)];
    EXPECT_LT(r.t_att, 300.0) << name[int(frame)];
    EXPECT_LT(r.max_pos_after, thr);
    EXPECT_LT(r.max_att_after, athr);
  }
}

// Gravity compensation and feed-forward remove the small steady offset the paper's law keeps over the
// spinning body (the centripetal acceleration of the body-fixed point and the gravity, held by the position
// gains).
TEST(ClosedLoopTruth, BennuHoverCompensationRemovesTheOffset) {
  Bennu bn;
  const State<double> x0 = bn.x0();
  double end_err[2];
  for (int c = 0; c < 2; ++c) {
    TrackingOptions<double> opt;
    opt.gravity_compensation = opt.feedforward = (c == 1);
    TrackingController<double> ctl(spacecraft(), bn.g, opt);
    const Result r = run(ctl, bn.hover, bn.field, bn.spin, x0, 600.0, 41.4, kDeg, 400.0, hover_err);
    ASSERT_TRUE(r.ok);
    end_err[c] = r.max_pos_after;
    std::printf(
        "MEASURED bennu hover inertial %s: max position error over 400-600 s %.3g m, attitude %.3g deg\n",
        c ? "compensated+feedforward" : "paper law (none)", r.max_pos_after, r.max_att_after / kDeg);
  }
  // the paper's law: offset ~ (centripetal + gravity) / (k12 k22 + kappa) ~ 3e-3 m; compensated: far below
  EXPECT_GT(end_err[0], 1e-4);
  EXPECT_LT(end_err[1], 0.01 * end_err[0]);
}

// The backstepping design's Lyapunov function decreases along the closed loop (truth and control both at
// 1 ms, so the loop is nearly continuous; gravity compensated and feed-forward on, for which the design
// promises V_dot < 0 exactly).
TEST(ClosedLoopTruth, LyapunovDecreases) {
  Bennu bn;
  for (TranslationFrame frame : {TranslationFrame::inertial, TranslationFrame::body}) {
    TrackingOptions<double> opt;
    opt.frame = frame;
    opt.gravity_compensation = opt.feedforward = true;
    TrackingController<double> ctl(spacecraft(), bn.g, opt);
    const Result r = run(
        ctl, bn.hover, bn.field, bn.spin, bn.x0(), 60.0, 1.0, 1.0, 0.0, hover_err,
        [](double) { return 1e-3; }, 1e-3, true);
    ASSERT_TRUE(r.ok);
    int increases = 0;
    double worst = 0;
    for (size_t k = 1; k < r.V.size(); ++k) {
      const double dv = r.V[k] - r.V[k - 1];
      if (dv > 1e-12 * r.V[k - 1]) {
        ++increases;
        worst = std::max(worst, dv / r.V[k - 1]);
      }
    }
    std::printf(
        "MEASURED lyapunov (frame %d): V(0) = %.4g, V(60 s) = %.4g, %d increases in %zu steps (worst %.2g "
        "rel)\n",
        int(frame), r.V.front(), r.V.back(), increases, r.V.size() - 1, worst);
    EXPECT_EQ(increases, 0);
    EXPECT_LT(r.V.back(), 1e-3 * r.V.front());
  }
  // The paper's law (no compensation) decreases V too, down to the level of the uncompensated disturbance.
  TrackingController<double> ctl(spacecraft(), bn.g);
  const Result r = run(
      ctl, bn.hover, bn.field, bn.spin, bn.x0(), 60.0, 1.0, 1.0, 0.0, hover_err, [](double) { return 1e-3; },
      1e-3, true);
  int increases = 0;
  for (size_t k = 1; k < r.V.size(); ++k)
    if (r.V[k] > r.V[k - 1] && r.V[k - 1] > 1e-6) ++increases;
  std::printf("MEASURED lyapunov paper law: V(0) = %.4g, V(60 s) = %.4g, %d increases while V > 1e-6\n",
              r.V.front(), r.V.back(), increases);
  EXPECT_EQ(increases, 0);
}

// Almost-global convergence: 100 random initial attitudes (25 of them at 179 deg from the reference) and
// rates. Below full scale (TSE3GNC_TEST_SCALE) the same initial states are drawn and an evenly spaced subset
// is flown, always including the three at rest next to the saddles.
TEST(ClosedLoopTruth, AlmostGlobalFromRandomAttitudesAndRates) {
  Bennu bn;
  TrackingController<double> ctl(spacecraft(), bn.g);
  std::mt19937_64 rng(2024);
  std::normal_distribution<double> n01(0, 1);
  std::uniform_real_distribution<double> u01(0, 1);
  std::vector<double> t_att, t_pos;
  int failures = 0;
  const int stride = static_cast<int>(100 / tse3gnc_test::scaled("evenly spaced initial states", 100, 10));
  for (int k = 0; k < 100; ++k) {
    State<double> x = bn.x0();
    const V3 axis = tse3gnc_test::draw<3>(n01, rng).normalized();
    if (k < 25) {
      // 179 deg from the reference attitude, about random axes, the first three about its principal axes
      // (next to the Morse function's saddles)
      const V3 ax = k < 3 ? V3::Unit(k) : axis;
      x.R = bn.hover.attitude * so3::exp<double>(179 * kDeg * ax);
    } else {
      const Eigen::Vector4d c = tse3gnc_test::draw<4>(n01, rng);
      const Eigen::Quaterniond q(c(0), c(1), c(2), c(3));  // uniform on SO(3)
      x.R = q.normalized().toRotationMatrix();
    }
    const V3 dir = tse3gnc_test::draw<3>(n01, rng).normalized();
    x.omega = 3.0 * std::cbrt(u01(rng)) * dir;  // |omega| <= 3 rad/s
    if (k < 3) x.omega.setZero();               // at rest next to a saddle: the slowest case
    x.v = x.R.transpose() * (bn.x0().R * bn.x0().v);
    if (k >= 3 && k % stride != 0) continue;
    const Result r = run(ctl, bn.hover, bn.field, bn.spin, x, 300.0, 41.4, kDeg, 200.0, hover_err);
    const bool ok = r.ok && r.t_att > 0 && r.t_pos > 0 && r.max_att_after < kDeg && r.max_pos_after < 41.4;
    if (!ok) ++failures;
    t_att.push_back(r.t_att);
    t_pos.push_back(r.t_pos);
    EXPECT_TRUE(ok) << "run " << k << " angle0 " << so3::angle_between<double>(bn.hover.attitude, x.R) / kDeg;
  }
  std::sort(t_att.begin(), t_att.end());
  std::sort(t_pos.begin(), t_pos.end());
  const size_t n = t_att.size();
  std::printf(
      "MEASURED almost-global: %d/%zu converged; 1 deg settle median %.1f s max %.1f s; 1%% settle median "
      "%.1f s max %.1f s\n",
      static_cast<int>(n) - failures, n, t_att[n / 2], t_att.back(), t_pos[n / 2], t_pos.back());
}

// Actuator limits: the commanded wrench never exceeds them, and the loop still converges, more slowly.
TEST(ClosedLoopTruth, BennuHoverWithActuatorLimits) {
  Bennu bn;
  for (auto sat : {control::Saturation::by_norm, control::Saturation::per_axis}) {
    TrackingOptions<double> opt;
    opt.max_force = 20.0;  // N (the unlimited law peaks at ~25 kN)
    opt.max_torque = 1.0;  // N m
    opt.saturation = sat;
    TrackingController<double> ctl(spacecraft(), bn.g, opt);
    const Result r = run(ctl, bn.hover, bn.field, bn.spin, bn.x0(), 2400.0, 41.4, kDeg, 1800.0, hover_err);
    const double lim_F = sat == control::Saturation::by_norm ? 20.0 : 20.0 * std::sqrt(3.0);
    const double lim_M = sat == control::Saturation::by_norm ? 1.0 : std::sqrt(3.0);
    std::printf(
        "MEASURED limits (%s, 20 N, 1 N m): 1%% settled %.1f s, 1 deg settled %.1f s, peak |F| %.4g N, "
        "peak |M| %.4g N m\n",
        sat == control::Saturation::by_norm ? "norm" : "per axis", r.t_pos, r.t_att, r.peak_F, r.peak_M);
    ASSERT_TRUE(r.ok);
    EXPECT_LE(r.peak_F, lim_F * (1 + 1e-12));
    EXPECT_LE(r.peak_M, lim_M * (1 + 1e-12));
    EXPECT_GT(r.t_pos, 47.0);  // slower than the unlimited loop
    EXPECT_GT(r.t_att, 0.0);
    EXPECT_LT(r.max_pos_after, 41.4);
    EXPECT_LT(r.max_att_after, kDeg);
  }
}

// Pan orbit, Table 1: onto the reference orbit (distance to its closest point) and on it for a whole orbit.
TEST(ClosedLoopTruth, PanOrbitConvergesAndStaysForAWholeOrbit) {
  Pan pan;
  const State<double> x0 = pan.x0();
  for (auto mode : {guidance::OrbitMode::continuous, guidance::OrbitMode::sampled}) {
    guidance::Orbit<double> orb(pan.field.mu(), pan.el, 3600, mode, pan.R_ref);
    const double d0 = orb.distance(x0.r);
    const double period = orb.period();
    std::printf("MEASURED pan initial distance to the orbit %.1f m, period %.0f s\n", d0, period);
    EXPECT_NEAR(d0, 10.1e3, 0.1e3);
    TrackingController<double> ctl(spacecraft(), pan.g);
    auto dist = [&](double, const State<double>& x, const Reference<double>&) { return orb.distance(x.r); };
    // truth at 0.01 s through the tumble, then 0.1 s (the control period) once the body is at rest; below
    // full scale (TSE3GNC_TEST_SCALE) a part of the orbit, at least one hour, is followed after 2000 s
    const double t_end = 2000.0 + tse3gnc_test::scaled_duration("orbit followed", period, 3600.0);
    const Result r = run(ctl, orb, pan.field, pan.spin, x0, t_end, 0.01 * d0, kDeg, 2000.0, dist,
                         [](double t) { return t < 2000.0 ? 0.01 : 0.1; });
    const char* name = mode == guidance::OrbitMode::continuous ? "continuous" : "sampled";
    std::printf(
        "MEASURED pan orbit %-10s: 1%% reached %.1f s (settled %.1f s), 1 deg reached %.1f s (settled %.1f "
        "s), peak "
        "|F| %.4g N, peak |M| %.4g N m, max distance to the orbit over the following orbit %.3g m, max "
        "attitude "
        "error %.3g deg\n",
        name, r.t_pos_first, r.t_pos, r.t_att_first, r.t_att, r.peak_F, r.peak_M, r.max_pos_after,
        r.max_att_after / kDeg);
    ASSERT_TRUE(r.ok);
    EXPECT_GT(r.t_pos, 0.0);
    EXPECT_LT(r.t_pos, 2000.0);
    EXPECT_LT(r.t_att, 2000.0);
    EXPECT_LT(r.max_pos_after, 0.01 * d0);
    EXPECT_LT(r.max_att_after, kDeg);
  }
}
