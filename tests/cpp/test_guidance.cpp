// Guidance: attitude references, hover references, the descent and the Keplerian orbit reference
// (docs/design.md section 7).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "test_random.hpp"
#include "tse3gnc/guidance/attitude.hpp"
#include "tse3gnc/guidance/descent.hpp"
#include "tse3gnc/guidance/hover.hpp"
#include "tse3gnc/guidance/orbit.hpp"
#include "tse3gnc/lie/so3.hpp"

using namespace tse3gnc;
using namespace tse3gnc::guidance;
using V3 = Vec3<double>;
using M3 = Mat3<double>;

namespace {
std::mt19937_64 rng(7);
V3 rand_vec(double s) {
  std::normal_distribution<double> n(0, 1);
  return s * tse3gnc_test::draw<3>(n, rng);
}
M3 Rx(double a) {
  return so3::exp<double>(a * V3::UnitX());
}
M3 Ry(double a) {
  return so3::exp<double>(a * V3::UnitY());
}
M3 Rz(double a) {
  return so3::exp<double>(a * V3::UnitZ());
}
M3 elementary(char c, double a) {
  return c == 'x' || c == 'X' ? Rx(a) : c == 'y' || c == 'Y' ? Ry(a) : Rz(a);
}
}  // namespace

TEST(Attitude, RotvecIsExp) {
  const V3 th(0.3, -0.5, 0.2);
  const M3 R = rotation_from_rotvec<double>(th);
  // the axis is fixed and the angle is |th|
  EXPECT_LT((R * th - th).norm(), 1e-15);
  EXPECT_NEAR(std::acos((R.trace() - 1) / 2), th.norm(), 1e-14);
}

TEST(Attitude, EulerSequences) {
  const V3 ang(0.4, -0.7, 1.1);
  // Written out by hand: extrinsic xyz = Rz Ry Rx, intrinsic XYZ = Rx Ry Rz.
  EXPECT_LT((rotation_from_euler<double>(ang, "xyz") - Rz(ang(2)) * Ry(ang(1)) * Rx(ang(0))).norm(), 1e-15);
  EXPECT_LT((rotation_from_euler<double>(ang, "XYZ") - Rx(ang(0)) * Ry(ang(1)) * Rz(ang(2))).norm(), 1e-15);
  EXPECT_LT((rotation_from_euler<double>(ang, "ZXZ") - Rz(ang(0)) * Rx(ang(1)) * Rz(ang(2))).norm(), 1e-15);
  const char* seqs[] = {"xyz", "xzy", "yxz", "yzx", "zxy", "zyx", "xyx", "xzx", "yxy", "yzy", "zxz", "zyz"};
  for (const char* s : seqs) {
    // intrinsic with the reversed sequence and reversed angles is the same rotation as extrinsic
    char up[4] = {char(s[2] - 32), char(s[1] - 32), char(s[0] - 32), 0};
    const V3 rev(ang(2), ang(1), ang(0));
    EXPECT_LT((rotation_from_euler<double>(ang, s) - rotation_from_euler<double>(rev, up)).norm(), 1e-14)
        << s;
    EXPECT_LT((rotation_from_euler<double>(ang, s) -
               elementary(s[2], ang(2)) * elementary(s[1], ang(1)) * elementary(s[0], ang(0)))
                  .norm(),
              1e-15)
        << s;
  }
  for (const char* bad : {"xxy", "xy", "xyzx", "abc", "xYz", ""}) {
    EXPECT_FALSE(euler_sequence_valid(bad)) << bad;
    EXPECT_TRUE(rotation_from_euler<double>(ang, bad).hasNaN()) << bad;
  }
  EXPECT_FALSE(euler_sequence_valid(nullptr));
}

TEST(Hover, BodyFixedPointMovesWithTheSpin) {
  const double w = 2 * M_PI / (4.296 * 3600);
  Hover<double> h{V3(-1500, 1000, 500), PointFrame::body, w, rotation_from_rotvec<double>(V3(0.1, 0.2, 0.3))};
  State<double> x;
  const auto r0 = h.reference(0.0, x);
  EXPECT_LT((r0.r - h.point).norm(), 1e-12);
  for (double t : {0.0, 100.0, 5000.0, 15466.0}) {
    const auto ref = h.reference(t, x);
    // r = R_NB(t) p_B
    EXPECT_LT((ref.r - Rz(w * t) * h.point).norm(), 1e-9);
    const double dt = 1e-2;
    const V3 v_fd = (h.reference(t + dt, x).r - h.reference(t - dt, x).r) / (2 * dt);
    const V3 a_fd = (h.reference(t + dt, x).v - h.reference(t - dt, x).v) / (2 * dt);
    EXPECT_LT((v_fd - ref.v).norm(), 1e-9);
    EXPECT_LT((a_fd - ref.a).norm(), 1e-11);
    EXPECT_LT((ref.R - h.attitude).norm(), 0.0 + 1e-300);
    EXPECT_EQ(ref.omega.norm(), 0.0);
  }
  // a full spin brings it back
  EXPECT_LT((h.reference(2 * M_PI / w, x).r - h.point).norm(), 1e-8);
}

TEST(Hover, InertialPointIsStatic) {
  Hover<double> h{V3(1, 2, 3), PointFrame::inertial, 0.5, M3::Identity()};
  const auto ref = h.reference(123.0, State<double>());
  EXPECT_EQ(ref.r, h.point);
  EXPECT_EQ(ref.v.norm() + ref.a.norm(), 0.0);
}

TEST(Descent, ProfileDerivativesAndEndpoints) {
  const double w = 2 * M_PI / (4.296 * 3600);
  Descent<double> d;
  d.point = V3(1100, 440, 330);
  d.distance = 750;
  d.start_time = 20;
  d.duration = 300;
  d.spin_rate = w;
  d.attitude = rotation_from_rotvec<double>(V3(0.1, -0.2, 0.3));
  ASSERT_TRUE(d.valid());
  const State<double> x;
  const V3 u = d.point.normalized();
  // Before the start: the hover at the point (Hover's reference, attitude turning with B); after the end:
  // the hover at the end point, |point| - distance from the centre on the same radial line.
  const Hover<double> h0{d.point, PointFrame::body, w, d.attitude},
      h1{d.end_point(), PointFrame::body, w, d.attitude};
  for (double t : {0.0, 10.0, 20.0}) {
    const auto a = d.reference(t, x), b = h0.reference(t, x);
    EXPECT_LT((a.r - b.r).norm() + (a.v - b.v).norm() + (a.a - b.a).norm(), 1e-9) << t;
  }
  for (double t : {320.0, 400.0}) {
    const auto a = d.reference(t, x), b = h1.reference(t, x);
    EXPECT_LT((a.r - b.r).norm() + (a.v - b.v).norm() + (a.a - b.a).norm(), 1e-9) << t;
  }
  EXPECT_NEAR(d.end_point().norm(), d.point.norm() - 750, 1e-9);
  EXPECT_LT((d.end_point().normalized() - u).norm(), 1e-15);
  // v and a against central differences of r and v; the radial rate in B peaks at 15/8 distance/duration.
  double peak = 0;
  for (double t = 0; t <= 340; t += 1.7) {
    const auto ref = d.reference(t, x);
    const double dt = 1e-3;
    const auto p = d.reference(t + dt, x), m = d.reference(t - dt, x);
    EXPECT_LT(((p.r - m.r) / (2 * dt) - ref.v).norm(), 1e-6) << t;
    EXPECT_LT(((p.v - m.v) / (2 * dt) - ref.a).norm(), 1e-8) << t;
    // The attitude turns with B: R_ref = R_NB R_0, R_ref' = R_ref omega^ (omega in S_ref), omega_dot = 0.
    EXPECT_LT((ref.R - Rz(w * t) * d.attitude).norm(), 1e-12);
    EXPECT_LT(((p.R - m.R) / (2 * dt) - ref.R * so3::hat<double>(ref.omega)).norm(), 1e-12) << t;
    EXPECT_EQ(ref.omega_dot.norm(), 0.0);
    // Radial in B: the B-frame velocity is along -u.
    Vec3<double> pb, dpb, ddpb;
    d.profile(t, pb, dpb, ddpb);
    EXPECT_LT((dpb + dpb.norm() * u).norm(), 1e-12);
    peak = std::max(peak, dpb.norm());
  }
  EXPECT_NEAR(peak, d.peak_rate(), 1e-3 * d.peak_rate());
  EXPECT_NEAR(d.peak_rate(), 15.0 / 8 * 750 / 300, 1e-12);
  // The inertial attitude option keeps Hover's constant attitude.
  d.attitude_frame = PointFrame::inertial;
  EXPECT_EQ(d.reference(100, x).R, d.attitude);
  EXPECT_EQ(d.reference(100, x).omega.norm(), 0.0);
  // Invalid descents.
  Descent<double> bad = d;
  bad.distance = d.point.norm();
  EXPECT_FALSE(bad.valid());
  bad = d;
  bad.duration = 0;
  EXPECT_FALSE(bad.valid());
  bad = d;
  bad.point.setZero();
  EXPECT_FALSE(bad.valid());
}

namespace {
KeplerElements<double> pan_elements() {
  KeplerElements<double> el;
  el.a = 70.7e3;
  el.e = 1e-3;
  el.i = 25 * M_PI / 180;
  return el;
}
constexpr double kMuPan = 3.793e5;
}  // namespace

TEST(Orbit, KeplerInvariants) {
  for (double e : {0.0, 1e-3, 0.3, 0.7}) {
    KeplerElements<double> el{20e3, e, 0.4, 1.0, -0.7, 0.3};
    Orbit<double> orb(kMuPan, el, 360, OrbitMode::continuous);
    ASSERT_TRUE(orb.valid());
    const double h_expected = std::sqrt(kMuPan * el.a * (1 - e * e));
    const V3 h_dir(std::sin(el.i) * std::sin(el.raan), -std::sin(el.i) * std::cos(el.raan), std::cos(el.i));
    for (double E = 0; E < 6.3; E += 0.37) {
      const auto p = orb.point_at_eccentric(E);
      EXPECT_NEAR(p.r.norm(), el.a * (1 - e * std::cos(E)), 1e-8);
      EXPECT_NEAR(p.v.squaredNorm() / 2 - kMuPan / p.r.norm(), -kMuPan / (2 * el.a), 1e-12);  // vis-viva
      const V3 h = p.r.cross(p.v);
      EXPECT_NEAR(h.norm(), h_expected, 1e-6);
      EXPECT_LT((h.normalized() - h_dir).norm(), 1e-12);
    }
    // velocity is the time derivative of the Kepler motion, acceleration its second derivative
    for (double t : {0.0, 1000.0, 7777.0}) {
      const double dt = 1.0;
      const auto p = orb.state_at_time(t);
      const V3 v_fd = (orb.state_at_time(t + dt).r - orb.state_at_time(t - dt).r) / (2 * dt);
      const V3 a_fd = (orb.state_at_time(t + dt).v - orb.state_at_time(t - dt).v) / (2 * dt);
      EXPECT_LT((v_fd - p.v).norm(), 1e-6 * p.v.norm());
      EXPECT_LT((a_fd - p.a).norm(), 1e-5 * p.a.norm());
    }
    EXPECT_LT((orb.state_at_time(orb.period()).r - orb.state_at_time(0).r).norm(), 1e-6);
  }
}

TEST(Orbit, ContinuousClosestPointMatchesDenseSearch) {
  for (double e : {1e-3, 0.3, 0.6}) {
    KeplerElements<double> el{70.7e3, e, 0.4, 0.2, 1.3, 0.0};
    Orbit<double> orb(kMuPan, el, 3, OrbitMode::continuous);
    for (int k = 0; k < 40; ++k) {
      // points within 20 % of the orbit radius, in and out of plane
      const double E = 2 * M_PI * k / 40 + 0.01;
      const V3 r = orb.point_at_eccentric(E).r * (1 + 0.2 * std::sin(3.0 * k)) + rand_vec(3e3);
      const double Ec = orb.closest_eccentric(r);
      const double d = (orb.point_at_eccentric(Ec).r - r).norm();
      double best = 1e300;
      for (int j = 0; j < 200000; ++j)
        best = std::min(best, (orb.point_at_eccentric(2 * M_PI * j / 200000).r - r).norm());
      EXPECT_LE(d, best + 1e-6) << "e " << e << " k " << k;
      EXPECT_GE(d, best - 1e-2);  // the dense search is within ~1 cm of the true minimum here
    }
  }
}

TEST(Orbit, SampledReferenceIsTheClosestSample) {
  Orbit<double> orb(kMuPan, pan_elements(), 3600, OrbitMode::sampled);
  ASSERT_EQ(orb.samples(), 3600);
  const double spacing = 2 * M_PI * 70.7e3 / 3600;
  for (int k = 0; k < 50; ++k) {
    State<double> x;
    x.r = orb.point_at_eccentric(0.1234 * k).r + rand_vec(100);
    const auto ref = orb.reference(0.0, x);
    double best = 1e300;
    int bk = -1;
    for (int j = 0; j < orb.samples(); ++j) {
      const double d = (orb.sample(j).r - x.r).norm();
      if (d < best) best = d, bk = j;
    }
    EXPECT_EQ(ref.r, orb.sample(bk).r);
    EXPECT_EQ(ref.v, orb.sample(bk).v);
    // a point on the orbit is within half a spacing of a sample
    State<double> on;
    on.r = orb.point_at_eccentric(0.1234 * k).r;
    EXPECT_LE((orb.reference(0.0, on).r - on.r).norm(), 0.5 * spacing * 1.01);
  }
}

TEST(Orbit, WindowedSampleSearchEqualsBruteForce) {
  for (double e : {1e-3, 0.5}) {
    KeplerElements<double> el{70.7e3, e, 0.4, 0.2, 1.3, 0.0};
    Orbit<double> orb(kMuPan, el, 3600, OrbitMode::sampled);
    for (int k = 0; k < 300; ++k) {
      const V3 r = orb.point_at_eccentric(0.0211 * k).r * (1 + 0.15 * std::sin(1.7 * k)) + rand_vec(5e3);
      EXPECT_EQ(orb.closest_sample_near(r), orb.closest_sample(r)) << "e " << e << " k " << k;
    }
  }
}

TEST(Orbit, ContinuousReferenceOnTheOrbitIsThePointItself) {
  Orbit<double> orb(kMuPan, pan_elements(), 3600, OrbitMode::continuous,
                    rotation_from_rotvec<double>(V3(0.2, 0.1, 0.15)));
  for (double t : {0.0, 3000.0, 12000.0}) {
    const auto p = orb.state_at_time(t);
    State<double> x;
    x.r = p.r;
    const auto ref = orb.reference(t, x);
    EXPECT_LT((ref.r - p.r).norm(), 1e-6);
    EXPECT_LT((ref.v - p.v).norm(), 1e-10);
    EXPECT_LT((ref.a + kMuPan * p.r / std::pow(p.r.norm(), 3)).norm(), 1e-15);
    EXPECT_EQ(ref.R, orb.attitude());
    EXPECT_LT(orb.distance(p.r), 1e-6);
    // moving radially outwards by 100 m: the distance is 100 m and the closest point is the same
    EXPECT_NEAR(orb.distance(p.r * (1 + 100 / p.r.norm())), 100.0, 1e-3);
  }
}

TEST(Orbit, Validity) {
  KeplerElements<double> el = pan_elements();
  EXPECT_TRUE(Orbit<double>(kMuPan, el).valid());
  el.e = 1.0;
  EXPECT_FALSE(Orbit<double>(kMuPan, el).valid());
  el = pan_elements();
  el.a = -1;
  EXPECT_FALSE(Orbit<double>(kMuPan, el).valid());
  EXPECT_FALSE(Orbit<double>(-1.0, pan_elements()).valid());
}
